/*
 * test_mat_util.h - helpers shared by the MAT-file tests: matio variables
 * to build test files, SciPy's view of a file (through the committed
 * script tests/golden/make_mat_expected.py --dump), JSON numbers.
 */
#ifndef SHIMMY_TEST_MAT_UTIL_H
#define SHIMMY_TEST_MAT_UTIL_H

#include <stddef.h>

#include <jansson.h>
#include <matio.h>

/* A number of a golden JSON file: a real, an integer or "nan"/"inf"/"-inf". */
double tmu_json_num(const json_t *v);

/* 1 when a and b are the same double (bit for bit, any NaN equals NaN). */
int tmu_same(double a, double b);

/* dir + "/" + name (owned). */
char *tmu_path(const char *dir, const char *name);

/* Copies the first `bytes` bytes of src to dst; 0 on success. */
int tmu_copy_prefix(const char *src, const char *dst, long bytes);
long tmu_file_size(const char *path);

/* Writes the variables to a new v5 (v73 = 0) or v7.3 file and frees them;
 * 0 on success. */
int tmu_write_vars(const char *path, int v73, matvar_t **vars, size_t n);

/* Variables for tmu_write_vars (data are copied). */
matvar_t *tmu_double(const char *name, size_t rows, size_t cols, const double *x);
matvar_t *tmu_typed(const char *name, enum matio_classes cls, enum matio_types type,
                    size_t rows, size_t cols, const void *x);
matvar_t *tmu_char(const char *name, const char *s);
matvar_t *tmu_cellstr(const char *name, const char *const *s, size_t n);
/* A rows x L char matrix of the strings padded with blanks. */
matvar_t *tmu_charmat(const char *name, const char *const *s, size_t n);
/* A 1 x 1 struct; values (n of them) are taken over. */
matvar_t *tmu_struct(const char *name, const char *const *fields, matvar_t **values,
                     size_t n);
/* A 1 x n cell of the given variables (taken over). */
matvar_t *tmu_cell(const char *name, matvar_t **items, size_t n);

/* SciPy's reading of a MAT-file (arrays with all values, texts), or NULL
 * with a message on stderr. *skipped = 1 when no Python interpreter. */
json_t *tmu_scipy_dump(const char *mat_path, const char *tmpdir, int *skipped);
const json_t *tmu_dump_array(const json_t *dump, const char *name);
const char *tmu_dump_text(const json_t *dump, const char *name);

#endif
