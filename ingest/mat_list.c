/*
 * mat_list.c - every numeric array of a MAT-file with its MATLAB path
 * ("s.f", "s(2).f", "c{3}"), for tests against SciPy's loadmat and for
 * inspecting files whose layout the recording reader does not recognise.
 */
#include "ingest/mat_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ingest_mat_listing_init(ingest_mat_listing *l)
{
    memset(l, 0, sizeof *l);
}

void ingest_mat_listing_release(ingest_mat_listing *l)
{
    if (l == NULL)
        return;
    for (size_t i = 0; i < l->n_arrays; i++) {
        free(l->arrays[i].name);
        free(l->arrays[i].dims);
        free(l->arrays[i].values);
    }
    free(l->arrays);
    ingest_mat_free_strings(l->skipped, l->n_skipped);
    memset(l, 0, sizeof *l);
}

const ingest_mat_array *ingest_mat_listing_find(const ingest_mat_listing *l,
                                                const char *name)
{
    for (size_t i = 0; i < l->n_arrays; i++)
        if (strcmp(l->arrays[i].name, name) == 0)
            return &l->arrays[i];
    return NULL;
}

typedef struct lister {
    ingest_mat_listing *l;
    const char *path;
    char *err;
    size_t errlen;
} lister;

static shimmy_status nomem(lister *ls)
{
    return shimmy_errf(ls->err, ls->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", ls->path);
}

static shimmy_status add_skipped(lister *ls, const char *name, const char *reason)
{
    size_t n = strlen(name) + strlen(reason) + 3;
    char *s = malloc(n);
    char **list = realloc(ls->l->skipped, (ls->l->n_skipped + 1) * sizeof *list);
    if (list != NULL)
        ls->l->skipped = list;
    if (s == NULL || list == NULL) {
        free(s);
        return nomem(ls);
    }
    snprintf(s, n, "%s: %s", name, reason);
    list[ls->l->n_skipped++] = s;
    return SHIMMY_OK;
}

static shimmy_status add_array(lister *ls, const char *name, matvar_t *v)
{
    ingest_mat_listing *l = ls->l;
    ingest_mat_array *a = realloc(l->arrays, (l->n_arrays + 1) * sizeof *a);
    if (a == NULL)
        return nomem(ls);
    l->arrays = a;
    ingest_mat_array e = {0};
    e.name = shimmy_strdup(name);
    e.class_name = ingest_mat_class_name(v);
    e.rank = v->rank > 0 ? (size_t)v->rank : 0;
    e.dims = malloc((e.rank ? e.rank : 1) * sizeof *e.dims);
    if (e.name == NULL || e.dims == NULL) {
        free(e.name);
        free(e.dims);
        return nomem(ls);
    }
    for (size_t i = 0; i < e.rank; i++)
        e.dims[i] = v->dims[i];
    shimmy_status st = ingest_mat_take_doubles(v, &e.values, &e.n, ls->path, ls->err,
                                               ls->errlen);
    if (st != SHIMMY_OK) {
        free(e.name);
        free(e.dims);
        return st;
    }
    a[l->n_arrays++] = e;
    return SHIMMY_OK;
}

static shimmy_status walk(lister *ls, const char *name, matvar_t *v)
{
    if (v == NULL)
        return SHIMMY_OK;
    size_t numel = ingest_mat_numel(v);
    if (v->class_type == MAT_C_STRUCT) {
        unsigned nf = Mat_VarGetNumberOfFields(v);
        char *const *fields = Mat_VarGetStructFieldnames(v);
        for (size_t e = 0; e < numel && v->data != NULL; e++)
            for (unsigned f = 0; f < nf; f++) {
                /* A repeated field name (possible in files, not in MATLAB)
                 * is listed as SciPy's loadmat names it: _<k>_name. */
                char sub[1024], field[300];
                unsigned rep = 0;
                for (unsigned g = 0; g < f; g++)
                    rep += strcmp(fields[g], fields[f]) == 0;
                if (rep)
                    snprintf(field, sizeof field, "_%u_%s", rep, fields[f]);
                else
                    snprintf(field, sizeof field, "%s", fields[f]);
                if (numel == 1)
                    snprintf(sub, sizeof sub, "%s.%s", name, field);
                else
                    snprintf(sub, sizeof sub, "%s(%zu).%s", name, e + 1, field);
                shimmy_status st = walk(ls, sub, Mat_VarGetStructFieldByIndex(v, f, e));
                if (st != SHIMMY_OK)
                    return st;
            }
        return SHIMMY_OK;
    }
    if (v->class_type == MAT_C_CELL) {
        for (size_t e = 0; e < numel && v->data != NULL; e++) {
            char sub[1024];
            snprintf(sub, sizeof sub, "%s{%zu}", name, e + 1);
            shimmy_status st = walk(ls, sub, Mat_VarGetCell(v, (int)e));
            if (st != SHIMMY_OK)
                return st;
        }
        return SHIMMY_OK;
    }
    if (v->class_type == MAT_C_CHAR)
        return add_skipped(ls, name, "char");
    const char *why = ingest_mat_skip_reason(v);
    if (why != NULL)
        return add_skipped(ls, name, why);
    return add_array(ls, name, v);
}

shimmy_status ingest_mat_list(const char *path, ingest_mat_listing *l, char *err,
                              size_t errlen)
{
    ingest_mat_listing_init(l);
    ingest_mat_file f;
    shimmy_status st = ingest_mat_file_read(path, &f, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    l->info = f.info;
    lister ls = {.l = l, .path = path, .err = err, .errlen = errlen};
    for (size_t i = 0; i < f.n && st == SHIMMY_OK; i++)
        st = walk(&ls, f.vars[i]->name, f.vars[i]);
    ingest_mat_file_release(&f);
    if (st != SHIMMY_OK)
        ingest_mat_listing_release(l);
    return st;
}
