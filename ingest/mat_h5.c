/*
 * mat_h5.c - MAT v7.3 files that matio 1.5 cannot iterate, read with libhdf5
 * directly: files written by h5py or hdf5storage (MATLAB_class attributes
 * as NULLPAD strings, or no MATLAB_class on plain datasets) and MATLAB files
 * holding function handles or class objects, where matio's iteration stops
 * at the first such variable ("Can't move to next iterator location") and
 * the whole file was refused.
 *
 * Rule: a v7.3 file whose every top-level variable carries a MATLAB-style
 * MATLAB_class (a NUL-terminated or exactly sized string, as MATLAB writes
 * it) naming a class matio reads is left to matio, unchanged. Any other file
 * is read here, as MATLAB would read it:
 *  - a numeric or logical dataset (integer or float HDF5 type; the class
 *    from MATLAB_class when it names one, else from the HDF5 type) becomes
 *    the numeric variable, its dimensions reversed (HDF5 stores row-major:
 *    an h5py array of shape (1, n) or (n,) is MATLAB's n x 1 column);
 *  - a char dataset (MATLAB_class char, 16-bit code units) becomes text;
 *  - a group whose class is struct, or that has no class, becomes a 1 x 1
 *    struct of its members (nested to 32 levels);
 *  - MATLAB_empty datasets become empty arrays;
 *  - anything else (cells = object references, complex compounds, sparse
 *    groups, function handles, objects) becomes a placeholder of the right
 *    class without data, which the reader skips with a note.
 * The structural check (mat_hdf5.c) has run before; libhdf5's own error
 * printing is switched off while this runs (and restored).
 */
#include "ingest/mat_internal.h"

#include <hdf5.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_H5_DEPTH = 32, MAX_LINKS = 1 << 16 };

typedef struct h5r {
    const char *path;
    char *err;
    size_t errlen;
    uint64_t max_bytes; /* largest array read (bytes) */
} h5r;

/* Names of the links of group g in name order (skipping #refs#, #subsystem#). */
typedef struct names {
    size_t n, cap;
    char **v;
    int nomem; /* set when out of memory */
} names;

static herr_t add_name(hid_t g, const char *name, const H5L_info_t *info, void *op)
{
    (void)g;
    (void)info;
    names *ns = op;
    if (name[0] == '#')
        return 0;
    if (ns->n >= MAX_LINKS)
        return 1;
    if (ns->n == ns->cap) {
        size_t nc = ns->cap ? 2 * ns->cap : 16;
        char **nv = realloc(ns->v, nc * sizeof *nv);
        if (nv == NULL) {
            ns->nomem = 1;
            return -1;
        }
        ns->v = nv;
        ns->cap = nc;
    }
    if ((ns->v[ns->n] = shimmy_strdup(name)) == NULL) {
        ns->nomem = 1;
        return -1;
    }
    ns->n++;
    return 0;
}

static void free_names(names *ns)
{
    for (size_t i = 0; i < ns->n; i++)
        free(ns->v[i]);
    free(ns->v);
    memset(ns, 0, sizeof *ns);
}

/* 0, -1 when the group cannot be listed, -2 when out of memory. */
static int list_links(hid_t g, names *ns)
{
    hsize_t idx = 0;
    memset(ns, 0, sizeof *ns);
    if (H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, add_name, ns) < 0) {
        int nomem = ns->nomem;
        free_names(ns);
        return nomem ? -2 : -1;
    }
    return 0;
}

/* MATLAB_class of obj into cls (""); returns 1 when written as MATLAB
 * writes it (fixed-length, NULLTERM), 0 otherwise (NULLPAD, SPACEPAD,
 * variable length), -1 when absent or unreadable. */
static int read_class(hid_t obj, char *cls, size_t len)
{
    cls[0] = '\0';
    if (H5Aexists(obj, "MATLAB_class") <= 0)
        return -1;
    hid_t a = H5Aopen(obj, "MATLAB_class", H5P_DEFAULT);
    if (a < 0)
        return -1;
    hid_t ft = H5Aget_type(a);
    int style = -1;
    if (ft >= 0 && H5Tget_class(ft) == H5T_STRING) {
        if (H5Tis_variable_str(ft) > 0) {
            hid_t mt = H5Tcopy(H5T_C_S1);
            H5Tset_size(mt, H5T_VARIABLE);
            char *s = NULL;
            if (H5Aread(a, mt, &s) >= 0 && s != NULL) {
                snprintf(cls, len, "%s", s);
                style = 0;
            }
            if (s != NULL) {
                hid_t sp = H5Aget_space(a);
                H5Dvlen_reclaim(mt, sp, H5P_DEFAULT, &s);
                H5Sclose(sp);
            }
            H5Tclose(mt);
        } else {
            /* the bytes as stored (MATLAB writes "double" in 6 bytes, no NUL,
             * though the type says NULLTERM), terminated here */
            size_t n = H5Tget_size(ft);
            hid_t sp = H5Aget_space(a);
            if (n > 0 && n < len && sp >= 0 && H5Sget_simple_extent_npoints(sp) == 1) {
                hid_t mt = H5Tcopy(ft);
                if (H5Aread(a, mt, cls) >= 0) {
                    cls[n] = '\0';
                    style = H5Tget_strpad(ft) == H5T_STR_NULLTERM ? 1 : 0;
                } else {
                    cls[0] = '\0';
                }
                H5Tclose(mt);
            }
            if (sp >= 0)
                H5Sclose(sp);
        }
        /* trailing pad bytes of NULLPAD/SPACEPAD strings */
        size_t k = strlen(cls);
        while (k > 0 && cls[k - 1] == ' ')
            cls[--k] = '\0';
    }
    if (ft >= 0)
        H5Tclose(ft);
    H5Aclose(a);
    return style;
}

static int matio_class(const char *cls)
{
    static const char *const known[] = {
        "double", "single", "int8", "uint8", "int16", "uint16", "int32", "uint32",
        "int64", "uint64", "logical", "char", "struct", "cell", NULL};
    for (size_t i = 0; known[i] != NULL; i++)
        if (strcmp(cls, known[i]) == 0)
            return 1;
    return 0;
}

/* A variable matio would read: every top-level link MATLAB-style. */
static int matio_can_read(hid_t f, const names *ns)
{
    for (size_t i = 0; i < ns->n; i++) {
        hid_t o = H5Oopen(f, ns->v[i], H5P_DEFAULT);
        if (o < 0)
            return 0;
        char cls[64];
        int style = read_class(o, cls, sizeof cls);
        H5Oclose(o);
        if (style != 1 || !matio_class(cls))
            return 0;
    }
    return 1;
}

/* A variable without data that the reader skips (class says why). */
static matvar_t *placeholder(const char *name, enum matio_classes cls, int complex_,
                             size_t rank, const size_t *dims)
{
    matvar_t *v = Mat_VarCalloc();
    if (v == NULL)
        return NULL;
    v->name = shimmy_strdup(name);
    v->rank = rank < 2 ? 2 : (int)rank;
    v->dims = calloc((size_t)v->rank, sizeof *v->dims);
    if (v->name == NULL || v->dims == NULL) {
        Mat_VarFree(v);
        return NULL;
    }
    for (size_t i = 0; i < rank; i++)
        v->dims[i] = dims[i];
    v->class_type = cls;
    v->isComplex = complex_;
    return v;
}

typedef struct numtype {
    enum matio_classes cls;
    enum matio_types type;
    hid_t mem; /* native memory type */
} numtype;

static int class_from_name(const char *cls, numtype *t)
{
    static const struct {
        const char *name;
        enum matio_classes cls;
        enum matio_types type;
    } map[] = {{"double", MAT_C_DOUBLE, MAT_T_DOUBLE}, {"single", MAT_C_SINGLE, MAT_T_SINGLE},
               {"int8", MAT_C_INT8, MAT_T_INT8},       {"uint8", MAT_C_UINT8, MAT_T_UINT8},
               {"int16", MAT_C_INT16, MAT_T_INT16},    {"uint16", MAT_C_UINT16, MAT_T_UINT16},
               {"int32", MAT_C_INT32, MAT_T_INT32},    {"uint32", MAT_C_UINT32, MAT_T_UINT32},
               {"int64", MAT_C_INT64, MAT_T_INT64},    {"uint64", MAT_C_UINT64, MAT_T_UINT64},
               {"logical", MAT_C_UINT8, MAT_T_UINT8}};
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
        if (strcmp(cls, map[i].name) == 0) {
            t->cls = map[i].cls;
            t->type = map[i].type;
            return 1;
        }
    return 0;
}

static int class_from_type(hid_t ft, numtype *t)
{
    H5T_class_t c = H5Tget_class(ft);
    size_t sz = H5Tget_size(ft);
    if (c == H5T_FLOAT) {
        *t = sz == 4 ? (numtype){MAT_C_SINGLE, MAT_T_SINGLE, 0}
                     : (numtype){MAT_C_DOUBLE, MAT_T_DOUBLE, 0};
        return sz == 4 || sz == 8;
    }
    if (c != H5T_INTEGER)
        return 0;
    int sgn = H5Tget_sign(ft) == H5T_SGN_2;
    switch (sz) {
    case 1: *t = sgn ? (numtype){MAT_C_INT8, MAT_T_INT8, 0} : (numtype){MAT_C_UINT8, MAT_T_UINT8, 0}; return 1;
    case 2: *t = sgn ? (numtype){MAT_C_INT16, MAT_T_INT16, 0} : (numtype){MAT_C_UINT16, MAT_T_UINT16, 0}; return 1;
    case 4: *t = sgn ? (numtype){MAT_C_INT32, MAT_T_INT32, 0} : (numtype){MAT_C_UINT32, MAT_T_UINT32, 0}; return 1;
    case 8: *t = sgn ? (numtype){MAT_C_INT64, MAT_T_INT64, 0} : (numtype){MAT_C_UINT64, MAT_T_UINT64, 0}; return 1;
    default: return 0;
    }
}

static hid_t native_for(enum matio_types type)
{
    switch (type) {
    case MAT_T_DOUBLE: return H5T_NATIVE_DOUBLE;
    case MAT_T_SINGLE: return H5T_NATIVE_FLOAT;
    case MAT_T_INT8: return H5T_NATIVE_INT8;
    case MAT_T_UINT8: return H5T_NATIVE_UINT8;
    case MAT_T_INT16: return H5T_NATIVE_INT16;
    case MAT_T_UINT16: return H5T_NATIVE_UINT16;
    case MAT_T_INT32: return H5T_NATIVE_INT32;
    case MAT_T_UINT32: return H5T_NATIVE_UINT32;
    case MAT_T_INT64: return H5T_NATIVE_INT64;
    default: return H5T_NATIVE_UINT64;
    }
}

static matvar_t *convert(h5r *r, hid_t parent, const char *name, int depth,
                         shimmy_status *st);

static matvar_t *read_dataset(h5r *r, hid_t d, const char *name, const char *cls,
                              shimmy_status *st)
{
    hid_t ft = H5Dget_type(d), sp = H5Dget_space(d);
    matvar_t *v = NULL;
    hsize_t hd[32];
    int rank = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
    size_t dims[32];
    size_t numel = 1;
    if (ft < 0 || rank < 0 || rank > 32 || H5Sget_simple_extent_dims(sp, hd, NULL) < 0) {
        *st = shimmy_errf(r->err, r->errlen, SHIMMY_ERR_FORMAT,
                          "%s: variable '%s': HDF5 dataset without a readable shape",
                          r->path, name);
        goto done;
    }
    for (int i = 0; i < rank; i++) {
        dims[i] = (size_t)hd[rank - 1 - i]; /* row-major -> column-major */
        numel *= dims[i];
    }
    if (rank == 0) {
        rank = 2;
        dims[0] = dims[1] = 1;
    } else if (rank == 1) {
        rank = 2;
        dims[1] = 1;
    }
    int empty = 0;
    if (H5Aexists(d, "MATLAB_empty") > 0)
        empty = 1;
    numtype t;
    H5T_class_t tc = H5Tget_class(ft);
    if (empty) {
        size_t z[2] = {0, 0};
        v = placeholder(name, MAT_C_DOUBLE, 0, 2, z);
    } else if (tc == H5T_COMPOUND) { /* MATLAB complex: {real, imag} */
        if (!class_from_name(cls, &t))
            t.cls = MAT_C_DOUBLE;
        v = placeholder(name, t.cls, 1, (size_t)rank, dims);
    } else if (tc == H5T_REFERENCE) {
        v = placeholder(name, MAT_C_CELL, 0, (size_t)rank, dims);
    } else if (strcmp(cls, "char") == 0 && tc == H5T_INTEGER && H5Tget_size(ft) == 2) {
        uint16_t *buf = malloc((numel ? numel : 1) * sizeof *buf);
        if (buf == NULL || (numel && H5Dread(d, H5T_NATIVE_UINT16, H5S_ALL, H5S_ALL,
                                            H5P_DEFAULT, buf) < 0)) {
            free(buf);
            v = placeholder(name, MAT_C_CHAR, 0, (size_t)rank, dims);
        } else {
            v = Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT16, rank, dims, buf, 0);
            free(buf);
        }
    } else if ((cls[0] != '\0' && class_from_name(cls, &t)) ||
               (cls[0] == '\0' && class_from_type(ft, &t))) {
        size_t esz = Mat_SizeOf(t.type);
        if (numel != 0 && ((uint64_t)numel > r->max_bytes / esz)) {
            *st = shimmy_errf(r->err, r->errlen, SHIMMY_ERR_FORMAT,
                              "%s: variable '%s': %zu elements do not fit the file",
                              r->path, name, numel);
            goto done;
        }
        void *buf = malloc(numel ? numel * esz : 1);
        if (buf == NULL) {
            *st = shimmy_errf(r->err, r->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory",
                              r->path);
            goto done;
        }
        if (numel && H5Dread(d, native_for(t.type), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
            free(buf);
            *st = shimmy_errf(r->err, r->errlen, SHIMMY_ERR_FORMAT,
                              "%s: variable '%s': HDF5 cannot read the data", r->path, name);
            goto done;
        }
        v = Mat_VarCreate(name, t.cls, t.type, rank, dims, buf, 0);
        if (v != NULL && strcmp(cls, "logical") == 0)
            v->isLogical = 1;
        free(buf);
    } else {
        v = placeholder(name, MAT_C_OPAQUE, 0, (size_t)rank, dims);
    }
    if (v == NULL && *st == SHIMMY_OK)
        *st = shimmy_errf(r->err, r->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", r->path);
done:
    if (ft >= 0)
        H5Tclose(ft);
    if (sp >= 0)
        H5Sclose(sp);
    return v;
}

static matvar_t *read_group(h5r *r, hid_t g, const char *name, const char *cls, int depth,
                            shimmy_status *st)
{
    size_t one[2] = {1, 1};
    if (cls[0] != '\0' && strcmp(cls, "struct") != 0) {
        enum matio_classes c = strcmp(cls, "function_handle") == 0 ? MAT_C_FUNCTION
                               : strcmp(cls, "sparse") == 0        ? MAT_C_SPARSE
                                                                   : MAT_C_OPAQUE;
        return placeholder(name, c, 0, 2, one);
    }
    if (depth >= MAX_H5_DEPTH)
        return placeholder(name, MAT_C_OPAQUE, 0, 2, one);
    names ns;
    int listed = list_links(g, &ns);
    if (listed == -2) {
        *st = shimmy_errf(r->err, r->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", r->path);
        return NULL;
    }
    if (listed != 0) {
        *st = shimmy_errf(r->err, r->errlen, SHIMMY_ERR_FORMAT,
                          "%s: variable '%s': the HDF5 group cannot be listed", r->path, name);
        return NULL;
    }
    const char **fields = calloc(ns.n ? ns.n : 1, sizeof *fields);
    matvar_t *s = NULL;
    if (fields != NULL) {
        for (size_t i = 0; i < ns.n; i++)
            fields[i] = ns.v[i];
        s = Mat_VarCreateStruct(name, 2, one, fields, (unsigned)ns.n);
    }
    free(fields);
    if (s == NULL)
        *st = shimmy_errf(r->err, r->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", r->path);
    for (size_t i = 0; s != NULL && *st == SHIMMY_OK && i < ns.n; i++) {
        matvar_t *fv = convert(r, g, ns.v[i], depth + 1, st);
        if (fv != NULL)
            Mat_VarFree(Mat_VarSetStructFieldByName(s, ns.v[i], 0, fv));
    }
    free_names(&ns);
    if (*st != SHIMMY_OK) {
        Mat_VarFree(s);
        return NULL;
    }
    return s;
}

static matvar_t *convert(h5r *r, hid_t parent, const char *name, int depth,
                         shimmy_status *st)
{
    hid_t o = H5Oopen(parent, name, H5P_DEFAULT);
    if (o < 0) {
        *st = shimmy_errf(r->err, r->errlen, SHIMMY_ERR_FORMAT,
                          "%s: variable '%s': HDF5 cannot open it", r->path, name);
        return NULL;
    }
    char cls[64];
    (void)read_class(o, cls, sizeof cls);
    H5I_type_t kind = H5Iget_type(o);
    matvar_t *v = NULL;
    if (kind == H5I_DATASET) {
        v = read_dataset(r, o, name, cls, st);
    } else if (kind == H5I_GROUP) {
        v = read_group(r, o, name, cls, depth, st);
    } else {
        size_t one[2] = {1, 1};
        v = placeholder(name, MAT_C_OPAQUE, 0, 2, one);
    }
    H5Oclose(o);
    return v;
}

shimmy_status ingest_mat_h5_read(const char *path, uint64_t file_size,
                                 struct ingest_mat_file *f, int *used, char *err,
                                 size_t errlen)
{
    *used = 0;
    H5E_auto2_t old_fn;
    void *old_data;
    H5Eget_auto2(H5E_DEFAULT, &old_fn, &old_data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    shimmy_status st = SHIMMY_OK;
    hid_t fid = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    names ns = {0};
    int listed = fid >= 0 ? list_links(fid, &ns) : -1;
    if (listed == -2) {
        H5Fclose(fid);
        H5Eset_auto2(H5E_DEFAULT, old_fn, old_data);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    }
    if (listed != 0) {
        /* matio opens it again and reports what is wrong */
        if (fid >= 0)
            H5Fclose(fid);
        H5Eset_auto2(H5E_DEFAULT, old_fn, old_data);
        return SHIMMY_OK;
    }
    if (!matio_can_read(fid, &ns)) {
        *used = 1;
        h5r r = {.path = path, .err = err, .errlen = errlen,
                 .max_bytes = (file_size + 1) * 1100u};
        f->vars = calloc(ns.n ? ns.n : 1, sizeof *f->vars);
        if (f->vars == NULL)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
        for (size_t i = 0; st == SHIMMY_OK && i < ns.n; i++) {
            matvar_t *v = convert(&r, fid, ns.v[i], 0, &st);
            if (v != NULL)
                f->vars[f->n++] = v;
        }
    }
    free_names(&ns);
    H5Fclose(fid);
    H5Eset_auto2(H5E_DEFAULT, old_fn, old_data);
    return st;
}
