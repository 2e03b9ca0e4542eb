/*
 * mat_file.c - opening a MAT-file with matio and reading all of its
 * variables, with matio's log messages captured as error text.
 */
#include "ingest/mat_internal.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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
    if (f->mat != NULL)
        Mat_Close(f->mat);
    memset(f, 0, sizeof *f);
}

/* The data pointer of a variable whose data is still in the file
 * (ingest_mat_file_open_lazy): never read through, only compared. */
static double lazy_marker;

int ingest_mat_is_lazy(const matvar_t *v)
{
    return v != NULL && v->data == (void *)&lazy_marker;
}

/* The matio type of the elements of a numeric class (what
 * Mat_VarReadDataLinear writes), MAT_T_UNKNOWN for others. */
enum matio_types ingest_mat_class_data_type(enum matio_classes c)
{
    switch (c) {
    case MAT_C_DOUBLE: return MAT_T_DOUBLE;
    case MAT_C_SINGLE: return MAT_T_SINGLE;
    case MAT_C_INT8: return MAT_T_INT8;
    case MAT_C_UINT8: return MAT_T_UINT8;
    case MAT_C_INT16: return MAT_T_INT16;
    case MAT_C_UINT16: return MAT_T_UINT16;
    case MAT_C_INT32: return MAT_T_INT32;
    case MAT_C_UINT32: return MAT_T_UINT32;
    case MAT_C_INT64: return MAT_T_INT64;
    case MAT_C_UINT64: return MAT_T_UINT64;
    default: return MAT_T_UNKNOWN;
    }
}

/* Arrays of at least this many bytes are read into buffers advised for
 * transparent huge pages: on Linux, first-touch page faults otherwise cost
 * more than reading the data (about 0.4 s for 144 MB in 4 KiB pages). */
#define BIG_ARRAY_BYTES ((size_t)4 << 20)

/* A buffer for matio data, freed with free() (as Mat_VarFree does). */
static void *alloc_data(size_t bytes)
{
    return bytes >= BIG_ARRAY_BYTES ? shimmy_alloc_large(bytes) : malloc(bytes ? bytes : 1);
}

static shimmy_status append(ingest_mat_file *f, size_t *cap, matvar_t *v, const char *path,
                            char *err, size_t errlen)
{
    if (f->n == *cap) {
        size_t ncap = *cap ? 2 * *cap : 16;
        matvar_t **nv = realloc(f->vars, ncap * sizeof *nv);
        if (nv == NULL) {
            Mat_VarFree(v);
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
        }
        f->vars = nv;
        *cap = ncap;
    }
    f->vars[f->n++] = v;
    return SHIMMY_OK;
}

static shimmy_status matio_failure(const char *path, const matvar_t *v, size_t index,
                               const char *msg, char *err, size_t errlen)
{
    if (v != NULL && v->name != NULL && v->name[0] != '\0')
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: variable '%s': %s", path,
                           v->name, msg);
    if (index == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: %s", path, msg);
    return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: variable %zu: %s", path,
                       index + 1, msg);
}

/*
 * Reads the next variable (info_only: its header) into *out (NULL at the
 * end). An unnamed uint8 array is MATLAB's subsystem data (function handle
 * workspaces, class definitions), not user data: *out = NULL, *skip = 1.
 * Any other unnamed variable is one matio failed to decode.
 */
/* The opaque object (string, table, datetime, classdef) that the check
 * found as top-level variable `index`, or NULL. */
static const struct ingest_mat_opaque *opaque_at(const ingest_mat_info *info, size_t index)
{
    for (size_t i = 0; i < info->n_opaque; i++)
        if (info->opaque[i].index == index)
            return &info->opaque[i];
    return NULL;
}

/* An empty variable of class MAT_C_OPAQUE named `name`, standing for an
 * object matio cannot decode (the readers skip it with a note). */
static matvar_t *opaque_placeholder(const char *name)
{
    matvar_t *v = Mat_VarCalloc();
    if (v == NULL)
        return NULL;
    v->name = shimmy_strdup(name[0] != '\0' ? name : "(unnamed object)");
    v->dims = calloc(2, sizeof *v->dims);
    if (v->name == NULL || v->dims == NULL) {
        Mat_VarFree(v);
        return NULL;
    }
    v->rank = 2;
    v->class_type = MAT_C_OPAQUE;
    return v;
}

static shimmy_status next_var(mat_t *mat, const ingest_mat_info *info, int info_only,
                              size_t *seen, matvar_t **out, int *skip, const char *path,
                              char *err, size_t errlen)
{
    *out = NULL;
    *skip = 0;
    matvar_t *v = info_only ? Mat_VarReadNextInfo(mat) : Mat_VarReadNext(mat);
    const struct ingest_mat_opaque *obj = opaque_at(info, *seen + 1);
    if (obj != NULL) {
        /* matio 1.5 decodes no opaque object (and logs nothing useful): the
         * check walked it, so the file stays readable; keep a placeholder. */
        Mat_VarFree(v);
        ingest_mat_log_begin();
        (*seen)++;
        *out = opaque_placeholder(obj->name);
        if (*out == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
        return SHIMMY_OK;
    }
    const char *msg = ingest_mat_log_message(0);
    if (msg != NULL) {
        shimmy_status st = matio_failure(path, v, *seen, msg, err, errlen);
        Mat_VarFree(v);
        return st;
    }
    if (v == NULL)
        return SHIMMY_OK;
    (*seen)++;
    if (v->name == NULL || v->name[0] == '\0') {
        int subsystem = v->class_type == MAT_C_UINT8;
        Mat_VarFree(v);
        if (subsystem) {
            *skip = 1;
            return SHIMMY_OK;
        }
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: variable %zu cannot be decoded (no name, class or "
                           "dimensions)", path, *seen);
    }
    *out = v;
    return SHIMMY_OK;
}

static int numeric_info(const matvar_t *v)
{
    return v->class_type >= MAT_C_DOUBLE && v->class_type <= MAT_C_UINT64 && !v->isComplex &&
           v->rank >= 1;
}

/*
 * Elements start + k * stride (k < count) of v into buf (v's class type).
 * For v7.3 a run along one dimension of a matrix or vector is read as an
 * HDF5 hyperslab (Mat_VarReadData): matio's linear reading of v7.3 selects
 * the elements by a list of coordinates, 16 bytes per element beside the 8
 * of the value (a 59 MB time vector took 118 MB more). Other versions, and
 * other selections, read linearly (Mat_VarReadDataLinear).
 */
static int slab_read(mat_t *mat, matvar_t *v, void *buf, size_t start, size_t stride,
                     size_t count)
{
    if (Mat_GetVersion(mat) == MAT_FT_MAT73 && v->rank == 2 && count > 0 &&
        v->dims[0] > 0 && v->dims[0] <= INT32_MAX && v->dims[1] <= INT32_MAX) {
        size_t d0 = v->dims[0], r = start % d0, c = start / d0;
        int st[2] = {(int)r, (int)c}, sd[2] = {1, 1}, ed[2] = {0, 0};
        if (stride == 1 && r + count <= d0) {
            ed[0] = (int)count;
            ed[1] = 1;
        } else if (stride == d0 && c + count <= v->dims[1]) {
            ed[0] = 1;
            ed[1] = (int)count;
        } else if (stride == 1 && r == 0 && count % d0 == 0 && c + count / d0 <= v->dims[1]) {
            ed[0] = (int)d0; /* whole columns */
            ed[1] = (int)(count / d0);
        }
        if (ed[0] > 0)
            return Mat_VarReadData(mat, v, buf, st, sd, ed);
    }
    return Mat_VarReadDataLinear(mat, v, buf, (int)start, (int)stride, (int)count);
}

/* The data of numeric variable v (header read) into a buffer of ours. */
static shimmy_status read_numeric(mat_t *mat, matvar_t *v, const char *path, char *err,
                                  size_t errlen)
{
    size_t n = ingest_mat_numel(v), size = Mat_SizeOfClass(v->class_type);
    if (n == 0)
        return SHIMMY_OK;
    void *buf = n <= SIZE_MAX / size ? alloc_data(n * size) : NULL;
    if (buf == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: variable '%s': out of memory",
                           path, v->name);
    int rc = slab_read(mat, v, buf, 0, 1, n);
    const char *msg = ingest_mat_log_message(0);
    if (rc != 0 || msg != NULL) {
        free(buf);
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: variable '%s': %s", path,
                           v->name, msg ? msg : "cannot read the data");
    }
    v->data = buf;
    v->nbytes = n * size;
    v->data_size = (int)size;
    v->mem_conserve = 0; /* Mat_VarFree frees buf */
    return SHIMMY_OK;
}

/* A variable whose data a lazy opening leaves in the file: a real numeric
 * matrix or vector of at least 2 elements. */
static int lazy_candidate(const matvar_t *v)
{
    size_t n = ingest_mat_numel(v);
    return numeric_info(v) && v->rank == 2 && n >= 2 && n <= INT32_MAX && !v->isComplex &&
           ingest_mat_class_data_type(v->class_type) != MAT_T_UNKNOWN;
}

shimmy_status ingest_mat_read_rows(ingest_mat_file *f, matvar_t *v, size_t start,
                                   size_t stride, size_t count, double *out,
                                   const char *path, char *err, size_t errlen)
{
    size_t n = ingest_mat_numel(v);
    if (!ingest_mat_is_lazy(v) || f->mat == NULL || stride == 0 || count == 0 ||
        start >= n || (count - 1) > (n - 1 - start) / stride || n > INT32_MAX)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: variable '%s': bad rows",
                           path, v->name);
    size_t size = Mat_SizeOfClass(v->class_type);
    int dbl = v->class_type == MAT_C_DOUBLE;
    void *buf = dbl ? (void *)out : malloc(count * size);
    if (buf == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: variable '%s': out of memory",
                           path, v->name);
    ingest_mat_log_begin();
    int rc = slab_read(f->mat, v, buf, start, stride, count);
    const char *msg = ingest_mat_log_message(0);
    /* matio may have set data_type to the file's storage type: the buffer
     * holds the class's type */
    v->data_type = ingest_mat_class_data_type(v->class_type);
    shimmy_status st = SHIMMY_OK;
    if (rc != 0 || msg != NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: variable '%s': %s", path,
                         v->name, msg ? msg : "cannot read the data");
    if (st == SHIMMY_OK && !dbl) {
        /* the conversion of a whole reading (ingest_mat_copy_doubles) */
        matvar_t w = *v;
        size_t dims[2] = {count, 1};
        w.data = buf;
        w.dims = dims;
        w.rank = 2;
        w.nbytes = count * size;
        if (ingest_mat_copy_doubles(&w, 0, 1, count, out) != 0)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                             "%s: variable '%s' has unreadable data", path, v->name);
    }
    if (!dbl)
        free(buf);
    return st;
}

/* Every variable with Mat_VarReadNext, one after the other. */
static shimmy_status read_sequential(mat_t *mat, ingest_mat_file *f, size_t *seen,
                                     const char *path, char *err, size_t errlen)
{
    size_t cap = 0;
    for (;;) {
        matvar_t *v;
        int skip;
        shimmy_status st = next_var(mat, &f->info, 0, seen, &v, &skip, path, err, errlen);
        if (st != SHIMMY_OK)
            return st;
        if (skip)
            continue;
        if (v == NULL)
            return SHIMMY_OK;
        st = append(f, &cap, v, path, err, errlen);
        if (st != SHIMMY_OK)
            return st;
    }
}

/*
 * Headers first, then numeric data straight into our buffers
 * (Mat_VarReadDataLinear seeks to each variable's data), and the other
 * variables (structs, cells, text) by name. Used when the file holds large
 * numeric arrays; returns *used = 0 (and reads nothing) when names repeat,
 * as reading by name would then find the wrong variable.
 */
static shimmy_status read_by_headers(mat_t *mat, ingest_mat_file *f, size_t *seen,
                                     int *used, int lazy, const char *path, char *err,
                                     size_t errlen)
{
    size_t cap = 0;
    *used = 0;
    shimmy_status st;
    for (;;) {
        matvar_t *v;
        int skip;
        st = next_var(mat, &f->info, 1, seen, &v, &skip, path, err, errlen);
        if (st != SHIMMY_OK || v == NULL)
            break;
        if (!skip && (st = append(f, &cap, v, path, err, errlen)) != SHIMMY_OK)
            break;
    }
    int big = 0, repeated = 0;
    for (size_t i = 0; st == SHIMMY_OK && i < f->n; i++) {
        size_t n = ingest_mat_numel(f->vars[i]);
        big |= numeric_info(f->vars[i]) && n <= INT32_MAX &&
               n * Mat_SizeOfClass(f->vars[i]->class_type) >= BIG_ARRAY_BYTES;
        for (size_t j = 0; j < i; j++)
            repeated |= strcmp(f->vars[i]->name, f->vars[j]->name) == 0;
    }
    if (st != SHIMMY_OK || (!big && !lazy) || repeated) {
        for (size_t i = 0; i < f->n; i++)
            Mat_VarFree(f->vars[i]);
        f->n = 0;
        return st;
    }
    *used = 1;
    for (size_t i = 0; i < f->n && st == SHIMMY_OK; i++) {
        matvar_t *v = f->vars[i];
        if (lazy && lazy_candidate(v)) {
            v->data = &lazy_marker; /* read later, by rows (ingest_mat_read_rows) */
            v->mem_conserve = 1;    /* Mat_VarFree leaves the marker */
            v->data_type = ingest_mat_class_data_type(v->class_type);
            v->data_size = (int)Mat_SizeOfClass(v->class_type);
            v->nbytes = ingest_mat_numel(v) * (size_t)v->data_size;
            continue;
        }
        if (numeric_info(v) && ingest_mat_numel(v) <= INT32_MAX) {
            st = read_numeric(mat, v, path, err, errlen);
            continue;
        }
        if (v->class_type == MAT_C_OPAQUE)
            continue; /* placeholder of next_var */
        matvar_t *full = Mat_VarRead(mat, v->name);
        const char *msg = ingest_mat_log_message(0);
        if (full == NULL || msg != NULL) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: variable '%s': %s", path,
                             v->name, msg ? msg : "cannot be read");
            Mat_VarFree(full);
            break;
        }
        Mat_VarFree(v);
        f->vars[i] = full;
    }
    return st;
}

static shimmy_status file_read(const char *path, ingest_mat_file *f, int lazy, char *err,
                               size_t errlen)
{
    memset(f, 0, sizeof *f);
    ingest_mat_info info;
    shimmy_status st = ingest_mat_check(path, &info, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    if (info.format == INGEST_FORMAT_MAT_V73) {
        struct stat sb;
        int used = 0;
        st = ingest_mat_h5_read(path, stat(path, &sb) == 0 ? (uint64_t)sb.st_size : 0, f,
                                &used, err, errlen);
        if (st != SHIMMY_OK || used) {
            f->info = info;
            if (st != SHIMMY_OK)
                ingest_mat_file_release(f);
            return st;
        }
    }
    ingest_mat_log_begin();
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (mat == NULL) {
        ingest_mat_info_release(&info);
        const char *msg = ingest_mat_log_message(1);
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: cannot read as MAT-file%s%s",
                           path, msg ? ": " : "", msg ? msg : "");
    }
    f->info = info; /* f->info.opaque is released below: nothing after needs it */
    size_t seen = 0;
    int used = 0;
    st = read_by_headers(mat, f, &seen, &used, lazy, path, err, errlen);
    if (st == SHIMMY_OK && !used) {
        seen = 0;
        if (Mat_Rewind(mat) != 0)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot rewind", path);
        else
            st = read_sequential(mat, f, &seen, path, err, errlen);
    }
    /* v4/v5: the check counted the variables; matio must have read them all. */
    if (st == SHIMMY_OK && info.n_vars != 0 && seen != info.n_vars) {
        const char *msg = ingest_mat_log_message(1);
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                         "%s: matio read %zu of %zu variables%s%s", path, seen, info.n_vars,
                         msg ? ": " : "", msg ? msg : "");
    }
    if (lazy && used && st == SHIMMY_OK)
        f->mat = mat; /* the lazy variables are read from it */
    else
        Mat_Close(mat);
    ingest_mat_info_release(&f->info);
    if (st != SHIMMY_OK)
        ingest_mat_file_release(f);
    return st;
}

shimmy_status ingest_mat_file_read(const char *path, ingest_mat_file *f, char *err,
                                   size_t errlen)
{
    return file_read(path, f, 0, err, errlen);
}

shimmy_status ingest_mat_file_open_lazy(const char *path, ingest_mat_file *f, char *err,
                                        size_t errlen)
{
    return file_read(path, f, 1, err, errlen);
}
