/*
 * mat_file.c - opening a MAT-file with matio and reading all of its
 * variables, with matio's log messages captured as error text.
 */
#include "ingest/mat_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/*
 * matio has one process-wide log function (Mat_LogInitFunc), so the
 * messages of the current call are kept per thread. Only the first error
 * and the first warning are kept: later messages are usually consequences.
 */
static _Thread_local char log_error[512];
static _Thread_local char log_warning[512];
static _Thread_local int log_in_hdf5_stack; /* log_error holds an HDF5 entry */

/* matio forwards HDF5's error stack one entry per message, outermost first
 * ("HDF5 error #000 in H5Fopen() ... minor: Unable to open file", then
 * "#001", ...). The innermost entry of the first stack says what is wrong
 * ("File has been truncated"), so it replaces the outer ones. */
static int hdf5_entry(const char *message)
{
    static const char prefix[] = "HDF5 error #";
    if (strncmp(message, prefix, sizeof prefix - 1) != 0)
        return 0;
    const char *num = message + sizeof prefix - 1;
    int first = num[0] == '0' && num[1] == '0' && num[2] == '0';
    if (first && log_error[0] != '\0') {
        log_in_hdf5_stack = 0; /* a second stack: a consequence of the first */
        return 1;
    }
    if (!first && !log_in_hdf5_stack)
        return 1;
    const char *major = strstr(message, "major: ");
    const char *minor = strstr(message, "minor: ");
    int mj = major ? (int)strcspn(major + 7, "\n") : 0;
    int mn = minor ? (int)strcspn(minor + 7, "\n") : 0;
    snprintf(log_error, sizeof log_error, "HDF5: %.*s (%.*s)", mn, minor ? minor + 7 : "",
             mj, major ? major + 7 : "");
    log_in_hdf5_stack = 1;
    return 1;
}

static void capture(int level, char *message)
{
    char *dst = NULL;
    if (message == NULL)
        return;
    if (level & (MATIO_LOG_LEVEL_ERROR | MATIO_LOG_LEVEL_CRITICAL)) {
        if (hdf5_entry(message))
            return;
        log_in_hdf5_stack = 0;
        dst = log_error;
    } else if (level & MATIO_LOG_LEVEL_WARNING) {
        dst = log_warning;
    }
    if (dst == NULL || dst[0] != '\0')
        return;
    size_t n = strcspn(message, "\n");
    if (n >= sizeof log_error)
        n = sizeof log_error - 1;
    memcpy(dst, message, n);
    dst[n] = '\0';
}

void ingest_mat_log_begin(void)
{
    Mat_LogInitFunc("shimmy", capture);
    log_error[0] = '\0';
    log_warning[0] = '\0';
    log_in_hdf5_stack = 0;
}

const char *ingest_mat_log_message(int with_warnings)
{
    if (log_error[0] != '\0')
        return log_error;
    if (with_warnings && log_warning[0] != '\0')
        return log_warning;
    return NULL;
}

void ingest_mat_file_release(ingest_mat_file *f)
{
    if (f == NULL)
        return;
    for (size_t i = 0; i < f->n; i++)
        Mat_VarFree(f->vars[i]);
    free(f->vars);
    memset(f, 0, sizeof *f);
}

shimmy_status ingest_mat_file_read(const char *path, ingest_mat_file *f, char *err,
                                   size_t errlen)
{
    memset(f, 0, sizeof *f);
    ingest_mat_info info;
    shimmy_status st = ingest_mat_check(path, &info, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    ingest_mat_log_begin();
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (mat == NULL) {
        const char *msg = ingest_mat_log_message(1);
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: cannot read as MAT-file%s%s",
                           path, msg ? ": " : "", msg ? msg : "");
    }
    f->info = info;
    size_t cap = 0, seen = 0;
    for (;;) {
        matvar_t *v = Mat_VarReadNext(mat);
        const char *msg = ingest_mat_log_message(0);
        if (msg != NULL) {
            if (v != NULL && v->name != NULL && v->name[0] != '\0')
                st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: variable '%s': %s",
                                 path, v->name, msg);
            else if (seen == 0)
                st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: %s", path, msg);
            else
                st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: variable %zu: %s",
                                 path, seen + 1, msg);
            Mat_VarFree(v);
            break;
        }
        if (v == NULL)
            break;
        seen++;
        /* An unnamed uint8 array is MATLAB's subsystem data (function handle
         * workspaces, class definitions), not user data. Any other unnamed
         * variable is one matio failed to decode. */
        if (v->name == NULL || v->name[0] == '\0') {
            int subsystem = v->class_type == MAT_C_UINT8;
            Mat_VarFree(v);
            if (subsystem)
                continue;
            st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                             "%s: variable %zu cannot be decoded (no name, class or "
                             "dimensions)", path, seen);
            break;
        }
        if (f->n == cap) {
            size_t ncap = cap ? 2 * cap : 16;
            matvar_t **nv = realloc(f->vars, ncap * sizeof *nv);
            if (nv == NULL) {
                Mat_VarFree(v);
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            f->vars = nv;
            cap = ncap;
        }
        f->vars[f->n++] = v;
    }
    /* v4/v5: the check counted the variables; matio must have read them all. */
    if (st == SHIMMY_OK && info.n_vars != 0 && seen != info.n_vars) {
        const char *msg = ingest_mat_log_message(1);
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                         "%s: matio read %zu of %zu variables%s%s", path, seen, info.n_vars,
                         msg ? ": " : "", msg ? msg : "");
    }
    Mat_Close(mat);
    if (st != SHIMMY_OK)
        ingest_mat_file_release(f);
    return st;
}
