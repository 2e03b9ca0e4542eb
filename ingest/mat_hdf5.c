/*
 * mat_hdf5.c - structural check of the HDF5 part of a MAT v7.3 file before
 * libhdf5 (through matio) reads it.
 *
 * Why: libhdf5 1.10 trusts many of the addresses and sizes in a file; a
 * corrupted file can make it read out of bounds (found by fuzzing: a
 * link name without its NUL inside the local heap, object-header messages
 * running past their header) or make matio allocate what a dataspace
 * claims (terabytes for a 37 KB file). So everything on the path from the
 * superblock to each object header is walked here first, with the rules of
 * the HDF5 File Format Specification (version 2.0 for 1.10):
 *
 *  - superblock version 0 or 1 (what MATLAB, h5py and hdf5storage write by
 *    default) or 2/3; sizes of offsets and lengths 8 (4 accepted); the
 *    end-of-file address within the file; the root group's object header.
 *  - symbol-table groups: the v1 B-tree ("TREE") of group nodes, its
 *    symbol-table nodes ("SNOD") with at most 2K entries, the local heap
 *    ("HEAP") and its data segment, each link name a NUL-terminated string
 *    inside the segment.
 *  - object headers version 1 (and version 2 "OHDR", bounded only): every
 *    message inside its header or continuation block; continuation blocks
 *    inside the file; attribute messages whose name, datatype and
 *    dataspace fit the message; a dataspace of at most 32 dimensions; for
 *    a dataset, a contiguous layout whose data lie inside the file and hold
 *    exactly elements x element size bytes, compact data of exactly that
 *    size, and a chunked dataset whose element count x size is at most
 *    MAX_RATIO times the file size (deflate cannot compress by more than
 *    about 1032:1).
 *
 * Not checked (libhdf5's to check): chunk B-trees and the chunks
 * themselves, fractal heaps and v2 B-trees of new-style groups (superblock
 * 2/3), global heaps (variable-length strings, references of MATLAB cells),
 * the content of datatype messages beyond the element size, and checksums.
 */
#include "ingest/mat_internal.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define UNDEF UINT64_MAX
enum { MAX_DEPTH = 64, MAX_RANK = 32, MAX_OBJECTS = 1 << 20 };
/* Element count x size of a chunked or compact dataset, at most this times
 * the file size: the largest deflate ratio is about 1032:1. */
#define MAX_RATIO 1100u

typedef struct h5c {
    const char *path;
    char *err;
    size_t errlen;
    int fd;
    uint64_t size;   /* file size */
    uint64_t base;   /* absolute address of the superblock */
    unsigned so, sl; /* sizes of offsets and lengths (bytes) */
    unsigned leaf_k, node_k;
    char where[200]; /* the object being checked, for messages */
    char obj[160];   /* its HDF5 path */
    size_t n_objects;
    uint64_t *seen;  /* open-addressing set of object-header addresses */
    size_t seen_cap;
} h5c;

static SHIMMY_PRINTF(2, 3) shimmy_status bad(h5c *c, const char *fmt, ...)
{
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return shimmy_errf(c->err, c->errlen, SHIMMY_ERR_FORMAT,
                       "%s: corrupt HDF5 structure%s%s: %s (the file is damaged; it is "
                       "not read, as the HDF5 library could read it out of bounds)",
                       c->path, c->where[0] ? " at " : "", c->where, msg);
}

static uint64_t get_le(const unsigned char *p, unsigned n)
{
    uint64_t v = 0;
    for (unsigned i = 0; i < n; i++)
        v |= (uint64_t)p[i] << (8 * i);
    if (n < 8 && v == ((uint64_t)1 << (8 * n)) - 1)
        return UNDEF; /* the undefined address of a 4-byte file */
    return v;
}

/* Reads n bytes at relative address addr; -1 when outside the file. */
static int rd(const h5c *c, uint64_t addr, void *buf, size_t n)
{
    if (addr == UNDEF || addr > c->size || c->base > c->size - addr ||
        n > c->size - c->base - addr)
        return -1;
    uint64_t off = c->base + addr;
    size_t done = 0;
    while (done < n) {
        ssize_t k = pread(c->fd, (char *)buf + done, n - done, (off_t)(off + done));
        if (k <= 0)
            return -1;
        done += (size_t)k;
    }
    return 0;
}

/* 1 when [addr, addr + n) lies inside the file (relative addresses). */
static int inside(const h5c *c, uint64_t addr, uint64_t n)
{
    return addr != UNDEF && addr <= c->size - c->base && n <= c->size - c->base - addr;
}

/* Adds addr to the set of visited object headers; 0 when already there, -1
 * when out of memory. */
static int first_visit(h5c *c, uint64_t addr)
{
    if (c->seen_cap == 0 || 2 * (c->n_objects + 1) > c->seen_cap) {
        size_t ncap = c->seen_cap ? 2 * c->seen_cap : 256;
        uint64_t *ns = malloc(ncap * sizeof *ns);
        if (ns == NULL)
            return -1;
        for (size_t i = 0; i < ncap; i++)
            ns[i] = UNDEF;
        for (size_t i = 0; i < c->seen_cap; i++)
            if (c->seen[i] != UNDEF) {
                size_t h = (size_t)(c->seen[i] * UINT64_C(0x9e3779b97f4a7c15) >> 20) % ncap;
                while (ns[h] != UNDEF)
                    h = (h + 1) % ncap;
                ns[h] = c->seen[i];
            }
        free(c->seen);
        c->seen = ns;
        c->seen_cap = ncap;
    }
    size_t h = (size_t)(addr * UINT64_C(0x9e3779b97f4a7c15) >> 20) % c->seen_cap;
    while (c->seen[h] != UNDEF) {
        if (c->seen[h] == addr)
            return 0;
        h = (h + 1) % c->seen_cap;
    }
    c->seen[h] = addr;
    c->n_objects++;
    return 1;
}

static shimmy_status check_object(h5c *c, uint64_t addr, int depth);

/* ------------------------------------------------ symbol-table groups -- */

typedef struct heap {
    uint64_t data;  /* address of the data segment */
    uint64_t size;  /* its size */
} heap;

static shimmy_status read_heap(h5c *c, uint64_t addr, heap *h)
{
    unsigned char b[8 + 3 * 8];
    size_t n = 8 + 2 * c->sl + c->so;
    if (rd(c, addr, b, n) != 0)
        return bad(c, "local heap at %llu lies outside the file", (unsigned long long)addr);
    if (memcmp(b, "HEAP", 4) != 0 || b[4] != 0)
        return bad(c, "no local heap at %llu", (unsigned long long)addr);
    h->size = get_le(b + 8, c->sl);
    h->data = get_le(b + 8 + 2 * c->sl, c->so);
    if (!inside(c, h->data, h->size))
        return bad(c, "local heap data segment (%llu bytes at %llu) lies outside the file",
                   (unsigned long long)h->size, (unsigned long long)h->data);
    return SHIMMY_OK;
}

/* The link name at offset off of heap h: NUL-terminated inside it. */
static shimmy_status check_name(h5c *c, const heap *h, uint64_t off, char *name,
                                size_t namelen)
{
    if (off >= h->size)
        return bad(c, "link name offset %llu is beyond the local heap (%llu bytes)",
                   (unsigned long long)off, (unsigned long long)h->size);
    unsigned char buf[256];
    uint64_t p = h->data + off, end = h->data + h->size;
    size_t got = 0;
    for (;;) {
        size_t m = end - p < sizeof buf ? (size_t)(end - p) : sizeof buf;
        if (m == 0 || rd(c, p, buf, m) != 0)
            return bad(c, "link name at heap offset %llu is not terminated inside the "
                       "local heap", (unsigned long long)off);
        unsigned char *nul = memchr(buf, 0, m);
        size_t take = nul ? (size_t)(nul - buf) : m;
        if (got + 1 < namelen) {
            size_t k = take < namelen - 1 - got ? take : namelen - 1 - got;
            memcpy(name + got, buf, k);
            got += k;
            name[got] = '\0';
        }
        if (nul != NULL)
            return SHIMMY_OK;
        p += m;
    }
}

static shimmy_status check_snod(h5c *c, uint64_t addr, const heap *h, const char *group,
                                int depth)
{
    size_t entry = 2 * (size_t)c->so + 24;
    unsigned char hdr[8];
    if (rd(c, addr, hdr, sizeof hdr) != 0 || memcmp(hdr, "SNOD", 4) != 0 || hdr[4] != 1)
        return bad(c, "no symbol-table node at %llu", (unsigned long long)addr);
    unsigned n = hdr[6] | (unsigned)hdr[7] << 8;
    if (n > 2 * c->leaf_k)
        return bad(c, "symbol-table node at %llu holds %u entries (at most %u)",
                   (unsigned long long)addr, n, 2 * c->leaf_k);
    for (unsigned i = 0; i < n; i++) {
        unsigned char e[2 * 8 + 24];
        if (rd(c, addr + 8 + (uint64_t)i * entry, e, entry) != 0)
            return bad(c, "symbol-table node at %llu runs past the end of the file",
                       (unsigned long long)addr);
        char name[128] = "";
        snprintf(c->where, sizeof c->where, "group '%s'", group);
        shimmy_status st = check_name(c, h, get_le(e, c->so), name, sizeof name);
        if (st != SHIMMY_OK)
            return st;
        snprintf(c->obj, sizeof c->obj, "%s/%s", strcmp(group, "/") == 0 ? "" : group, name);
        snprintf(c->where, sizeof c->where, "'%s'", c->obj);
        st = check_object(c, get_le(e + c->so, c->so), depth + 1);
        if (st != SHIMMY_OK)
            return st;
    }
    return SHIMMY_OK;
}

static shimmy_status check_btree(h5c *c, uint64_t addr, const heap *h, const char *group,
                                 int depth, int level_above)
{
    unsigned char hdr[8 + 2 * 8];
    size_t hn = 8 + 2 * (size_t)c->so;
    if (rd(c, addr, hdr, hn) != 0 || memcmp(hdr, "TREE", 4) != 0 || hdr[4] != 0)
        return bad(c, "no group B-tree node at %llu", (unsigned long long)addr);
    unsigned level = hdr[5], used = hdr[6] | (unsigned)hdr[7] << 8;
    if ((level_above >= 0 && level + 1 != (unsigned)level_above) || level > 32)
        return bad(c, "group B-tree node at %llu has level %u", (unsigned long long)addr,
                   level);
    if (used > 2 * c->node_k)
        return bad(c, "group B-tree node at %llu holds %u children (at most %u)",
                   (unsigned long long)addr, used, 2 * c->node_k);
    /* keys (lengths) and children (addresses) alternate: key child ... key */
    for (unsigned i = 0; i < used; i++) {
        unsigned char b[8];
        uint64_t at = addr + hn + c->sl + (uint64_t)i * (c->sl + c->so);
        if (rd(c, at, b, c->so) != 0)
            return bad(c, "group B-tree node at %llu runs past the end of the file",
                       (unsigned long long)addr);
        uint64_t child = get_le(b, c->so);
        shimmy_status st = level == 0 ? check_snod(c, child, h, group, depth)
                                      : check_btree(c, child, h, group, depth, (int)level);
        if (st != SHIMMY_OK)
            return st;
    }
    return SHIMMY_OK;
}

static shimmy_status check_group(h5c *c, uint64_t btree, uint64_t heap_addr,
                                 const char *group, int depth)
{
    heap h;
    shimmy_status st = read_heap(c, heap_addr, &h);
    if (st == SHIMMY_OK)
        st = check_btree(c, btree, &h, group, depth, -1);
    return st;
}

/* ---------------------------------------------------- object headers -- */

typedef struct object {
    uint64_t numel;   /* dataspace elements (1 for scalar), UNDEF when none */
    uint64_t elsize;  /* datatype element size, 0 when none */
    int layout;       /* -1 none, 0 compact, 1 contiguous, 2 chunked */
    uint64_t data_addr, data_size; /* contiguous; data_size also compact */
    uint64_t btree, heap_addr;     /* symbol-table message */
} object;

/* A dataspace message (also inside attributes): version 1 or 2, at most
 * MAX_RANK dimensions held in the n bytes; *numel = product. */
static int parse_dataspace(const h5c *c, const unsigned char *p, size_t n, uint64_t *numel)
{
    if (n < 4)
        return -1;
    unsigned ver = p[0], rank = p[1], flags = p[2];
    size_t off;
    if (ver == 1)
        off = 8;
    else if (ver == 2)
        off = 4;
    else
        return -1;
    if (rank > MAX_RANK)
        return -1;
    size_t need = off + (size_t)rank * c->sl * ((flags & 1u) ? 2u : 1u);
    if (need > n)
        return -1;
    uint64_t prod = 1;
    for (unsigned i = 0; i < rank; i++) {
        uint64_t d = get_le(p + off + (size_t)i * c->sl, c->sl);
        if (d != 0 && prod > (UINT64_C(1) << 56) / d)
            return -1;
        prod *= d;
    }
    if (ver == 2 && p[3] == 2) /* null dataspace */
        prod = 0;
    *numel = prod;
    return 0;
}

static shimmy_status check_message(h5c *c, unsigned type, const unsigned char *p,
                                   size_t n, object *o)
{
    switch (type) {
    case 0x01: /* dataspace */
        if (parse_dataspace(c, p, n, &o->numel) != 0)
            return bad(c, "dataspace message is malformed (version, more than %d "
                       "dimensions, or dimensions past the message)", MAX_RANK);
        return SHIMMY_OK;
    case 0x03: /* datatype: class and version, bit field, size */
        if (n < 8)
            return bad(c, "datatype message of %zu bytes", n);
        o->elsize = get_le(p + 4, 4);
        return SHIMMY_OK;
    case 0x08: /* data layout */
        if (n < 2 || p[0] < 1 || p[0] > 4)
            return bad(c, "data layout message is malformed");
        if (p[0] == 3 || p[0] == 4) {
            o->layout = p[1];
            if (p[1] == 1) {
                if (n < 2 + (size_t)c->so + c->sl)
                    return bad(c, "contiguous layout message of %zu bytes", n);
                o->data_addr = get_le(p + 2, c->so);
                o->data_size = get_le(p + 2 + c->so, c->sl);
            } else if (p[1] == 0) {
                if (n < 4 || (size_t)(p[2] | p[3] << 8) > n - 4)
                    return bad(c, "compact data run past their layout message");
                o->data_size = (uint64_t)(p[2] | p[3] << 8);
            }
        } else {
            o->layout = p[1] == 2 ? 2 : p[1];
        }
        return SHIMMY_OK;
    case 0x0C: { /* attribute, versions 1-3 */
        if (n < 8 || p[0] < 1 || p[0] > 3)
            return bad(c, "attribute message is malformed");
        size_t name = p[2] | (size_t)p[3] << 8, dt = p[4] | (size_t)p[5] << 8,
               ds = p[6] | (size_t)p[7] << 8;
        size_t off = p[0] == 3 ? 9 : 8;
        if (p[0] == 1) {
            name = (name + 7) & ~(size_t)7;
            dt = (dt + 7) & ~(size_t)7;
            ds = (ds + 7) & ~(size_t)7;
        }
        if (off > n || name > n - off || dt > n - off - name || ds > n - off - name - dt)
            return bad(c, "attribute message: name, datatype and dataspace (%zu bytes) do "
                       "not fit its %zu bytes", name + dt + ds, n - (off < n ? off : n));
        size_t raw_name = p[2] | (size_t)p[3] << 8;
        if (raw_name == 0 || memchr(p + off, 0, raw_name) == NULL)
            return bad(c, "attribute name is not NUL-terminated");
        uint64_t numel = 0;
        if (ds > 0 && parse_dataspace(c, p + off + name + dt, ds, &numel) != 0)
            return bad(c, "attribute dataspace is malformed");
        if (dt >= 8) {
            uint64_t es = get_le(p + off + name + 4, 4);
            if (es != 0 && numel > (uint64_t)(n - off - name - dt - ds) / es)
                return bad(c, "attribute data (%llu x %llu bytes) do not fit the message",
                           (unsigned long long)numel, (unsigned long long)es);
        }
        return SHIMMY_OK;
    }
    case 0x11: /* symbol table: v1 B-tree and local heap */
        if (n < 2 * (size_t)c->so)
            return bad(c, "symbol-table message of %zu bytes", n);
        o->btree = get_le(p, c->so);
        o->heap_addr = get_le(p + c->so, c->so);
        return SHIMMY_OK;
    default:
        return SHIMMY_OK;
    }
}

/* The messages of a version-1 object header block [addr, addr + len). */
static shimmy_status check_v1_block(h5c *c, uint64_t addr, uint64_t len, object *o,
                                    unsigned *budget, int blocks)
{
    if (blocks > 64)
        return bad(c, "more than 64 object-header continuation blocks");
    if (!inside(c, addr, len) || len > (UINT64_C(1) << 32))
        return bad(c, "object-header block (%llu bytes at %llu) lies outside the file",
                   (unsigned long long)len, (unsigned long long)addr);
    unsigned char *buf = malloc(len ? (size_t)len : 1);
    if (buf == NULL)
        return shimmy_errf(c->err, c->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory",
                           c->path);
    shimmy_status st = SHIMMY_OK;
    if (rd(c, addr, buf, (size_t)len) != 0)
        st = bad(c, "cannot read the object header at %llu", (unsigned long long)addr);
    size_t pos = 0;
    while (st == SHIMMY_OK && pos + 8 <= len) {
        unsigned type = buf[pos] | (unsigned)buf[pos + 1] << 8;
        size_t msz = buf[pos + 2] | (size_t)buf[pos + 3] << 8;
        if (msz > len - pos - 8) {
            st = bad(c, "object-header message of type %u claims %zu bytes, %llu remain",
                     type, msz, (unsigned long long)(len - pos - 8));
            break;
        }
        if (*budget == 0) {
            st = bad(c, "object header holds more messages than it declares");
            break;
        }
        (*budget)--;
        if (type == 0x10) { /* continuation */
            if (msz < (size_t)c->so + c->sl) {
                st = bad(c, "continuation message of %zu bytes", msz);
                break;
            }
            uint64_t ca = get_le(buf + pos + 8, c->so), cl = get_le(buf + pos + 8 + c->so, c->sl);
            st = check_v1_block(c, ca, cl, o, budget, blocks + 1);
        } else {
            st = check_message(c, type, buf + pos + 8, msz, o);
        }
        pos += 8 + msz;
    }
    free(buf);
    return st;
}

static shimmy_status check_dataset(h5c *c, const object *o)
{
    if (o->numel == UNDEF || o->elsize == 0 || o->layout < 0)
        return SHIMMY_OK;
    if (o->numel != 0 && o->elsize > UINT64_MAX / o->numel)
        return bad(c, "dataset of %llu elements of %llu bytes",
                   (unsigned long long)o->numel, (unsigned long long)o->elsize);
    uint64_t bytes = o->numel * o->elsize;
    if (o->layout == 1) {
        if (o->data_addr == UNDEF)
            return SHIMMY_OK; /* never written: fill value */
        if (!inside(c, o->data_addr, o->data_size))
            return bad(c, "dataset data (%llu bytes at %llu) lie outside the file (%llu "
                       "bytes): the file is truncated or corrupt",
                       (unsigned long long)o->data_size, (unsigned long long)o->data_addr,
                       (unsigned long long)c->size);
        if (o->data_size != bytes)
            return bad(c, "dataset dimensions need %llu bytes, its data hold %llu",
                       (unsigned long long)bytes, (unsigned long long)o->data_size);
        return SHIMMY_OK;
    }
    if (o->layout == 0) { /* compact: the data are in the layout message */
        if (o->data_size != bytes)
            return bad(c, "dataset dimensions need %llu bytes, its compact data hold %llu",
                       (unsigned long long)bytes, (unsigned long long)o->data_size);
        return SHIMMY_OK;
    }
    if (bytes / MAX_RATIO > c->size)
        return bad(c, "dataset claims %llu elements of %llu bytes, more than %u times the "
                   "file's %llu bytes could hold even compressed",
                   (unsigned long long)o->numel, (unsigned long long)o->elsize, MAX_RATIO,
                   (unsigned long long)c->size);
    return SHIMMY_OK;
}

static shimmy_status check_object(h5c *c, uint64_t addr, int depth)
{
    if (depth > MAX_DEPTH)
        return bad(c, "groups nested more than %d deep", MAX_DEPTH);
    if (addr == UNDEF || !inside(c, addr, 16))
        return bad(c, "object header address %llu is outside the file",
                   (unsigned long long)addr);
    int first = first_visit(c, addr);
    if (first < 0)
        return shimmy_errf(c->err, c->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", c->path);
    if (!first)
        return SHIMMY_OK;
    if (c->n_objects > MAX_OBJECTS)
        return bad(c, "more than %d objects", MAX_OBJECTS);
    unsigned char h[16];
    if (rd(c, addr, h, sizeof h) != 0)
        return bad(c, "cannot read the object header at %llu", (unsigned long long)addr);
    object o = {.numel = UNDEF, .layout = -1, .btree = UNDEF, .heap_addr = UNDEF};
    if (memcmp(h, "OHDR", 4) == 0) {
        /* version 2: bounded by its first chunk's size; messages are left
         * to libhdf5 (their checksum guards them). */
        if (h[4] != 2)
            return bad(c, "object header version %u", h[4]);
        unsigned flags = h[5];
        size_t off = 6 + ((flags & 0x20u) ? 16 : 0) + ((flags & 0x10u) ? 4 : 0);
        unsigned width = 1u << (flags & 3u);
        unsigned char b[8];
        if (rd(c, addr + off, b, width) != 0)
            return bad(c, "object header at %llu runs past the end of the file",
                       (unsigned long long)addr);
        uint64_t chunk = get_le(b, width);
        if (width < 8 && chunk == UNDEF)
            chunk = (UINT64_C(1) << (8 * width)) - 1;
        if (!inside(c, addr, off + width + chunk + 4))
            return bad(c, "object header (%llu bytes at %llu) lies outside the file",
                       (unsigned long long)chunk, (unsigned long long)addr);
        return SHIMMY_OK;
    }
    if (h[0] != 1)
        return bad(c, "object header version %u at %llu", h[0], (unsigned long long)addr);
    unsigned nmsg = h[2] | (unsigned)h[3] << 8;
    uint64_t len = get_le(h + 8, 4);
    unsigned budget = nmsg;
    shimmy_status st = check_v1_block(c, addr + 16, len, &o, &budget, 0);
    if (st == SHIMMY_OK)
        st = check_dataset(c, &o);
    if (st == SHIMMY_OK && o.btree != UNDEF) {
        char group[sizeof c->obj];
        snprintf(group, sizeof group, "%s", depth == 0 ? "/" : c->obj);
        st = check_group(c, o.btree, o.heap_addr, group, depth);
    }
    return st;
}

/* ------------------------------------------------------------ entry -- */

shimmy_status ingest_mat_check_hdf5(const char *path, FILE *fp, uint64_t size,
                                    uint64_t base, char *err, size_t errlen)
{
    h5c c = {.path = path, .err = err, .errlen = errlen, .fd = fileno(fp), .size = size,
             .base = base, .so = 8, .sl = 8};
    unsigned char sb[128];
    memset(sb, 0, sizeof sb);
    size_t avail = size - base < sizeof sb ? (size_t)(size - base) : sizeof sb;
    if (rd(&c, 0, sb, avail) != 0 || avail < 48)
        return bad(&c, "the superblock is truncated");
    unsigned ver = sb[8];
    uint64_t eof, root = UNDEF, btree = UNDEF, heap_addr = UNDEF;
    shimmy_status st;
    if (ver == 0 || ver == 1) {
        c.so = sb[13];
        c.sl = sb[14];
        c.leaf_k = sb[16] | (unsigned)sb[17] << 8;
        c.node_k = sb[18] | (unsigned)sb[19] << 8;
        size_t p = 24 + (ver == 1 ? 4 : 0);
        if ((c.so != 4 && c.so != 8) || (c.sl != 4 && c.sl != 8) || c.leaf_k == 0 ||
            c.node_k == 0)
            return bad(&c, "superblock: offsets of %u and lengths of %u bytes, group K %u/%u",
                       c.so, c.sl, c.leaf_k, c.node_k);
        if (p + 4 * c.so + 2 * c.so + 24 > avail)
            return bad(&c, "the superblock is truncated");
        eof = get_le(sb + p + 2 * c.so, c.so);
        p += 4 * c.so; /* base, free space, eof, driver */
        root = get_le(sb + p + c.so, c.so);
        unsigned cache = (unsigned)get_le(sb + p + 2 * c.so, 4);
        if (cache == 1) {
            btree = get_le(sb + p + 2 * c.so + 8, c.so);
            heap_addr = get_le(sb + p + 3 * c.so + 8, c.so);
        }
    } else if (ver == 2 || ver == 3) {
        c.so = sb[9];
        c.sl = sb[10];
        if ((c.so != 4 && c.so != 8) || (c.sl != 4 && c.sl != 8))
            return bad(&c, "superblock: offsets of %u and lengths of %u bytes", c.so, c.sl);
        eof = get_le(sb + 12 + 2 * c.so, c.so);
        root = get_le(sb + 12 + 3 * c.so, c.so);
    } else {
        return bad(&c, "superblock version %u (this reader knows 0 to 3)", ver);
    }
    /* MATLAB, h5py and libhdf5 store the end of file counting the 512-byte
     * user block (the MAT header), so it is compared with the whole size. */
    if (eof == UNDEF || eof > size)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: the file is truncated: its HDF5 superblock gives %llu "
                           "bytes, the file has %llu", path, (unsigned long long)eof,
                           (unsigned long long)size);
    /* The root entry's cached B-tree and heap addresses (superblock 0/1)
     * must agree with the root's symbol-table message, which is walked. */
    if (btree != UNDEF && (!inside(&c, btree, 8) || !inside(&c, heap_addr, 8)))
        return bad(&c, "the root group's cached B-tree or heap address is outside the "
                   "file");
    st = check_object(&c, root, 0);
    free(c.seen);
    return st;
}
