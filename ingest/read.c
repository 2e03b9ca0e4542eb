/* read.c - chooses the reader for a recording file by content, then name;
 * reads standard input ("-") through a temporary file; converts UTF-16 and
 * Windows-1252 / Latin-1 text to UTF-8 (iconv) before the CSV reader; then
 * the time bases (timebase.c) and a [recording] rate. */
#include "ingest/csv_internal.h"
#include "ingest/ingest.h"

#include <errno.h>
#include <fcntl.h>
#include <iconv.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

/* MAT v5/v7 header: 116 bytes of text starting "MATLAB 5.0 MAT-file";
 * v7.3 files are HDF5 with a 512-byte user block carrying the same text and
 * the HDF5 signature at offset 512. v4 files have no signature (a 20-byte
 * header of five int32), so they are recognised by the extension. */
static int looks_like_mat(const unsigned char *head, size_t n)
{
    static const char mat5[] = "MATLAB 5.0 MAT-file";
    static const char mat73[] = "MATLAB 7.3 MAT-file";
    return (n >= sizeof mat5 - 1 && memcmp(head, mat5, sizeof mat5 - 1) == 0) ||
           (n >= sizeof mat73 - 1 && memcmp(head, mat73, sizeof mat73 - 1) == 0);
}

static int has_extension(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && strcasecmp(path + n - e, ext) == 0;
}

/* Bytes examined to choose the encoding. */
#define ENCODING_HEAD ((size_t)1 << 20)
#define COPY_BLOCK ((size_t)1 << 16)

/* A temporary file in TMPDIR (or /tmp), already unlinked when name is
 * NULL; else its path is left in name (size len) for the caller to unlink. */
static int temp_file(char *name, size_t len)
{
    const char *dir = getenv("TMPDIR");
    char buf[4096];
    snprintf(buf, sizeof buf, "%s/shimmy-input-XXXXXX", dir != NULL && dir[0] ? dir : "/tmp");
    int fd = mkstemp(buf);
    if (fd < 0)
        return -1;
    if (name != NULL)
        snprintf(name, len, "%s", buf);
    else
        unlink(buf);
    return fd;
}

static int write_all(int fd, const char *p, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* Copies standard input into a named temporary file (its path in name). */
static shimmy_status stdin_to_file(char *name, size_t len, char *err, size_t errlen)
{
    int fd = temp_file(name, len);
    if (fd < 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO,
                           "stdin: cannot create a temporary file: %s", strerror(errno));
    char *buf = malloc(COPY_BLOCK);
    shimmy_status st = buf == NULL ? SHIMMY_ERR_NOMEM : SHIMMY_OK;
    while (st == SHIMMY_OK) {
        ssize_t r = read(STDIN_FILENO, buf, COPY_BLOCK);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "stdin: read error: %s",
                             strerror(errno));
        if (r <= 0)
            break;
        if (write_all(fd, buf, (size_t)r) != 0)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO,
                             "stdin: cannot write the temporary copy: %s", strerror(errno));
    }
    if (st == SHIMMY_ERR_NOMEM)
        shimmy_errf(err, errlen, st, "out of memory");
    free(buf);
    if (close(fd) != 0 && st == SHIMMY_OK)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "stdin: cannot write the temporary copy");
    if (st != SHIMMY_OK)
        unlink(name);
    return st;
}

/* The encoding the head of a text file is in, for iconv: NULL for UTF-8
 * (with or without a byte-order mark). UTF-16 by its byte-order mark or by
 * NUL bytes at every other position; Windows-1252 when bytes are not UTF-8
 * (Latin-1 differs only in 0x80-0x9F, which Windows-1252 uses for
 * printable characters). */
static const char *detect_encoding(const unsigned char *h, size_t n)
{
    if (n >= 2 && ((h[0] == 0xFF && h[1] == 0xFE) || (h[0] == 0xFE && h[1] == 0xFF)))
        return "UTF-16";
    if (n >= 4 && h[1] == 0 && h[3] == 0 && h[0] != 0 && h[2] != 0)
        return "UTF-16LE";
    if (n >= 4 && h[0] == 0 && h[2] == 0 && h[1] != 0 && h[3] != 0)
        return "UTF-16BE";
    if (memchr(h, 0, n) != NULL)
        return NULL; /* binary: the CSV reader says so */
    size_t bad;
    /* a UTF-8 sequence cut at the end of the head is not an error */
    size_t m = n;
    while (m > 0 && n - m < 4 && (h[m - 1] & 0xC0) == 0x80)
        m--;
    if (m > 0 && h[m - 1] >= 0xC0)
        m--;
    if (ingest_csv_utf8_invalid((const char *)h, m == 0 ? n : m, &bad))
        return "WINDOWS-1252";
    return NULL;
}

/* Converts fd (from its start) from `from` to UTF-8 into a new unlinked
 * temporary file; *out its descriptor. Windows-1252 falls back to
 * ISO-8859-1 for its five undefined bytes. */
static shimmy_status convert(const char *path, int fd, const char *from, int *out,
                             const char **used, char *err, size_t errlen)
{
    *out = -1;
    *used = from;
    for (int attempt = 0; attempt < 2; attempt++) {
        iconv_t cd = iconv_open("UTF-8", *used);
        if (cd == (iconv_t)-1)
            return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                               "%s: cannot convert from %s (iconv: %s)", path, *used,
                               strerror(errno));
        int tf = temp_file(NULL, 0);
        char *in = malloc(COPY_BLOCK + 8), *ob = malloc(4 * COPY_BLOCK + 64);
        shimmy_status st = SHIMMY_OK;
        int eilseq = 0;
        size_t keep = 0;
        off_t off = 0;
        if (tf < 0 || in == NULL || ob == NULL)
            st = shimmy_errf(err, errlen, tf < 0 ? SHIMMY_ERR_IO : SHIMMY_ERR_NOMEM,
                             "%s: cannot convert the text to UTF-8: %s", path,
                             tf < 0 ? strerror(errno) : "out of memory");
        while (st == SHIMMY_OK) {
            ssize_t r = pread(fd, in + keep, COPY_BLOCK, off);
            if (r < 0 && errno == EINTR)
                continue;
            if (r < 0) {
                st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: read error: %s", path,
                                 strerror(errno));
                break;
            }
            off += r;
            size_t left = keep + (size_t)r;
            char *ip = in, *op = ob;
            size_t ol = 4 * COPY_BLOCK + 64;
            size_t rc = left > 0 ? iconv(cd, &ip, &left, &op, &ol) : 0;
            if (rc == (size_t)-1 && errno == EILSEQ) {
                eilseq = 1;
                break;
            }
            if (write_all(tf, ob, (size_t)(op - ob)) != 0) {
                st = shimmy_errf(err, errlen, SHIMMY_ERR_IO,
                                 "%s: cannot write the converted text: %s", path,
                                 strerror(errno));
                break;
            }
            memmove(in, ip, left); /* an incomplete sequence at the block end */
            keep = left;
            if (r == 0) {
                if (keep > 0)
                    st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                                     "%s: the file ends inside a %s character", path, *used);
                break;
            }
        }
        iconv_close(cd);
        free(in);
        free(ob);
        if (st == SHIMMY_OK && !eilseq) {
            *out = tf;
            return SHIMMY_OK;
        }
        if (tf >= 0)
            close(tf);
        if (st != SHIMMY_OK)
            return st;
        if (strcmp(*used, "WINDOWS-1252") != 0)
            return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                               "%s: byte %lld is not %s text", path, (long long)off, *used);
        *used = "ISO-8859-1"; /* never fails */
    }
    return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: cannot convert the text", path);
}

/* The CSV reader, after converting the text to UTF-8 when it is not. */
static shimmy_status read_text(const char *path, const char *name, const char *encoding,
                               const ingest_read_options *o, ingest_recording *rec, char *err,
                               size_t errlen)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot open: %s", name,
                           strerror(errno));
    struct stat sb;
    if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        close(fd);
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: not a regular file", name);
    }
    const char *from = encoding;
    if (from == NULL) {
        size_t want = (off_t)ENCODING_HEAD < sb.st_size ? ENCODING_HEAD : (size_t)sb.st_size;
        unsigned char *h = malloc(want ? want : 1);
        if (h == NULL) {
            close(fd);
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        }
        ssize_t got = pread(fd, h, want, 0);
        from = got > 0 ? detect_encoding(h, (size_t)got) : NULL;
        free(h);
    } else if (strcasecmp(from, "utf-8") == 0 || strcasecmp(from, "utf8") == 0)
        from = NULL;
    shimmy_status st;
    const char *used = NULL;
    if (from != NULL) {
        int cfd;
        st = convert(name, fd, from, &cfd, &used, err, errlen);
        close(fd);
        if (st != SHIMMY_OK)
            return st;
        fd = cfd;
    }
    st = ingest_csv_read_fd(name, fd, o, rec, err, errlen);
    close(fd);
    if (st == SHIMMY_OK && used != NULL)
        ingest_recording_note(rec, "the text is %s%s: converted to UTF-8 (iconv)", used,
                              encoding != NULL ? " (gear file)" : "");
    return st;
}

shimmy_status ingest_read(const char *path, const ingest_read_options *opt,
                          ingest_recording *rec, char *err, size_t errlen)
{
    ingest_read_options o;
    if (opt != NULL)
        o = *opt;
    else
        ingest_read_options_init(&o);
    char tmp[4200] = "";
    const char *file = path, *name = path;
    if (strcmp(path, "-") == 0) {
        shimmy_status st = stdin_to_file(tmp, sizeof tmp, err, errlen);
        if (st != SHIMMY_OK)
            return st;
        file = tmp;
        name = "stdin";
    }
    FILE *fp = fopen(file, "rb");
    if (fp == NULL) {
        if (tmp[0] != '\0')
            unlink(tmp);
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot open: %s", name,
                           strerror(errno));
    }
    unsigned char head[128];
    size_t n = fread(head, 1, sizeof head, fp);
    fclose(fp);
    int mat = looks_like_mat(head, n) || has_extension(path, ".mat");
    /* A CSV file with a given rate is still read with its time column, if it
     * has one, so that the two are compared (ingest_apply_rate). */
    double rate = 0.0;
    if (!mat && o.rate_hz > 0.0 && o.time_name == NULL) {
        rate = o.rate_hz;
        o.rate_hz = 0.0;
    }
    shimmy_status st = mat ? ingest_read_mat(file, &o, rec, err, errlen)
                           : read_text(file, name, o.encoding, &o, rec, err, errlen);
    if (tmp[0] != '\0')
        unlink(tmp);
    if (st != SHIMMY_OK)
        return st;
    st = ingest_recording_regularise(rec, err, errlen);
    if (st == SHIMMY_OK)
        st = ingest_check_time_unit(rec, err, errlen);
    if (st == SHIMMY_OK && rate > 0.0)
        st = ingest_apply_rate(rec, rate, o.start_s, err, errlen);
    if (st == SHIMMY_OK && rec->notes_lost)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "%s", name);
        ingest_recording_release(rec);
    }
    return st;
}
