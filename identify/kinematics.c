/*
 * kinematics.c - the per-sample rigid-body solve (identify/motion.h,
 * step 4): at each sample, least squares over the sensors whose reading is
 * valid, on the unknowns the full layout solves. Availability patterns are
 * few (a clipped or missing channel now and then), so the pseudo-inverse of
 * each pattern is made once (shimmy_pinv, by SVD) and cached.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/linalg.h"
#include "identify/motion_internal.h"

const int mo_comp_unknown[MO_NCOMP] = {IDENT_Y, IDENT_YAW, IDENT_ROLL};

/* A projector diagonal this close to 1 means the unknown is estimable. */
#define MO_ESTIMABLE_TOL 1e-9
/* More patterns than this means the data are not "a sensor lost now and
 * then": refuse rather than spend memory on them. */
#define MO_MAX_PATTERNS 4096

typedef struct pattern {
    uint64_t mask;              /* bit s: sensor s available */
    int estimable[MO_NCOMP];
    double *solve;              /* MO_NCOMP x ns: row c gives component c */
    double condition;           /* of the estimable part, INFINITY if none */
} pattern;

typedef struct cache {
    const ident_layout *L;
    double max_condition;
    size_t np, cap;
    pattern *p;
    /* scratch for one pattern: its rows of the design, their pseudo-inverse */
    double *a, *pinv;
} cache;

static void cache_release(cache *c)
{
    for (size_t i = 0; i < c->np; i++)
        free(c->p[i].solve);
    free(c->p);
    free(c->a);
    free(c->pinv);
}

/* Builds the pseudo-inverse of the available rows on the solved columns. */
static shimmy_status make_pattern(cache *c, uint64_t mask, pattern *pt, char *err,
                                  size_t errlen)
{
    const ident_layout *L = c->L;
    size_t ns = L->n_sensors, k = L->n_solved;
    memset(pt, 0, sizeof *pt);
    pt->mask = mask;
    pt->condition = INFINITY;
    pt->solve = calloc(MO_NCOMP * ns, sizeof *pt->solve);
    if (pt->solve == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    size_t rows[64], m = 0;
    for (size_t i = 0; i < ns; i++)
        if (mask >> i & 1u)
            rows[m++] = i;
    if (m == 0)
        return SHIMMY_OK;
    for (size_t r = 0; r < m; r++)
        for (size_t j = 0; j < k; j++)
            c->a[r * k + j] = L->design[rows[r] * IDENT_N_UNKNOWNS + (size_t)L->solved[j]];
    /* singular values below s_max / max_condition are dropped */
    size_t rank = 0;
    double cond = INFINITY;
    shimmy_status st =
        shimmy_pinv(c->a, m, k, c->max_condition, c->pinv, &rank, &cond, err, errlen);
    if (st == SHIMMY_ERR_NUMERIC)
        return shimmy_errf(err, errlen, st, "kinematics: SVD failed");
    if (st != SHIMMY_OK)
        return st;
    if (rank == 0)
        return SHIMMY_OK;
    pt->condition = cond;
    for (int comp = 0; comp < MO_NCOMP; comp++) {
        size_t j = k;
        for (size_t jj = 0; jj < k; jj++)
            if (L->solved[jj] == mo_comp_unknown[comp])
                j = jj;
        if (j == k)
            continue; /* not solved by the layout: assumed zero, never measured */
        /* Estimable iff e_j lies in the row space: the projector onto it,
         * A^+ A = V_r V_r^T, has (A^+ A)_jj = 1. */
        double pjj = 0.0;
        for (size_t r = 0; r < m; r++)
            pjj += c->pinv[j * m + r] * c->a[r * k + j];
        if (!(fabs(pjj - 1.0) <= MO_ESTIMABLE_TOL))
            continue;
        pt->estimable[comp] = 1;
        /* Row j of the pseudo-inverse, spread over the sensor indices. */
        for (size_t r = 0; r < m; r++)
            pt->solve[(size_t)comp * ns + rows[r]] = c->pinv[j * m + r];
    }
    return SHIMMY_OK;
}

static shimmy_status find_pattern(cache *c, uint64_t mask, size_t *hint, char *err,
                                  size_t errlen)
{
    if (*hint < c->np && c->p[*hint].mask == mask)
        return SHIMMY_OK;
    for (size_t i = 0; i < c->np; i++)
        if (c->p[i].mask == mask) {
            *hint = i;
            return SHIMMY_OK;
        }
    if (c->np >= MO_MAX_PATTERNS)
        return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                           "kinematics: more than %d different sets of valid sensors; the "
                           "recording's channels fail too erratically",
                           MO_MAX_PATTERNS);
    if (c->np == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 8;
        pattern *np = realloc(c->p, cap * sizeof *np);
        if (np == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        c->p = np;
        c->cap = cap;
    }
    shimmy_status st = make_pattern(c, mask, &c->p[c->np], err, errlen);
    if (st != SHIMMY_OK) {
        free(c->p[c->np].solve);
        return st;
    }
    *hint = c->np++;
    return SHIMMY_OK;
}

shimmy_status mo_kin_solve(const ident_layout *L, const mo_input *in, double max_condition,
                           double *comp[MO_NCOMP], mo_kin_stats *st, char *err,
                           size_t errlen)
{
    size_t ns = L->n_sensors, n = in->n, k = L->n_solved;
    memset(st, 0, sizeof *st);
    if (ns == 0 || ns > 64 || in->ns != ns)
        return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                           "kinematics: %zu sensors (1 to 64 are supported)", ns);
    cache c = {.L = L, .max_condition = max_condition};
    c.a = malloc(ns * k * sizeof *c.a);
    c.pinv = malloc(ns * k * sizeof *c.pinv);
    if (c.a == NULL || c.pinv == NULL) {
        cache_release(&c);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    shimmy_status status = SHIMMY_OK;
    size_t hint = 0;
    /* Chunk by chunk: each sample's availability mask, then runs of samples
     * with the same mask solved sensor by sensor over the run. Each sample's
     * sum is formed in the same order as one sample at a time (0, then
     * + row[s] x[s] for the available s ascending), so the result is the
     * same bit for bit; the loops over the run have no dependence and are
     * vectorised. */
    enum { KCHUNK = 1024 };
    uint64_t mk[KCHUNK];
    for (size_t c0 = 0; c0 < n && status == SHIMMY_OK; c0 += KCHUNK) {
        size_t len = n - c0 < KCHUNK ? n - c0 : KCHUNK;
        memset(mk, 0, len * sizeof *mk);
        for (size_t s = 0; s < ns; s++) {
            const unsigned char *bad = in->bad + s * n + c0;
            for (size_t i = 0; i < len; i++)
                mk[i] |= (uint64_t)(bad[i] == 0) << s;
        }
        for (size_t r0 = 0; r0 < len && status == SHIMMY_OK;) {
            uint64_t mask = mk[r0];
            size_t r1 = r0 + 1;
            while (r1 < len && mk[r1] == mask)
                r1++;
            status = find_pattern(&c, mask, &hint, err, errlen);
            if (status != SHIMMY_OK)
                break;
            const pattern *pt = &c.p[hint];
            const size_t i0 = c0 + r0, m = r1 - r0;
            for (int q = 0; q < MO_NCOMP; q++) {
                if (comp[q] == NULL)
                    continue;
                double *o = comp[q] + i0;
                if (!pt->estimable[q]) {
                    for (size_t i = 0; i < m; i++)
                        o[i] = NAN;
                    continue;
                }
                const double *row = pt->solve + (size_t)q * ns;
                for (size_t i = 0; i < m; i++)
                    o[i] = 0.0;
                for (size_t s = 0; s < ns; s++) {
                    if (!(mask >> s & 1u))
                        continue;
                    const double rs = row[s];
                    const double *x = in->x + s * n + i0;
                    for (size_t i = 0; i < m; i++)
                        o[i] += rs * x[i];
                }
            }
            r0 = r1;
        }
    }
    if (status == SHIMMY_OK) {
        st->n_patterns = c.np;
        st->condition_worst = 0.0;
        for (size_t i = 0; i < c.np; i++)
            if (c.p[i].estimable[MO_LAT] && c.p[i].estimable[MO_YAW] &&
                c.p[i].condition > st->condition_worst)
                st->condition_worst = c.p[i].condition;
    }
    cache_release(&c);
    return status;
}
