/*
 * mat_check.c - structural check of v4 and v5 MAT-files before matio reads
 * them.
 *
 * Why: matio 1.5 trusts the sizes written in a file. A truncated file reads
 * as if the missing variables were never there, a corrupted zlib stream is
 * inflated without verifying its checksum, and inconsistent sizes are read
 * out of bounds. So every v4 record and every v5 element is walked here
 * first, with the rules of the MAT-file format (MathWorks, "MAT-File
 * Format", R2018 and earlier; the same rules SciPy's loadmat enforces):
 *
 *  - v5: a 128-byte header ending in version 0x0100 and "IM"/"MI" (byte
 *    order), then top-level elements miMATRIX or miCOMPRESSED (a zlib
 *    stream holding one miMATRIX). Each miMATRIX holds array flags, the
 *    dimensions, the name, then per class: real (and imaginary) data whose
 *    byte count equals numel x element size; char data; sparse ir/jc/pr
 *    with jc non-decreasing and within ir; numel cells; or a field-name
 *    table and numel x nfields fields. Sub-elements are padded to 8 bytes;
 *    the "small data element" form packs up to 4 bytes into the tag.
 *  - v4: records of a 20-byte header (MOPT type, rows, columns, imaginary
 *    flag, name length), the NUL-terminated name and the data; the file
 *    must end exactly after the last record.
 *
 * v7.3 files are HDF5: only the signature is checked here; the HDF5 library
 * verifies its own structure (a truncated file fails to open).
 */
#include "ingest/mat_internal.h"

#include <errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <zlib.h>

/* v5 element types (MAT-File Format, table 1-1). */
enum {
    MI_INT8 = 1, MI_UINT8 = 2, MI_INT16 = 3, MI_UINT16 = 4, MI_INT32 = 5,
    MI_UINT32 = 6, MI_SINGLE = 7, MI_DOUBLE = 9, MI_INT64 = 12, MI_UINT64 = 13,
    MI_MATRIX = 14, MI_COMPRESSED = 15, MI_UTF8 = 16, MI_UTF16 = 17, MI_UTF32 = 18
};

/* Limits that only a corrupt file exceeds: MATLAB arrays have at most a few
 * dozen dimensions and a few levels of nesting, names at most 63 characters
 * (namelengthmax; 4096 leaves room for other writers), and no array holds
 * more than 2^48 elements. */
enum { MAX_DEPTH = 64, MAX_RANK = 64, MAX_NAME = 4096 };
#define MAX_NUMEL (UINT64_C(1) << 48)
/* Largest inflated variable accepted (bytes). */
#define MAX_INFLATED (UINT64_C(1) << 40)

typedef struct src {
    FILE *fp;                 /* file source, or */
    const unsigned char *mem; /* an inflated variable in memory */
    uint64_t size;
} src;

typedef struct chk {
    const char *path;
    char *err;
    size_t errlen;
    int swap;       /* file byte order differs from the host's */
    size_t index;   /* 1-based number of the top-level variable */
    char var[80];   /* its name once known */
    ingest_mat_info *info; /* where opaque objects are listed */
} chk;

void ingest_mat_info_release(ingest_mat_info *info)
{
    free(info->opaque);
    info->opaque = NULL;
    info->n_opaque = 0;
}

/* Lists top-level variable c->index (named c->var) as an opaque object. */
static shimmy_status note_opaque(chk *c)
{
    struct ingest_mat_opaque *n =
        realloc(c->info->opaque, (c->info->n_opaque + 1) * sizeof *n);
    if (n == NULL)
        return shimmy_errf(c->err, c->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory",
                           c->path);
    c->info->opaque = n;
    n[c->info->n_opaque].index = c->index;
    memcpy(n[c->info->n_opaque].name, c->var, sizeof c->var);
    c->info->n_opaque++;
    return SHIMMY_OK;
}

static int host_big_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 0;
}

static uint32_t get_u32(const unsigned char *p, int swap)
{
    uint32_t v;
    memcpy(&v, p, 4);
    if (swap)
        v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
    return v;
}

static SHIMMY_PRINTF(2, 3) shimmy_status fail(chk *c, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (c->var[0] != '\0')
        return shimmy_errf(c->err, c->errlen, SHIMMY_ERR_FORMAT, "%s: variable '%s': %s",
                           c->path, c->var, msg);
    if (c->index > 0)
        return shimmy_errf(c->err, c->errlen, SHIMMY_ERR_FORMAT, "%s: variable %zu: %s",
                           c->path, c->index, msg);
    return shimmy_errf(c->err, c->errlen, SHIMMY_ERR_FORMAT, "%s: %s", c->path, msg);
}

static int src_read(const src *s, uint64_t off, void *buf, size_t n)
{
    if (off > s->size || n > s->size - off)
        return -1;
    if (s->mem != NULL) {
        memcpy(buf, s->mem + off, n);
        return 0;
    }
    if (fseeko(s->fp, (off_t)off, SEEK_SET) != 0)
        return -1;
    return fread(buf, 1, n, s->fp) == n ? 0 : -1;
}

/* Size in bytes of a numeric element type, 0 for others. */
static unsigned mi_size(uint32_t type)
{
    switch (type) {
    case MI_INT8: case MI_UINT8: return 1;
    case MI_INT16: case MI_UINT16: return 2;
    case MI_INT32: case MI_UINT32: case MI_SINGLE: return 4;
    case MI_DOUBLE: case MI_INT64: case MI_UINT64: return 8;
    default: return 0;
    }
}

/* ------------------------------------------------------------ v5 -- */

typedef struct elem {
    uint32_t type;
    uint64_t nbytes;
    uint64_t data; /* offset of the data */
    uint64_t next; /* offset of the next element (after padding) */
} elem;

/* Reads the element tag at pos inside [pos, end); `what` names it. */
static shimmy_status read_elem(chk *c, const src *s, uint64_t pos, uint64_t end,
                               elem *e, const char *what)
{
    unsigned char tag[8];
    if (pos > end || end - pos < 8)
        return fail(c, "%s is missing (the array ends early)", what);
    if (src_read(s, pos, tag, sizeof tag) != 0)
        return fail(c, "cannot read %s", what);
    uint32_t w0 = get_u32(tag, c->swap);
    if ((w0 >> 16) != 0) { /* small data element: up to 4 bytes in the tag */
        e->type = w0 & 0xffffu;
        e->nbytes = w0 >> 16;
        if (e->nbytes > 4)
            return fail(c, "%s: packed element claims %u bytes (at most 4)", what,
                        (unsigned)e->nbytes);
        e->data = pos + 4;
        e->next = pos + 8;
        return SHIMMY_OK;
    }
    e->type = w0;
    e->nbytes = get_u32(tag + 4, c->swap);
    e->data = pos + 8;
    if (e->nbytes > end - e->data)
        return fail(c, "%s: %llu bytes claimed, only %llu remain in the array", what,
                    (unsigned long long)e->nbytes, (unsigned long long)(end - e->data));
    uint64_t padded = (e->nbytes + 7u) & ~(uint64_t)7u;
    e->next = padded <= end - e->data ? e->data + padded : end;
    return SHIMMY_OK;
}

static shimmy_status check_numeric_data(chk *c, const src *s, uint64_t *pos,
                                        uint64_t end, uint64_t numel, const char *what,
                                        const char *cls)
{
    elem e;
    shimmy_status st = read_elem(c, s, *pos, end, &e, what);
    if (st != SHIMMY_OK)
        return st;
    unsigned sz = mi_size(e.type);
    if (sz == 0)
        return fail(c, "%s has element type %u, not a number type", what, (unsigned)e.type);
    if (e.nbytes != numel * sz)
        return fail(c, "%s hold %llu bytes, %llu elements of %s need %llu", what,
                    (unsigned long long)e.nbytes, (unsigned long long)numel, cls,
                    (unsigned long long)(numel * sz));
    *pos = e.next;
    return SHIMMY_OK;
}

/* Sparse: ir (row indices), jc (ncols + 1 column starts), pr (and pi). */
static shimmy_status check_sparse(chk *c, const src *s, uint64_t pos, uint64_t end,
                                  const uint64_t *dims, int cplx, int logical)
{
    elem ir, jc;
    shimmy_status st = read_elem(c, s, pos, end, &ir, "sparse row indices");
    if (st == SHIMMY_OK)
        st = read_elem(c, s, ir.next, end, &jc, "sparse column starts");
    if (st != SHIMMY_OK)
        return st;
    if ((ir.type != MI_INT32 && ir.type != MI_UINT32) ||
        (jc.type != MI_INT32 && jc.type != MI_UINT32))
        return fail(c, "sparse indices are not 32-bit integers");
    uint64_t nir = ir.nbytes / 4, njc = jc.nbytes / 4;
    if (njc != dims[1] + 1)
        return fail(c, "sparse matrix has %llu column starts for %llu columns",
                    (unsigned long long)njc, (unsigned long long)dims[1]);
    uint32_t prev = 0;
    for (uint64_t k = 0; k < njc;) { /* non-decreasing, within ir */
        unsigned char buf[4096];
        size_t m = (size_t)((njc - k) * 4 < sizeof buf ? (njc - k) * 4 : sizeof buf);
        if (src_read(s, jc.data + k * 4, buf, m) != 0)
            return fail(c, "cannot read sparse column starts");
        for (size_t i = 0; i < m; i += 4, k++) {
            uint32_t v = get_u32(buf + i, c->swap);
            if (v < prev || v > nir)
                return fail(c, "sparse column start %llu is %u (previous %u, %llu row "
                            "indices)", (unsigned long long)k, v, prev,
                            (unsigned long long)nir);
            prev = v;
        }
    }
    uint64_t nnz = prev, p = jc.next;
    for (int part = 0; part < (cplx ? 2 : 1); part++) {
        elem pr;
        st = read_elem(c, s, p, end, &pr, part ? "sparse imaginary values" : "sparse values");
        if (st != SHIMMY_OK)
            return st;
        unsigned sz = mi_size(pr.type);
        /* MATLAB writes logical sparse values as bytes under a double tag. */
        if (logical && sz != 0 && pr.nbytes >= nnz) {
            p = pr.next;
            continue;
        }
        if (sz == 0 || pr.nbytes % sz != 0 || pr.nbytes / sz < nnz)
            return fail(c, "sparse values hold %llu bytes of type %u for %llu non-zeros",
                        (unsigned long long)pr.nbytes, (unsigned)pr.type,
                        (unsigned long long)nnz);
        p = pr.next;
    }
    return SHIMMY_OK;
}

static shimmy_status check_matrix(chk *c, const src *s, uint64_t pos, uint64_t len,
                                  int depth);

/* Remembers the name element e of a top-level variable for messages. */
static void set_name(chk *c, const src *s, const elem *e)
{
    size_t n = (size_t)e->nbytes < sizeof c->var - 1 ? (size_t)e->nbytes : sizeof c->var - 1;
    if (src_read(s, e->data, c->var, n) != 0)
        n = 0;
    c->var[n] = '\0';
}

/* numel x nfields (struct) or numel (cell, nfields = 1) nested arrays. */
static shimmy_status check_children(chk *c, const src *s, uint64_t pos, uint64_t end,
                                    uint64_t count, int depth)
{
    for (uint64_t i = 0; i < count; i++) {
        elem e;
        shimmy_status st = read_elem(c, s, pos, end, &e, "a cell or field");
        if (st != SHIMMY_OK)
            return st;
        if (e.type != MI_MATRIX)
            return fail(c, "cell or field %llu has element type %u, not an array",
                        (unsigned long long)i + 1, (unsigned)e.type);
        st = check_matrix(c, s, e.data, e.nbytes, depth + 1);
        if (st != SHIMMY_OK)
            return st;
        pos = e.next;
    }
    return SHIMMY_OK;
}

static shimmy_status check_struct(chk *c, const src *s, uint64_t pos, uint64_t end,
                                  uint64_t numel, int is_object, int depth)
{
    elem e;
    shimmy_status st;
    if (is_object) {
        st = read_elem(c, s, pos, end, &e, "the object's class name");
        if (st != SHIMMY_OK)
            return st;
        pos = e.next;
    }
    st = read_elem(c, s, pos, end, &e, "the field name length");
    if (st != SHIMMY_OK)
        return st;
    unsigned char b[4];
    if (e.type != MI_INT32 || e.nbytes != 4 || src_read(s, e.data, b, 4) != 0)
        return fail(c, "struct field name length is not one int32");
    uint32_t flen = get_u32(b, c->swap);
    st = read_elem(c, s, e.next, end, &e, "the field names");
    if (st != SHIMMY_OK)
        return st;
    if (flen > MAX_NAME || (flen == 0 && e.nbytes != 0) ||
        (flen != 0 && e.nbytes % flen != 0))
        return fail(c, "struct field names of %llu bytes do not split into names of %u",
                    (unsigned long long)e.nbytes, flen);
    uint64_t nfields = flen ? e.nbytes / flen : 0;
    if (nfields != 0 && numel > MAX_NUMEL / nfields)
        return fail(c, "struct claims %llu x %llu fields", (unsigned long long)numel,
                    (unsigned long long)nfields);
    return check_children(c, s, e.next, end, numel * nfields, depth);
}

static shimmy_status check_matrix(chk *c, const src *s, uint64_t pos, uint64_t len,
                                  int depth)
{
    if (len == 0)
        return SHIMMY_OK; /* an empty array inside a cell or struct */
    if (depth > MAX_DEPTH)
        return fail(c, "cells or structs nested more than %d deep", MAX_DEPTH);
    uint64_t end = pos + len;
    elem e;
    unsigned char buf[4 * MAX_RANK];
    shimmy_status st = read_elem(c, s, pos, end, &e, "array flags");
    if (st != SHIMMY_OK)
        return st;
    if (e.type != MI_UINT32 || e.nbytes != 8 || src_read(s, e.data, buf, 8) != 0)
        return fail(c, "array flags are not two uint32 (corrupt file)");
    uint32_t flags = get_u32(buf, c->swap);
    unsigned cls = flags & 0xffu;
    int cplx = (flags & 0x0800u) != 0;

    if (cls == 17) {
        /* An opaque object (MATLAB string, table, datetime, classdef objects):
         * flags, the name, the type system ("MCOS") and the class name, then
         * the object's data - no dimensions. The reader skips it with a note;
         * only the name is needed here (the element already lies within its
         * enclosing element). */
        st = read_elem(c, s, e.next, end, &e, "the array name");
        if (st != SHIMMY_OK)
            return st;
        if ((e.type != MI_INT8 && e.type != MI_UTF8 && e.type != MI_UINT8) ||
            e.nbytes > MAX_NAME)
            return fail(c, "array name is not text of at most %d bytes", MAX_NAME);
        if (depth > 0)
            return SHIMMY_OK;
        set_name(c, s, &e);
        return note_opaque(c);
    }

    st = read_elem(c, s, e.next, end, &e, "the dimensions");
    if (st != SHIMMY_OK)
        return st;
    uint64_t rank = e.nbytes / 4;
    /* Some writers store the dimensions as miUINT32; matio 1.5 then reads
     * the variable without name or data, so it is refused here. */
    if (e.type == MI_UINT32) {
        elem nm;
        if (depth == 0 && read_elem(c, s, e.next, end, &nm, "the array name") == SHIMMY_OK)
            set_name(c, s, &nm);
        return fail(c, "dimensions are stored as uint32, which this reader (matio) does "
                    "not support");
    }
    if (e.type != MI_INT32 || e.nbytes % 4 != 0 || rank < 2 || rank > MAX_RANK ||
        src_read(s, e.data, buf, (size_t)e.nbytes) != 0)
        return fail(c, "dimensions are not 2 to %d int32 values", MAX_RANK);
    uint64_t dims[MAX_RANK], numel = 1;
    for (uint64_t i = 0; i < rank; i++) {
        int32_t d = (int32_t)get_u32(buf + 4 * i, c->swap);
        if (d < 0)
            return fail(c, "dimension %llu is negative (%d)", (unsigned long long)i + 1, d);
        dims[i] = (uint64_t)d;
        if (d != 0 && numel > MAX_NUMEL / (uint64_t)d)
            return fail(c, "dimensions exceed 2^48 elements");
        numel *= (uint64_t)d;
    }

    st = read_elem(c, s, e.next, end, &e, "the array name");
    if (st != SHIMMY_OK)
        return st;
    if ((e.type != MI_INT8 && e.type != MI_UTF8 && e.type != MI_UINT8) ||
        e.nbytes > MAX_NAME)
        return fail(c, "array name is not text of at most %d bytes", MAX_NAME);
    if (depth == 0)
        set_name(c, s, &e);
    pos = e.next;

    static const char *const cls_names[] = {
        "", "cell", "struct", "object", "char", "sparse", "double", "single", "int8",
        "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "function",
        "opaque"};
    switch (cls) {
    case 6: case 7: case 8: case 9: case 10: case 11: case 12: case 13: case 14: case 15:
        st = check_numeric_data(c, s, &pos, end, numel, "the data", cls_names[cls]);
        if (st == SHIMMY_OK && cplx)
            st = check_numeric_data(c, s, &pos, end, numel, "the imaginary data",
                                    cls_names[cls]);
        return st;
    case 4: { /* char */
        if (pos >= end && numel == 0)
            return SHIMMY_OK;
        st = read_elem(c, s, pos, end, &e, "the characters");
        if (st != SHIMMY_OK)
            return st;
        unsigned sz = e.type == MI_UTF8 ? 1u : e.type == MI_UTF16 ? 2u : mi_size(e.type);
        if (sz == 0 || sz == 8 || e.type == MI_SINGLE)
            return fail(c, "characters have element type %u", (unsigned)e.type);
        /* No size check: MATLAB writes blank-only text with fewer bytes than
         * characters, and UTF-8/UTF-16 are variable width. Readers of char
         * data use only the bytes present (ingest_mat_string). */
        if (e.nbytes % sz != 0)
            return fail(c, "characters of type %u in %llu bytes", (unsigned)e.type,
                        (unsigned long long)e.nbytes);
        return SHIMMY_OK;
    }
    case 5:
        if (rank != 2)
            return fail(c, "sparse array has %llu dimensions", (unsigned long long)rank);
        return check_sparse(c, s, pos, end, dims, cplx, (flags & 0x0200u) != 0);
    case 1:
        return check_children(c, s, pos, end, numel, depth);
    case 2:
    case 3:
        return check_struct(c, s, pos, end, numel, cls == 3, depth);
    case 16:
    case 17:
        return SHIMMY_OK; /* function handles, opaque objects: matio skips them */
    default:
        return fail(c, "unknown array class %u", cls);
    }
}

/* Recovers the name of a variable whose data run past the end of the file. */
static void peek_name(chk *c, const src *s, uint64_t pos, uint64_t end)
{
    elem e;
    char save[sizeof c->var];
    memcpy(save, c->var, sizeof save);
    char *err = c->err;
    c->err = NULL; /* probing: no messages */
    uint64_t p = pos;
    int ok = 1;
    for (int i = 0; i < 2 && ok; i++) { /* flags, dims */
        ok = read_elem(c, s, p, end, &e, "") == SHIMMY_OK;
        p = e.next;
    }
    if (ok && read_elem(c, s, p, end, &e, "") == SHIMMY_OK && e.nbytes > 0 &&
        e.nbytes < sizeof save && src_read(s, e.data, save, (size_t)e.nbytes) == 0)
        save[e.nbytes] = '\0';
    memcpy(c->var, save, sizeof save);
    c->err = err;
}

/* Inflates the zlib stream of nbytes at off. strict: the stream must end
 * exactly at the end of the input with a valid checksum; otherwise whatever
 * inflates is returned (used to recover the name of a truncated variable).
 * A failure names the variable when its start could be inflated. */
static shimmy_status inflate_var(chk *c, FILE *fp, uint64_t off, uint64_t nbytes,
                                 int strict, unsigned char **out, uint64_t *outlen)
{
    *out = NULL;
    *outlen = 0;
    z_stream zs;
    memset(&zs, 0, sizeof zs);
    if (inflateInit(&zs) != Z_OK)
        return shimmy_errf(c->err, c->errlen, SHIMMY_ERR_NOMEM, "out of memory");
    unsigned char in[65536];
    uint64_t remaining = nbytes, cap = 0;
    unsigned char *buf = NULL;
    char why[200] = "";
    int nomem = 0;
    if (fseeko(fp, (off_t)off, SEEK_SET) != 0)
        snprintf(why, sizeof why, "cannot read compressed data");
    while (why[0] == '\0') {
        if (zs.avail_in == 0 && remaining > 0) {
            size_t m = remaining < sizeof in ? (size_t)remaining : sizeof in;
            if (fread(in, 1, m, fp) != m) {
                snprintf(why, sizeof why, "cannot read compressed data");
                break;
            }
            remaining -= m;
            zs.next_in = in;
            zs.avail_in = (uInt)m;
        }
        if (zs.avail_out == 0) {
            uint64_t ncap = cap ? 2 * cap : (nbytes < 4096 ? 16384 : 4 * nbytes);
            if (ncap > MAX_INFLATED) {
                snprintf(why, sizeof why, "compressed data inflate to more than 2^40 bytes");
                break;
            }
            unsigned char *nb = realloc(buf, (size_t)ncap);
            if (nb == NULL) {
                nomem = 1;
                break;
            }
            buf = nb;
            zs.next_out = buf + zs.total_out;
            zs.avail_out = (uInt)(ncap - zs.total_out < UINT32_MAX ? ncap - zs.total_out
                                                                     : UINT32_MAX);
            cap = ncap;
        }
        int ret = inflate(&zs, Z_NO_FLUSH);
        if (ret == Z_OK)
            continue;
        if (ret == Z_STREAM_END) {
            if (zs.avail_in > 0 || remaining > 0)
                snprintf(why, sizeof why, "%llu bytes follow the end of the compressed "
                         "stream (corrupt compressed data)",
                         (unsigned long long)(zs.avail_in + remaining));
            break;
        }
        if (ret == Z_BUF_ERROR && (zs.avail_out == 0 || zs.avail_in > 0 || remaining > 0))
            continue; /* needs more output space or input: the loop provides it */
        if (ret == Z_BUF_ERROR)
            snprintf(why, sizeof why, "compressed data end before the end of the zlib "
                     "stream (truncated or corrupt)");
        else
            snprintf(why, sizeof why, "compressed data are corrupt (zlib: %s)",
                     zs.msg ? zs.msg : "error");
        break;
    }
    uint64_t len = zs.total_out;
    inflateEnd(&zs);
    if (nomem) {
        free(buf);
        return shimmy_errf(c->err, c->errlen, SHIMMY_ERR_NOMEM,
                           "%s: out of memory inflating a variable", c->path);
    }
    if (why[0] != '\0' && strict) {
        if (len >= 8 && c->var[0] == '\0') {
            src m = {.fp = NULL, .mem = buf, .size = len};
            peek_name(c, &m, 8, len);
        }
        free(buf);
        return fail(c, "%s", why);
    }
    *out = buf;
    *outlen = len;
    return SHIMMY_OK;
}

static shimmy_status check_v5(chk *c, FILE *fp, uint64_t size, const unsigned char *hdr,
                              ingest_mat_info *info)
{
    info->format = INGEST_FORMAT_MAT_V5;
    info->big_endian = hdr[126] == 'M';
    c->swap = info->big_endian != host_big_endian();
    src file = {.fp = fp, .mem = NULL, .size = size};
    uint64_t off = 128;
    while (off < size) {
        uint64_t rest = size - off;
        unsigned char tag[8] = {0};
        c->index++;
        c->var[0] = '\0';
        if (src_read(&file, off, tag, rest < 8 ? (size_t)rest : 8) != 0)
            return fail(c, "cannot read at offset %llu", (unsigned long long)off);
        if (rest < 8) {
            static const unsigned char zero[8] = {0};
            if (memcmp(tag, zero, (size_t)rest) == 0)
                break; /* padding */
            return fail(c, "the file ends inside the variable's header (truncated)");
        }
        uint32_t type = get_u32(tag, c->swap);
        uint64_t nbytes = get_u32(tag + 4, c->swap);
        if (type != MI_MATRIX && type != MI_COMPRESSED)
            return fail(c, "element at offset %llu has type %u, not a variable (corrupt "
                        "file)", (unsigned long long)off, (unsigned)type);
        if (nbytes > rest - 8) {
            if (type == MI_MATRIX) {
                peek_name(c, &file, off + 8, size);
            } else {
                unsigned char *part = NULL;
                uint64_t plen = 0;
                if (inflate_var(c, fp, off + 8, rest - 8, 0, &part, &plen) == SHIMMY_OK &&
                    plen >= 8) {
                    src m = {.fp = NULL, .mem = part, .size = plen};
                    peek_name(c, &m, 8, plen);
                }
                free(part);
            }
            return fail(c, "needs %llu bytes at offset %llu, the file has only %llu more: "
                        "the file is truncated or corrupt",
                        (unsigned long long)nbytes, (unsigned long long)(off + 8),
                        (unsigned long long)(rest - 8));
        }
        shimmy_status st;
        if (type == MI_MATRIX) {
            st = check_matrix(c, &file, off + 8, nbytes, 0);
        } else {
            info->compressed = 1;
            unsigned char *buf = NULL;
            uint64_t len = 0;
            st = inflate_var(c, fp, off + 8, nbytes, 1, &buf, &len);
            if (st == SHIMMY_OK) {
                src m = {.fp = NULL, .mem = buf, .size = len};
                elem e;
                st = read_elem(c, &m, 0, len, &e, "the compressed variable");
                if (st == SHIMMY_OK && e.type != MI_MATRIX)
                    st = fail(c, "compressed element holds type %u, not a variable",
                              (unsigned)e.type);
                if (st == SHIMMY_OK)
                    st = check_matrix(c, &m, e.data, e.nbytes, 0);
            }
            free(buf);
        }
        if (st != SHIMMY_OK)
            return st;
        off += 8 + nbytes;
    }
    info->n_vars = c->index;
    return SHIMMY_OK;
}

/* ------------------------------------------------------------ v4 -- */

/* A v4 header: type = M*1000 + O*100 + P*10 + T (M byte order, O = 0,
 * P data type 0..5, T 0 numeric / 1 text / 2 sparse). Returns the element
 * size (bytes) when valid, else 0. */
static unsigned v4_header(const unsigned char *h, int swap, uint32_t v[5])
{
    for (int i = 0; i < 5; i++)
        v[i] = get_u32(h + 4 * i, swap);
    uint32_t type = v[0];
    unsigned m = type / 1000, o = (type / 100) % 10, p = (type / 10) % 10, t = type % 10;
    if (type > 1052 || m > 1 || o != 0 || p > 5 || t > 2)
        return 0;
    if (v[1] > INT32_MAX || v[2] > INT32_MAX || v[3] > 1 || v[4] < 1 || v[4] > MAX_NAME)
        return 0;
    static const unsigned sizes[] = {8, 4, 4, 2, 2, 1};
    return sizes[p];
}

static int looks_like_v4(const unsigned char *h, size_t n, int *swap)
{
    uint32_t v[5];
    if (n < 20)
        return 0;
    for (int s = 0; s < 2; s++)
        if (v4_header(h, s, v) != 0) {
            *swap = s;
            return 1;
        }
    return 0;
}

static shimmy_status check_v4(chk *c, FILE *fp, uint64_t size, int swap,
                              ingest_mat_info *info)
{
    info->format = INGEST_FORMAT_MAT_V4;
    c->swap = swap;
    info->big_endian = swap != host_big_endian();
    src file = {.fp = fp, .mem = NULL, .size = size};
    uint64_t off = 0;
    while (off < size) {
        unsigned char h[20];
        uint32_t v[5];
        c->index++;
        c->var[0] = '\0';
        if (size - off < 20)
            return fail(c, "the file ends inside a v4 header (truncated)");
        if (src_read(&file, off, h, sizeof h) != 0)
            return fail(c, "cannot read at offset %llu", (unsigned long long)off);
        unsigned esize = v4_header(h, swap, v);
        if (esize == 0)
            return fail(c, "not a valid v4 header at offset %llu (corrupt file)",
                        (unsigned long long)off);
        uint64_t rest = size - off - 20, namlen = v[4];
        char name[MAX_NAME];
        if (namlen <= rest && src_read(&file, off + 20, name, (size_t)namlen) == 0) {
            size_t n = namlen < sizeof c->var ? (size_t)namlen : sizeof c->var - 1;
            memcpy(c->var, name, n);
            c->var[n] = '\0';
            if (name[namlen - 1] != '\0')
                return fail(c, "v4 name is not NUL-terminated (corrupt file)");
        }
        uint64_t data = (uint64_t)v[1] * v[2];
        if (data > MAX_NUMEL)
            return fail(c, "%ux%u exceeds 2^48 elements", v[1], v[2]);
        data *= (uint64_t)esize * (v[3] ? 2u : 1u);
        if (namlen > rest || data > rest - namlen)
            return fail(c, "needs %llu bytes, the file has only %llu more: the file is "
                        "truncated",
                        (unsigned long long)(namlen + data), (unsigned long long)rest);
        off += 20 + namlen + data;
    }
    info->n_vars = c->index;
    return SHIMMY_OK;
}

/* ---------------------------------------------------------- entry -- */

/* ------------------------------------------------- checked files -- */

/*
 * A compressed v5 file that passed the check is not checked again while it
 * is the same file: a segmented analysis reads a long recording once per
 * segment, and the check of a compressed file inflates every variable
 * (5 s for the one-hour benchmark record). The same file: device, inode, size, modification and
 * status-change times, and only a file whose status changed at least
 * CHECKED_AGE_S before it was checked is kept. The status-change time
 * cannot be set back (the kernel sets it to the present on every change of
 * the file, including a changed modification time), and a file changed
 * after being kept gets one at least CHECKED_AGE_S later: never the same,
 * though file times have only the kernel tick's resolution (a file
 * rewritten within a tick keeps its times, which is why a fresh file is
 * not kept).
 */
#define CHECKED_FILES 4
#define CHECKED_AGE_S 2

typedef struct checked_file {
    int used;
    dev_t dev;
    ino_t ino;
    off_t size;
    struct timespec mtime, ctime;
    ingest_mat_info info; /* opaque owned */
} checked_file;

static checked_file checked[CHECKED_FILES];
static size_t checked_next, checked_hits;
static pthread_mutex_t checked_lock = PTHREAD_MUTEX_INITIALIZER;

static int same_time(const struct timespec *a, const struct timespec *b)
{
    return a->tv_sec == b->tv_sec && a->tv_nsec == b->tv_nsec;
}

static int same_file(const checked_file *k, const struct stat *sb)
{
    return k->used && k->dev == sb->st_dev && k->ino == sb->st_ino &&
           k->size == sb->st_size && same_time(&k->mtime, &sb->st_mtim) &&
           same_time(&k->ctime, &sb->st_ctim);
}

/* A copy of from into dst (opaque list duplicated); -1 out of memory. */
static int copy_info(ingest_mat_info *dst, const ingest_mat_info *from)
{
    *dst = *from;
    dst->opaque = NULL;
    if (from->n_opaque == 0)
        return 0;
    dst->opaque = malloc(from->n_opaque * sizeof *dst->opaque);
    if (dst->opaque == NULL) {
        dst->n_opaque = 0;
        return -1;
    }
    memcpy(dst->opaque, from->opaque, from->n_opaque * sizeof *dst->opaque);
    return 0;
}

/* 1 (info filled) when path is a file kept as checked. */
static int checked_before(const char *path, const struct stat *sb, ingest_mat_info *info)
{
    int hit = 0;
    pthread_mutex_lock(&checked_lock);
    for (size_t i = 0; i < CHECKED_FILES && !hit; i++)
        if (same_file(&checked[i], sb))
            hit = copy_info(info, &checked[i].info) == 0;
    checked_hits += (size_t)hit;
    pthread_mutex_unlock(&checked_lock);
    (void)path;
    return hit;
}

/* Keeps a file that passed the check, when it is old enough and did not
 * change while it was checked (before: its status then). */
static void keep_checked(const char *path, const struct stat *before, time_t started,
                         const ingest_mat_info *info)
{
    struct stat sb;
    if (info->format != INGEST_FORMAT_MAT_V5 || !info->compressed)
        return; /* the check of the others is a walk of their structure */
    if (stat(path, &sb) != 0 || sb.st_dev != before->st_dev || sb.st_ino != before->st_ino ||
        sb.st_size != before->st_size || !same_time(&sb.st_mtim, &before->st_mtim) ||
        !same_time(&sb.st_ctim, &before->st_ctim) ||
        !(sb.st_ctim.tv_sec + CHECKED_AGE_S <= started))
        return;
    checked_file k = {.used = 1, .dev = sb.st_dev, .ino = sb.st_ino, .size = sb.st_size,
                      .mtime = sb.st_mtim, .ctime = sb.st_ctim};
    if (copy_info(&k.info, info) != 0)
        return;
    pthread_mutex_lock(&checked_lock);
    checked_file *slot = &checked[checked_next];
    checked_next = (checked_next + 1) % CHECKED_FILES;
    free(slot->info.opaque);
    *slot = k;
    pthread_mutex_unlock(&checked_lock);
}

static shimmy_status check_file(const char *path, ingest_mat_info *info, char *err,
                                size_t errlen);

size_t ingest_mat_check_hits(void)
{
    pthread_mutex_lock(&checked_lock);
    size_t n = checked_hits;
    pthread_mutex_unlock(&checked_lock);
    return n;
}

shimmy_status ingest_mat_check(const char *path, ingest_mat_info *info, char *err,
                               size_t errlen)
{
    memset(info, 0, sizeof *info);
    struct stat sb;
    time_t started = time(NULL);
    int known = stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
    if (known && checked_before(path, &sb, info))
        return SHIMMY_OK;
    shimmy_status st = check_file(path, info, err, errlen);
    if (st == SHIMMY_OK && known)
        keep_checked(path, &sb, started, info);
    return st;
}

static shimmy_status check_file(const char *path, ingest_mat_info *info, char *err,
                                size_t errlen)
{
    memset(info, 0, sizeof *info);
    chk c = {.path = path, .err = err, .errlen = errlen, .info = info};
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot open: %s", path,
                           strerror(errno));
    shimmy_status st;
    unsigned char hdr[128], sig[8];
    static const unsigned char hdf5_sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    off_t end = fseeko(fp, 0, SEEK_END) == 0 ? ftello(fp) : -1;
    uint64_t size = end > 0 ? (uint64_t)end : 0;
    if (end < 0 || fseeko(fp, 0, SEEK_SET) != 0) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot read: %s", path,
                         strerror(errno));
        goto done;
    }
    size_t got = fread(hdr, 1, sizeof hdr, fp);
    int swap = 0;
    if (size == 0) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: empty file, not a MAT-file",
                         path);
    } else if (got == sizeof hdr && ((hdr[126] == 'I' && hdr[127] == 'M') ||
                                     (hdr[126] == 'M' && hdr[127] == 'I'))) {
        /* The header decides the version: an HDF5 signature at 512 alone
         * does not make a v7.3 file (a v4 or v5 file may hold those bytes,
         * and matio would then read it unchecked). */
        unsigned ver = hdr[126] == 'I' ? hdr[124] | (unsigned)hdr[125] << 8
                                       : (unsigned)hdr[124] << 8 | hdr[125];
        int has_hdf5 = size >= 520 && fseeko(fp, 512, SEEK_SET) == 0 &&
                       fread(sig, 1, 8, fp) == 8 && memcmp(sig, hdf5_sig, 8) == 0;
        if (ver == 0x0100) {
            st = check_v5(&c, fp, size, hdr, info);
        } else if (ver == 0x0200 && has_hdf5) {
            info->format = INGEST_FORMAT_MAT_V73;
            st = ingest_mat_check_hdf5(path, fp, size, 512, err, errlen);
        } else if (ver == 0x0200) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                             "%s: MAT v7.3 header but no HDF5 data at byte 512: the file "
                             "is truncated or corrupt", path);
        } else
            st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                             "%s: MAT header with unknown version 0x%04x", path, ver);
    } else if (looks_like_v4(hdr, got, &swap)) {
        st = check_v4(&c, fp, size, swap, info);
    } else if ((got >= 8 && memcmp(hdr, hdf5_sig, 8) == 0) ||
               (size >= 520 && fseeko(fp, 512, SEEK_SET) == 0 && fread(sig, 1, 8, fp) == 8 &&
                memcmp(sig, hdf5_sig, 8) == 0)) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                         "%s: an HDF5 file, but not a MAT v7.3 file (no MAT-file header "
                         "of version 0x0200 in its first 128 bytes); save it with MATLAB "
                         "-v7.3, or with hdf5storage, which write that header", path);
    } else if (got >= 6 && memcmp(hdr, "MATLAB", 6) == 0) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                         "%s: the MAT-file header is incomplete (%llu bytes): the file is "
                         "truncated", path, (unsigned long long)size);
    } else {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                         "%s: not a MAT-file (no v5 header, no HDF5 signature, no valid "
                         "v4 record)", path);
    }
done:
    fclose(fp);
    if (st != SHIMMY_OK) {
        ingest_mat_info_release(info);
        memset(info, 0, sizeof *info);
    }
    return st;
}
