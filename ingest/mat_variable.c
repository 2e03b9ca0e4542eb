/*
 * mat_variable.c - one matio variable as numbers or text: class names,
 * conversion of every numeric class to double, char arrays and cellstr
 * name lists as UTF-8.
 */
#include "ingest/mat_internal.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

size_t ingest_mat_numel(const matvar_t *v)
{
    if (v == NULL || v->rank <= 0 || v->dims == NULL)
        return 0;
    size_t n = 1;
    for (int i = 0; i < v->rank; i++) {
        if (v->dims[i] != 0 && n > SIZE_MAX / v->dims[i])
            return 0;
        n *= v->dims[i];
    }
    return n;
}

static int numeric_class(enum matio_classes c)
{
    return c >= MAT_C_DOUBLE && c <= MAT_C_UINT64;
}

int ingest_mat_is_numeric(const matvar_t *v)
{
    if (v == NULL || !numeric_class(v->class_type) || v->isComplex)
        return 0;
    size_t n = ingest_mat_numel(v);
    if (n == 0)
        return 1;
    size_t sz = Mat_SizeOf(v->data_type);
    return v->data != NULL && sz > 0 && v->nbytes / sz >= n;
}

int ingest_mat_is_vector(const matvar_t *v)
{
    return ingest_mat_is_numeric(v) && v->rank == 2 &&
           (v->dims[0] == 1 || v->dims[1] == 1) && ingest_mat_numel(v) >= 2;
}

const char *ingest_mat_class_name(const matvar_t *v)
{
    if (v->isLogical && numeric_class(v->class_type))
        return "logical";
    switch (v->class_type) {
    case MAT_C_DOUBLE: return "double";
    case MAT_C_SINGLE: return "single";
    case MAT_C_INT8: return "int8";
    case MAT_C_UINT8: return "uint8";
    case MAT_C_INT16: return "int16";
    case MAT_C_UINT16: return "uint16";
    case MAT_C_INT32: return "int32";
    case MAT_C_UINT32: return "uint32";
    case MAT_C_INT64: return "int64";
    case MAT_C_UINT64: return "uint64";
    case MAT_C_CHAR: return "char";
    case MAT_C_CELL: return "cell";
    case MAT_C_STRUCT: return "struct";
    case MAT_C_SPARSE: return "sparse";
    case MAT_C_OBJECT: return "object";
    case MAT_C_FUNCTION: return "function_handle";
    case MAT_C_OPAQUE: return "opaque";
    case MAT_C_EMPTY: break;
    }
    return "empty";
}

const char *ingest_mat_skip_reason(const matvar_t *v)
{
    switch (v->class_type) {
    case MAT_C_SPARSE: return v->isComplex ? "complex sparse" : "sparse";
    case MAT_C_CELL: return "cell";
    case MAT_C_OBJECT: return "object";
    case MAT_C_FUNCTION: return "function handle";
    case MAT_C_OPAQUE: return "object (string, table, datetime or other class)";
    case MAT_C_EMPTY: return "empty";
    case MAT_C_CHAR: case MAT_C_STRUCT: return NULL;
    default: break;
    }
    if (v->isComplex)
        return "complex";
    return ingest_mat_is_numeric(v) ? NULL : "unreadable numeric";
}

void ingest_mat_dims_str(const matvar_t *v, char *buf, size_t buflen)
{
    size_t used = 0;
    if (buflen == 0)
        return;
    buf[0] = '\0';
    for (int i = 0; i < v->rank && used < buflen; i++) {
        int k = snprintf(buf + used, buflen - used, "%s%zu", i ? "x" : "", v->dims[i]);
        if (k < 0)
            break;
        used += (size_t)k;
    }
}

int ingest_mat_copy_doubles(const matvar_t *v, size_t start, size_t stride,
                            size_t count, double *out)
{
    if (!ingest_mat_is_numeric(v) || ingest_mat_is_lazy(v))
        return -1;
    if (count == 0)
        return 0;
    size_t n = ingest_mat_numel(v);
    if (stride == 0 || start >= n || (count - 1) > (n - 1 - start) / stride)
        return -1;
    const void *d = v->data;
#define COPY(T)                                                   \
    do {                                                          \
        const T *p = (const T *)d + start;                        \
        for (size_t k = 0; k < count; k++, p += stride)           \
            out[k] = (double)*p;                                  \
    } while (0)
    switch (v->data_type) {
    case MAT_T_DOUBLE:
        if (stride == 1) {
            memcpy(out, (const double *)d + start, count * sizeof *out);
            return 0;
        }
        COPY(double);
        return 0;
    case MAT_T_SINGLE: COPY(float); return 0;
    case MAT_T_INT8: COPY(int8_t); return 0;
    case MAT_T_UINT8: COPY(uint8_t); return 0;
    case MAT_T_INT16: COPY(int16_t); return 0;
    case MAT_T_UINT16: COPY(uint16_t); return 0;
    case MAT_T_INT32: COPY(int32_t); return 0;
    case MAT_T_UINT32: COPY(uint32_t); return 0;
    case MAT_T_INT64: COPY(int64_t); return 0;
    case MAT_T_UINT64: COPY(uint64_t); return 0;
    default: return -1;
    }
#undef COPY
}

shimmy_status ingest_mat_take_doubles(matvar_t *v, double **out, size_t *n,
                                      const char *where, char *err, size_t errlen)
{
    *out = NULL;
    *n = ingest_mat_numel(v);
    if (!ingest_mat_is_numeric(v) || ingest_mat_is_lazy(v))
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: '%s' is not numeric", where,
                           v->name ? v->name : "?");
    if (*n == 0)
        return SHIMMY_OK;
    /* matio allocates data with malloc and frees it in Mat_VarFree unless
     * mem_conserve is set; taking the buffer saves a copy of every channel. */
    if (v->data_type == MAT_T_DOUBLE && v->class_type == MAT_C_DOUBLE && !v->mem_conserve) {
        *out = v->data;
        v->data = NULL;
        v->nbytes = 0; /* v no longer counts as numeric: it has been taken */
        return SHIMMY_OK;
    }
    if (*n > SIZE_MAX / sizeof(double) || (*out = malloc(*n * sizeof(double))) == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", where);
    if (ingest_mat_copy_doubles(v, 0, 1, *n, *out) != 0) {
        free(*out);
        *out = NULL;
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: '%s' has unreadable data",
                           where, v->name ? v->name : "?");
    }
    return SHIMMY_OK;
}

/* ---------------------------------------------------------- text -- */

/* Appends code point cp as UTF-8 to buf (room for 4 bytes assumed). */
static size_t put_utf8(char *buf, uint32_t cp)
{
    if (cp >= 0xd800 && cp <= 0xdfff)
        cp = 0xfffd;
    if (cp < 0x80) {
        buf[0] = (char)cp;
        return 1;
    }
    if (cp < 0x800) {
        buf[0] = (char)(0xc0 | (cp >> 6));
        buf[1] = (char)(0x80 | (cp & 0x3f));
        return 2;
    }
    if (cp < 0x10000) {
        buf[0] = (char)(0xe0 | (cp >> 12));
        buf[1] = (char)(0x80 | ((cp >> 6) & 0x3f));
        buf[2] = (char)(0x80 | (cp & 0x3f));
        return 3;
    }
    if (cp > 0x10ffff)
        cp = 0xfffd;
    buf[0] = (char)(0xf0 | (cp >> 18));
    buf[1] = (char)(0x80 | ((cp >> 12) & 0x3f));
    buf[2] = (char)(0x80 | ((cp >> 6) & 0x3f));
    buf[3] = (char)(0x80 | (cp & 0x3f));
    return 4;
}

/* Code unit i of char data (column-major); UTF-16 for 16-bit types,
 * bytes otherwise (8-bit data are UTF-8 or Latin-1 bytes). */
static uint32_t char_unit(const matvar_t *v, size_t i)
{
    switch (v->data_type) {
    case MAT_T_UINT16: case MAT_T_INT16: case MAT_T_UTF16:
        return ((const uint16_t *)v->data)[i];
    case MAT_T_UINT32: case MAT_T_INT32: case MAT_T_UTF32:
        return ((const uint32_t *)v->data)[i];
    case MAT_T_DOUBLE: { /* v4 text matrices */
        double d = ((const double *)v->data)[i];
        return d >= 0.0 && d < 1114112.0 ? (uint32_t)d : 0xfffdu;
    }
    default:
        return ((const uint8_t *)v->data)[i];
    }
}

static int char_data_ok(const matvar_t *v, size_t n)
{
    if (v == NULL || v->class_type != MAT_C_CHAR)
        return 0;
    if (n == 0)
        return 1;
    size_t sz = Mat_SizeOf(v->data_type);
    return v->data != NULL && sz > 0 && v->nbytes / sz >= n;
}

/* Text of `count` units starting at unit `start`, `stride` apart. 8-bit
 * units are copied as bytes (UTF-8 passes through); 16-bit units are
 * UTF-16 with surrogate pairs. */
_Thread_local int ingest_mat_oom;

static char *units_to_utf8(const matvar_t *v, size_t start, size_t stride, size_t count)
{
    if (count > (SIZE_MAX - 1) / 4)
        return NULL;
    char *s = malloc(4 * count + 1);
    if (s == NULL) {
        ingest_mat_oom = 1;
        return NULL;
    }
    size_t len = 0;
    int wide = Mat_SizeOf(v->data_type) > 1;
    for (size_t k = 0; k < count; k++) {
        uint32_t u = char_unit(v, start + k * stride);
        if (!wide) {
            s[len++] = (char)u;
            continue;
        }
        if (u >= 0xd800 && u <= 0xdbff && k + 1 < count) {
            uint32_t lo = char_unit(v, start + (k + 1) * stride);
            if (lo >= 0xdc00 && lo <= 0xdfff) {
                u = 0x10000 + ((u - 0xd800) << 10) + (lo - 0xdc00);
                k++;
            }
        }
        len += put_utf8(s + len, u);
    }
    s[len] = '\0';
    return s;
}

int ingest_mat_is_string(const matvar_t *v)
{
    return v != NULL && v->class_type == MAT_C_CHAR && v->rank == 2 && v->dims[0] <= 1;
}

char *ingest_mat_string(const matvar_t *v)
{
    size_t n = ingest_mat_numel(v);
    if (!char_data_ok(v, n))
        return NULL;
    /* 8-bit UTF-8 data may hold more bytes than characters. */
    if (n > 0 && Mat_SizeOf(v->data_type) == 1 && v->rank == 2 && v->dims[0] == 1)
        n = v->nbytes;
    return units_to_utf8(v, 0, 1, n);
}

static void trim_right(char *s)
{
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\0'))
        s[--n] = '\0';
}

void ingest_mat_free_strings(char **list, size_t n)
{
    if (list == NULL)
        return;
    for (size_t i = 0; i < n; i++)
        free(list[i]);
    free(list);
}

int ingest_mat_string_list(const matvar_t *v, char ***list, size_t *n)
{
    *list = NULL;
    *n = 0;
    if (v == NULL)
        return 0;
    size_t count = ingest_mat_numel(v);
    if (v->class_type == MAT_C_CELL) {
        if (v->data == NULL && count > 0)
            return 0;
        for (size_t i = 0; i < count; i++) {
            matvar_t *c = Mat_VarGetCell((matvar_t *)v, (int)i);
            if (c != NULL && ingest_mat_numel(c) == 0 &&
                (c->class_type == MAT_C_CHAR || c->class_type == MAT_C_DOUBLE ||
                 c->class_type == MAT_C_EMPTY))
                continue; /* {''} or {[]}: an empty name */
            if (!ingest_mat_is_string(c) || !char_data_ok(c, ingest_mat_numel(c)))
                return 0;
        }
        char **l = calloc(count ? count : 1, sizeof *l);
        if (l == NULL) {
            ingest_mat_oom = 1;
            return 0;
        }
        for (size_t i = 0; i < count; i++) {
            matvar_t *c = Mat_VarGetCell((matvar_t *)v, (int)i);
            l[i] = c != NULL && c->class_type == MAT_C_CHAR ? ingest_mat_string(c)
                                                             : shimmy_strdup("");
            if (l[i] == NULL) {
                ingest_mat_free_strings(l, i);
                return 0;
            }
        }
        *list = l;
        *n = count;
        return 1;
    }
    if (v->class_type != MAT_C_CHAR || v->rank != 2 || !char_data_ok(v, count))
        return 0;
    size_t rows = v->dims[0], cols = v->dims[1];
    char **l = calloc(rows ? rows : 1, sizeof *l);
    if (l == NULL) {
        ingest_mat_oom = 1;
        return 0;
    }
    for (size_t r = 0; r < rows; r++) {
        l[r] = units_to_utf8(v, r, rows, cols);
        if (l[r] == NULL) {
            ingest_mat_free_strings(l, r);
            return 0;
        }
        trim_right(l[r]);
    }
    *list = l;
    *n = rows;
    return 1;
}

unsigned short *ingest_mat_utf16_from_utf8(const char *s, size_t *n)
{
    size_t len = strlen(s);
    unsigned short *out = malloc((2 * len + 1) * sizeof *out);
    if (out == NULL)
        return NULL;
    size_t k = 0;
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        uint32_t cp;
        size_t extra;
        if (*p < 0x80) {
            cp = *p;
            extra = 0;
        } else if ((*p & 0xe0) == 0xc0) {
            cp = *p & 0x1fu;
            extra = 1;
        } else if ((*p & 0xf0) == 0xe0) {
            cp = *p & 0x0fu;
            extra = 2;
        } else if ((*p & 0xf8) == 0xf0) {
            cp = *p & 0x07u;
            extra = 3;
        } else {
            cp = 0xfffd;
            extra = 0;
        }
        p++;
        for (size_t i = 0; i < extra; i++, p++) {
            if ((*p & 0xc0) != 0x80) {
                cp = 0xfffd;
                break;
            }
            cp = (cp << 6) | (*p & 0x3fu);
        }
        if (cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff))
            cp = 0xfffd;
        if (cp >= 0x10000) {
            cp -= 0x10000;
            out[k++] = (unsigned short)(0xd800 + (cp >> 10));
            out[k++] = (unsigned short)(0xdc00 + (cp & 0x3ff));
        } else {
            out[k++] = (unsigned short)cp;
        }
    }
    *n = k;
    return out;
}
