/* test_mat_util.c - helpers shared by the MAT-file tests (no test groups). */
#include "tests/ingest/test_mat_util.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ingest/mat_internal.h"

double tmu_json_num(const json_t *v)
{
    if (json_is_number(v))
        return json_number_value(v);
    const char *s = json_string_value(v);
    if (s != NULL && strcmp(s, "nan") == 0)
        return NAN;
    if (s != NULL && strcmp(s, "inf") == 0)
        return INFINITY;
    if (s != NULL && strcmp(s, "-inf") == 0)
        return -INFINITY;
    return NAN;
}

int tmu_same(double a, double b)
{
    if (isnan(a) || isnan(b))
        return isnan(a) && isnan(b);
    return memcmp(&a, &b, sizeof a) == 0;
}

char *tmu_path(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *p = malloc(n);
    if (p != NULL)
        snprintf(p, n, "%s/%s", dir, name);
    return p;
}

long tmu_file_size(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return -1;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fclose(fp);
    return n;
}

int tmu_copy_prefix(const char *src, const char *dst, long bytes)
{
    FILE *in = fopen(src, "rb"), *out = fopen(dst, "wb");
    int rc = in == NULL || out == NULL;
    char buf[4096];
    while (!rc && bytes > 0) {
        size_t m = bytes < (long)sizeof buf ? (size_t)bytes : sizeof buf;
        if (fread(buf, 1, m, in) != m || fwrite(buf, 1, m, out) != m)
            rc = 1;
        bytes -= (long)m;
    }
    if (in)
        fclose(in);
    if (out && fclose(out) != 0)
        rc = 1;
    return rc;
}

int tmu_write_vars(const char *path, int v73, matvar_t **vars, size_t n)
{
    mat_t *mat = Mat_CreateVer(path, NULL, v73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
    int rc = mat == NULL;
    for (size_t i = 0; i < n; i++) {
        if (!rc && (vars[i] == NULL || Mat_VarWrite(mat, vars[i], MAT_COMPRESSION_NONE) != 0))
            rc = 1;
        Mat_VarFree(vars[i]);
    }
    if (mat != NULL && Mat_Close(mat) != 0)
        rc = 1;
    return rc;
}

matvar_t *tmu_typed(const char *name, enum matio_classes cls, enum matio_types type,
                    size_t rows, size_t cols, const void *x)
{
    size_t dims[2] = {rows, cols};
    return Mat_VarCreate(name, cls, type, 2, dims, (void *)x, 0);
}

matvar_t *tmu_double(const char *name, size_t rows, size_t cols, const double *x)
{
    return tmu_typed(name, MAT_C_DOUBLE, MAT_T_DOUBLE, rows, cols, x);
}

matvar_t *tmu_char(const char *name, const char *s)
{
    size_t n = strlen(s);
    size_t dims[2] = {n ? 1 : 0, n};
    return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, n ? (void *)s : NULL, 0);
}

matvar_t *tmu_cellstr(const char *name, const char *const *s, size_t n)
{
    size_t dims[2] = {n, 1};
    matvar_t *c = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
    for (size_t i = 0; c != NULL && i < n; i++)
        Mat_VarSetCell(c, (int)i, tmu_char(NULL, s[i]));
    return c;
}

matvar_t *tmu_charmat(const char *name, const char *const *s, size_t n)
{
    size_t len = 0;
    for (size_t i = 0; i < n; i++)
        len = strlen(s[i]) > len ? strlen(s[i]) : len;
    char *buf = malloc(n * len + 1);
    for (size_t i = 0; buf != NULL && i < n; i++)
        for (size_t j = 0; j < len; j++) /* column-major, blank padded */
            buf[i + j * n] = j < strlen(s[i]) ? s[i][j] : ' ';
    size_t dims[2] = {n, len};
    matvar_t *v = buf ? Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, buf, 0) : NULL;
    free(buf);
    return v;
}

matvar_t *tmu_struct(const char *name, const char *const *fields, matvar_t **values,
                     size_t n)
{
    const char **f = calloc(n + 1, sizeof *f);
    for (size_t i = 0; f != NULL && i < n; i++)
        f[i] = fields[i];
    size_t dims[2] = {1, 1};
    matvar_t *s = f ? Mat_VarCreateStruct2(name, 2, dims, f) : NULL;
    free(f);
    for (size_t i = 0; i < n; i++) {
        if (s == NULL)
            Mat_VarFree(values[i]);
        else
            Mat_VarSetStructFieldByIndex(s, i, 0, values[i]);
    }
    return s;
}

matvar_t *tmu_cell(const char *name, matvar_t **items, size_t n)
{
    size_t dims[2] = {1, n};
    matvar_t *c = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
    for (size_t i = 0; i < n; i++) {
        if (c == NULL)
            Mat_VarFree(items[i]);
        else
            Mat_VarSetCell(c, (int)i, items[i]);
    }
    return c;
}

json_t *tmu_scipy_dump(const char *mat_path, const char *tmpdir, int *skipped)
{
    const char *py = getenv("PYTHON");
    if (py == NULL || py[0] == '\0')
        py = "/usr/bin/python3";
    *skipped = access(py, X_OK) != 0;
    if (*skipped)
        return NULL;
    char *out = tmu_path(tmpdir, "scipy_dump.json");
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' tests/golden/make_mat_expected.py --dump '%s' '%s'", py,
             mat_path, out);
    json_t *j = NULL;
    if (system(cmd) == 0) {
        json_error_t e;
        j = json_load_file(out, 0, &e);
        if (j == NULL)
            fprintf(stderr, "%s: %s\n", out, e.text);
    } else {
        fprintf(stderr, "failed: %s\n", cmd);
    }
    free(out);
    return j;
}

const json_t *tmu_dump_array(const json_t *dump, const char *name)
{
    const json_t *arrays = json_object_get(dump, "arrays");
    size_t i;
    const json_t *a;
    json_array_foreach(arrays, i, a)
    {
        if (strcmp(json_string_value(json_object_get(a, "name")), name) == 0)
            return a;
    }
    return NULL;
}

const char *tmu_dump_text(const json_t *dump, const char *name)
{
    return json_string_value(json_object_get(json_object_get(dump, "text"), name));
}
