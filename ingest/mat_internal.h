/*
 * mat_internal.h - private interface shared by the MAT-file sources of
 * ingest/ (mat_check.c, mat_file.c, mat_variable.c, mat_list.c,
 * mat_reader.c, mat_writer.c). Not part of the library's public header; the
 * tests use it to check the low-level reading against SciPy's loadmat.
 *
 * matio (libmatio) does the decoding. Before matio sees a v4 or v5 file,
 * ingest_mat_check walks its structure (and inflates every compressed
 * variable, which verifies the zlib checksum), because matio 1.5 accepts
 * truncated, corrupted and malformed files silently or reads them out of
 * bounds.
 */
#ifndef SHIMMY_INGEST_MAT_INTERNAL_H
#define SHIMMY_INGEST_MAT_INTERNAL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <matio.h>

#include "ingest/ingest.h"

/* ---------------------------------------------------- mat_check.c -- */

/* What the structural check learned about a file. */
typedef struct ingest_mat_info {
    ingest_format format; /* INGEST_FORMAT_MAT_V4, _V5 or _V73 */
    int big_endian;       /* v4/v5: the file's byte order (1 = big-endian) */
    int compressed;       /* v5: at least one variable is zlib-compressed */
    size_t n_vars;        /* v4/v5: number of top-level variables (including
                             unnamed subsystem data); v7.3: 0 (unknown) */
    /* v5: the top-level MATLAB objects of the opaque class (string, table,
     * datetime, classdef objects), which have no dimensions and which matio
     * 1.5 returns without a name; the reader skips them with a note. */
    size_t n_opaque;
    struct ingest_mat_opaque {
        size_t index;  /* 1-based number of the top-level variable */
        char name[80]; /* its name (truncated to 79 bytes) */
    } *opaque;         /* owned; free with ingest_mat_info_release */
} ingest_mat_info;

void ingest_mat_info_release(ingest_mat_info *info);

/*
 * Recognises a MAT-file by its content (v5 header, HDF5 signature at 512,
 * or a valid v4 record) and, for v4 and v5, checks that every variable lies
 * inside the file and is well formed: element tags, array flags, dimensions,
 * data sizes that match the dimensions, struct field tables, cell contents,
 * and zlib streams that inflate completely with a valid checksum.
 * Errors name the file and, where known, the variable:
 *   "f.mat: variable 'x': data hold 16 bytes, 5x10 double needs 400".
 */
shimmy_status ingest_mat_check(const char *path, ingest_mat_info *info, char *err,
                               size_t errlen);

/* A compressed v5 file that passed the check is kept as checked (its info
 * with it; the last 4 such files) and not checked again while it is the
 * same file (device, inode, size, modification and status-change times;
 * only a file whose status changed at least 2 s before its check is kept:
 * file times have the kernel tick's resolution). The number of checks so
 * answered, for the tests. */
size_t ingest_mat_check_hits(void);

/* ----------------------------------------------------- mat_hdf5.c -- */

/*
 * Structural check of the HDF5 part of a v7.3 file (at byte `base`, fp open
 * on the file of `size` bytes), before libhdf5 reads it: the superblock,
 * and, for the symbol-table groups MATLAB and h5py write, every B-tree node,
 * symbol-table node, local heap and object header reachable from the root
 * group lie inside the file, object-header messages inside their header,
 * and link names NUL-terminated inside their heap. What it cannot see
 * (chunk indexes, fractal heaps of new-style groups, the data of messages)
 * remains libhdf5's to check.
 */
shimmy_status ingest_mat_check_hdf5(const char *path, FILE *fp, uint64_t size,
                                    uint64_t base, char *err, size_t errlen);

/* ------------------------------------------------------- mat_h5.c -- */

struct ingest_mat_file;

/*
 * For a v7.3 file (checked): when some top-level variable lacks the
 * MATLAB-style MATLAB_class attribute matio needs (h5py/hdf5storage files)
 * or is of a class matio cannot iterate past (function handles, objects),
 * reads all variables with libhdf5 into f (rules at the top of mat_h5.c) and
 * sets *used = 1; otherwise *used = 0 and f is untouched (matio reads it).
 */
shimmy_status ingest_mat_h5_read(const char *path, uint64_t file_size,
                                 struct ingest_mat_file *f,
                                 int *used, char *err, size_t errlen);

/* ----------------------------------------------------- mat_file.c -- */

/* Every top-level variable of a file, read completely by matio. */
typedef struct ingest_mat_file {
    ingest_mat_info info;
    size_t n;
    matvar_t **vars; /* owned (Mat_VarFree); names are never NULL or empty:
                        unnamed subsystem data is dropped */
    mat_t *mat;      /* open while lazy variables remain (ingest_mat_file_open_lazy),
                        else NULL; closed by ingest_mat_file_release */
} ingest_mat_file;

/* Checks (ingest_mat_check) and reads all variables. matio's log messages
 * are captured and become the error text; nothing is printed. On failure
 * *f is empty. */
shimmy_status ingest_mat_file_read(const char *path, ingest_mat_file *f, char *err,
                                   size_t errlen);
void ingest_mat_file_release(ingest_mat_file *f);

/*
 * As ingest_mat_file_read, but the data of every top-level real numeric
 * vector or matrix of at least 2 elements stays in the file: such a
 * variable is "lazy" (ingest_mat_is_lazy: it counts as numeric, its data
 * pointer is a marker never to be read through) and its elements are read
 * with ingest_mat_read_rows while f is open. Files matio cannot read by
 * headers (repeated names, the HDF5 reader of mat_h5.c) are read whole:
 * then no variable is lazy.
 */
shimmy_status ingest_mat_file_open_lazy(const char *path, ingest_mat_file *f, char *err,
                                        size_t errlen);
int ingest_mat_is_lazy(const matvar_t *v);

/* Elements start + k * stride (k < count, column-major) of lazy variable v
 * of f, converted to double as ingest_mat_copy_doubles converts a whole
 * reading; matio reads only those (v5 compressed: it inflates up to the
 * last of them, keeping none of the rest; v7.3: an HDF5 element
 * selection). Errors name path and the variable. */
shimmy_status ingest_mat_read_rows(ingest_mat_file *f, matvar_t *v, size_t start,
                                   size_t stride, size_t count, double *out,
                                   const char *path, char *err, size_t errlen);

/* The matio type of a numeric class's elements (MAT_T_UNKNOWN for others). */
enum matio_types ingest_mat_class_data_type(enum matio_classes c);

/*
 * matio reports problems through a process-wide log function. These route
 * it into a per-thread buffer instead of stderr (HDF5's error stack too, as
 * matio's log function forwards it): ingest_mat_log_begin installs the
 * function and clears the buffer; ingest_mat_log_message returns the first
 * error or critical message since then (NULL when none), or the first
 * warning when with_warnings != 0.
 */
void ingest_mat_log_begin(void);
const char *ingest_mat_log_message(int with_warnings);

/* ------------------------------------------------- mat_variable.c -- */

/* Number of elements (product of dims; 0 for rank 0). */
size_t ingest_mat_numel(const matvar_t *v);

/* 1 when v is a real, non-sparse numeric or logical array whose data matio
 * has read (or that is empty). */
int ingest_mat_is_numeric(const matvar_t *v);

/* 1 when v is numeric with rank 2, one dimension 1 and at least 2 elements. */
int ingest_mat_is_vector(const matvar_t *v);

/* MATLAB class name: "double", "single", "int8".."uint64", "logical",
 * "char", "cell", "struct", "sparse", "object", "function_handle",
 * "opaque", "empty". Static string. */
const char *ingest_mat_class_name(const matvar_t *v);

/* Why v is not read as numbers ("complex double", "sparse", "cell",
 * "object", ...) or NULL when it is numeric, char or struct. Static. */
const char *ingest_mat_skip_reason(const matvar_t *v);

/* Writes "5x10" (dims joined by 'x') into buf. */
void ingest_mat_dims_str(const matvar_t *v, char *buf, size_t buflen);

/*
 * Converts count elements of numeric v to double, element k of the output
 * being element start + k*stride of v's data (column-major). Integer,
 * single and logical data convert exactly (int64 beyond 2^53 rounds to
 * nearest). Returns 0, or -1 when v is not numeric or the range exceeds
 * its data.
 */
int ingest_mat_copy_doubles(const matvar_t *v, size_t start, size_t stride,
                            size_t count, double *out);

/* All elements of numeric v as a malloc'ed double array (*n elements; NULL
 * for 0). When v holds doubles the array is taken from v without copying
 * (v's data becomes NULL), which is why v is not const. */
shimmy_status ingest_mat_take_doubles(matvar_t *v, double **out, size_t *n,
                                      const char *where, char *err, size_t errlen);

/* Set (per thread) when one of the string functions below, or a function of the
 * channel builder that falls back on a cheaper answer, ran out of memory:
 * they return NULL or 0 as for "not a string", so ingest_read_mat clears it
 * before a file and fails with SHIMMY_ERR_NOMEM when it is set after. */
extern _Thread_local int ingest_mat_oom;

/* 1 when v is a char array with at most one row (a string). */
int ingest_mat_is_string(const matvar_t *v);

/* The text of a char array as UTF-8 (owned), rows joined with no separator
 * for a row vector; NULL when v is not char or out of memory. Trailing
 * spaces are kept. For a k x L char matrix use ingest_mat_string_list. */
char *ingest_mat_string(const matvar_t *v);

/*
 * A list of strings: a cell array of char rows (cellstr; empty cells give
 * "") or a k x L char matrix (rows, trailing blanks removed). Returns 1 with
 * *list (owned, *n entries; free with ingest_mat_free_strings) or 0 when v
 * is neither (or out of memory: *list stays NULL).
 */
int ingest_mat_string_list(const matvar_t *v, char ***list, size_t *n);
void ingest_mat_free_strings(char **list, size_t n);

/* UTF-8 -> UTF-16 code units (owned, *n units), NULL when out of memory;
 * invalid bytes become U+FFFD. For writing char arrays as MATLAB does. */
unsigned short *ingest_mat_utf16_from_utf8(const char *s, size_t *n);

/* ----------------------------------------------------- mat_list.c -- */

/* One numeric array of a file, with its path in MATLAB notation:
 * "x", "s.f" (1x1 struct), "s(2).f" (struct array, linear 1-based index),
 * "c{3}" (cell, linear 1-based index), nested as in "c{1}.d". */
typedef struct ingest_mat_array {
    char *name;             /* owned */
    const char *class_name; /* ingest_mat_class_name (static) */
    size_t rank;
    size_t *dims;           /* rank entries (owned) */
    size_t n;               /* number of elements */
    double *values;         /* n values, column-major (owned; NULL when n == 0) */
} ingest_mat_array;

typedef struct ingest_mat_listing {
    ingest_mat_info info;
    size_t n_arrays;
    ingest_mat_array *arrays; /* owned, in file order (depth first) */
    size_t n_skipped;
    char **skipped;           /* "path: reason" for char, complex, sparse,
                                 object, function arrays (owned) */
} ingest_mat_listing;

void ingest_mat_listing_init(ingest_mat_listing *l);
void ingest_mat_listing_release(ingest_mat_listing *l);

/* Lists every numeric array of a MAT-file, descending into structs and
 * cells. The listing's entry with a given name, or NULL. */
shimmy_status ingest_mat_list(const char *path, ingest_mat_listing *l, char *err,
                              size_t errlen);
const ingest_mat_array *ingest_mat_listing_find(const ingest_mat_listing *l,
                                                const char *name);

/* --------------------------------------------------- mat_reader.c -- */

/* 1 when the reader takes a vector of this name for the time (rule 1 of
 * mat_reader.c), so the writer does not use it for a channel variable. */
int ingest_mat_is_time_key(const char *name);

#endif /* SHIMMY_INGEST_MAT_INTERNAL_H */
