/* atomic_file.c - outputs written to a temporary file, then renamed. */
#include "common/common.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* mkstemp creates the file with mode 0600; an output is a normal file for
 * its readers, so give it the mode a plain fopen would: 0666 less the umask.
 * (umask can only be read by setting it; this runs in the single-threaded
 * command layer's call path and restores it at once.) */
static void set_default_mode(int fd)
{
    mode_t mask = umask(0);
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0) {
        /* keep 0600: still a correct, if private, output */
    }
}

static char *temp_path(const char *path, shimmy_status *st, char *err, size_t errlen);

shimmy_status shimmy_temp_path(const char *path, char **out, char *err, size_t errlen)
{
    shimmy_status st;
    *out = temp_path(path, &st, err, errlen);
    return st;
}

/* The temporary beside path; *st says why not (out of memory, or the
 * directory refuses it). */
static char *temp_path(const char *path, shimmy_status *st, char *err, size_t errlen)
{
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    const char *base = path + dirlen;
    size_t n = dirlen + 1 + strlen(base) + strlen(".tmpXXXXXX") + 1;
    char *tmp = malloc(n);
    if (tmp == NULL) {
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
        return NULL;
    }
    snprintf(tmp, n, "%.*s.%s.tmpXXXXXX", (int)dirlen, path, base);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_IO,
                          "%s: cannot create a temporary file beside it: %s", path,
                          strerror(errno));
        free(tmp);
        return NULL;
    }
    set_default_mode(fd);
    close(fd);
    *st = SHIMMY_OK;
    return tmp;
}

shimmy_status shimmy_rename_into(const char *tmp_path, const char *path,
                                 char *err, size_t errlen)
{
    if (rename(tmp_path, path) != 0) {
        int e = errno;
        remove(tmp_path);
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot rename into place: %s",
                           path, strerror(e));
    }
    return SHIMMY_OK;
}

shimmy_status shimmy_commit_temp(const char *tmp_path, const char *path, char *err,
                                size_t errlen)
{
    int fd = open(tmp_path, O_RDONLY);
    struct stat st;
    int e = 0;
    if (fd < 0 || fstat(fd, &st) != 0 || fsync(fd) != 0)
        e = errno;
    if (fd >= 0)
        close(fd);
    if (e == 0 && st.st_size == 0)
        e = ENOSPC; /* a library that lost every write leaves an empty file */
    if (e != 0) {
        remove(tmp_path);
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: write failed: %s", path,
                           strerror(e));
    }
    return shimmy_rename_into(tmp_path, path, err, errlen);
}

shimmy_status shimmy_afile_open(shimmy_afile *af, const char *path, char *err,
                                size_t errlen)
{
    memset(af, 0, sizeof *af);
    if (strcmp(path, "-") == 0) {
        af->fp = stdout;
        return SHIMMY_OK;
    }
    af->path = shimmy_strdup(path);
    if (af->path == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    shimmy_status st;
    af->tmp_path = temp_path(path, &st, err, errlen);
    if (af->tmp_path == NULL) {
        shimmy_afile_abort(af);
        return st;
    }
    af->fp = fopen(af->tmp_path, "wb");
    if (af->fp == NULL) {
        st = shimmy_errf(err, errlen, errno == ENOMEM ? SHIMMY_ERR_NOMEM : SHIMMY_ERR_IO,
                         "%s: cannot write: %s", path, strerror(errno));
        shimmy_afile_abort(af);
        return st;
    }
    return SHIMMY_OK;
}

shimmy_status shimmy_afile_commit(shimmy_afile *af, char *err, size_t errlen)
{
    if (af->tmp_path == NULL) { /* stdout */
        int bad = fflush(af->fp) != 0 || ferror(af->fp);
        af->fp = NULL;
        if (bad)
            return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "standard output: write failed: %s",
                               strerror(errno));
        return SHIMMY_OK;
    }
    int bad = fflush(af->fp) != 0 || ferror(af->fp) || fsync(fileno(af->fp)) != 0;
    int e = errno;
    bad |= fclose(af->fp) != 0;
    af->fp = NULL;
    shimmy_status st = SHIMMY_OK;
    if (bad) {
        remove(af->tmp_path);
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: write failed: %s", af->path,
                         strerror(e));
    } else {
        st = shimmy_rename_into(af->tmp_path, af->path, err, errlen);
    }
    free(af->tmp_path);
    free(af->path);
    af->tmp_path = af->path = NULL;
    return st;
}

shimmy_status shimmy_afile_fail(shimmy_afile *af, char *err, size_t errlen)
{
    int e = errno;
    const char *path = af->path != NULL ? af->path : "standard output";
    shimmy_status st = e != 0 ? shimmy_errf(err, errlen, SHIMMY_ERR_IO,
                                            "%s: write failed: %s", path, strerror(e))
                              : shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: write failed",
                                            path);
    shimmy_afile_abort(af);
    return st;
}

void shimmy_afile_abort(shimmy_afile *af)
{
    if (af->fp != NULL && af->fp != stdout)
        fclose(af->fp);
    if (af->tmp_path != NULL)
        remove(af->tmp_path);
    free(af->tmp_path);
    free(af->path);
    memset(af, 0, sizeof *af);
}
