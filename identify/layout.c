/* layout.c - observability of the axle's rigid-body motion from a sensor
 * layout (identify/layout.h): the design matrix
 * [n, r x n] per sensor, the greedy choice of solvable unknowns, and the
 * least-squares solve matrix (the pseudo-inverse, common/linalg.h). */
#include "common/linalg.h"
#include "identify/identify.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const accel_names[IDENT_N_UNKNOWNS] = {"a_x", "a_y", "a_z",
                                                          "roll", "pitch", "yaw"};
static const char *const disp_names[IDENT_N_UNKNOWNS] = {"x", "y", "z",
                                                         "roll", "pitch", "yaw"};

const char *ident_unknown_name(ident_layout_kind kind, int unknown)
{
    if (unknown < 0 || unknown >= IDENT_N_UNKNOWNS)
        return "?";
    return kind == IDENT_LAYOUT_DISPLACEMENT ? disp_names[unknown] : accel_names[unknown];
}

void ident_layout_params_init(ident_layout_params *p)
{
    p->max_condition = 1e6;
}

void ident_layout_init(ident_layout *layout)
{
    memset(layout, 0, sizeof *layout);
}

void ident_layout_release(ident_layout *layout)
{
    if (layout == NULL)
        return;
    free(layout->design);
    free(layout->solve);
    free(layout->gear_channel);
    ident_layout_init(layout);
}

/* Design row of one sensor: [n, r x n] (translation) or [0, n] (rotation). */
static void design_row(const ident_sensor *s, double row[IDENT_N_UNKNOWNS])
{
    const double *r = s->position_m, *n = s->axis;
    if (s->rotational) {
        row[0] = row[1] = row[2] = 0.0;
        row[3] = n[0];
        row[4] = n[1];
        row[5] = n[2];
        return;
    }
    row[0] = n[0];
    row[1] = n[1];
    row[2] = n[2];
    row[3] = r[1] * n[2] - r[2] * n[1];
    row[4] = r[2] * n[0] - r[0] * n[2];
    row[5] = r[0] * n[1] - r[1] * n[0];
}

/* The design columns `cols` (k of them) as an n x k matrix into work. */
static void columns_of(const double *design, size_t n, const int *cols, size_t k,
                       double *work)
{
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < k; j++)
            work[i * k + j] = design[i * IDENT_N_UNKNOWNS + (size_t)cols[j]];
}

/* Singular values of the design columns `cols` into s (descending); work
 * holds n * k doubles. Returns the LAPACK info (0 on success). */
static int column_svd(const double *design, size_t n, const int *cols, size_t k,
                      double *work, double *s, double *superb)
{
    columns_of(design, n, cols, k, work);
    double dummy = 0.0;
    return LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)n, (lapack_int)k, work,
                          (lapack_int)k, s, &dummy, 1, &dummy, 1, superb);
}

/* Condition number of the columns, +inf when rank deficient (or n < k). */
static double columns_condition(const double *design, size_t n, const int *cols, size_t k,
                                double *work, double *s, double *superb)
{
    if (n < k)
        return INFINITY;
    if (column_svd(design, n, cols, k, work, s, superb) != 0)
        return INFINITY;
    if (!(s[k - 1] > 0.0))
        return INFINITY;
    return s[0] / s[k - 1];
}

static int column_zero(const double *design, size_t n, int col)
{
    for (size_t i = 0; i < n; i++)
        if (design[i * IDENT_N_UNKNOWNS + (size_t)col] != 0.0)
            return 0;
    return 1;
}

static shimmy_status not_observable(const double *design, size_t n, ident_layout_kind kind,
                                    char *err, size_t errlen)
{
    int acc = kind == IDENT_LAYOUT_ACCELERATION;
    const char *what = acc ? "accelerometers" : "displacement sensors";
    if (n == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "no %s: lateral translation and yaw need at least three (a "
                           "lateral one and two longitudinal ones at different lateral "
                           "positions)",
                           what);
    if (column_zero(design, n, IDENT_Y))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "lateral %s %s is not observable: needs %s with a lateral (y) "
                           "axis component",
                           acc ? "acceleration" : "displacement",
                           ident_unknown_name(kind, IDENT_Y),
                           acc ? "an accelerometer" : "a displacement sensor");
    const char *yaw_fix = acc ? "needs two longitudinal accelerometers at different lateral "
                                "positions, or two lateral accelerometers at different "
                                "longitudinal positions"
                              : "needs a yaw angle sensor (angle, axis z), two longitudinal "
                                "displacement sensors at different lateral positions, or two "
                                "lateral ones at different longitudinal positions";
    if (column_zero(design, n, IDENT_YAW))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "yaw is not observable: %s",
                           yaw_fix);
    return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                       "yaw is not observable: %s (the readings cannot separate lateral "
                       "%s from yaw)",
                       yaw_fix, ident_unknown_name(kind, IDENT_Y));
}

shimmy_status ident_layout_analyse(const ident_sensor *sensors, size_t n,
                                   ident_layout_kind kind,
                                   const ident_layout_params *p, ident_layout *out,
                                   char *err, size_t errlen)
{
    ident_layout_release(out);
    ident_layout_params def;
    if (p == NULL) {
        ident_layout_params_init(&def);
        p = &def;
    }
    if (!(p->max_condition >= 1.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "layout: max_condition %g must be >= 1", p->max_condition);
    for (size_t i = 0; i < n; i++) {
        const ident_sensor *s = &sensors[i];
        double n2 = 0.0;
        int finite = 1;
        for (int k = 0; k < 3; k++) {
            n2 += s->axis[k] * s->axis[k];
            finite &= isfinite(s->axis[k]) && (s->rotational || isfinite(s->position_m[k]));
        }
        if (!finite || !(fabs(n2 - 1.0) <= 1e-9))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "layout: sensor %zu needs a finite position and a unit axis",
                               i);
    }
    size_t nn = n > 0 ? n : 1;
    double *design = malloc(nn * IDENT_N_UNKNOWNS * sizeof *design);
    double *work = malloc(nn * IDENT_N_UNKNOWNS * sizeof *work);
    double *solve = malloc(nn * IDENT_N_UNKNOWNS * sizeof *solve);
    if (design == NULL || work == NULL || solve == NULL) {
        free(design);
        free(work);
        free(solve);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++)
        design_row(&sensors[i], design + i * IDENT_N_UNKNOWNS);

    double s[IDENT_N_UNKNOWNS];
    double superb[IDENT_N_UNKNOWNS];
    int cols[IDENT_N_UNKNOWNS] = {IDENT_Y, IDENT_YAW};
    size_t k = 2;
    shimmy_status st = SHIMMY_OK;
    if (!(columns_condition(design, n, cols, k, work, s, superb) <= p->max_condition))
        st = not_observable(design, n, kind, err, errlen);
    /* Greedy: longitudinal when sensed, then roll, pitch, vertical. */
    static const int optional[] = {IDENT_X, IDENT_ROLL, IDENT_PITCH, IDENT_Z};
    for (size_t j = 0; j < 4 && st == SHIMMY_OK; j++) {
        cols[k] = optional[j];
        if (columns_condition(design, n, cols, k + 1, work, s, superb) <= p->max_condition)
            k++;
    }
    if (st == SHIMMY_OK) {
        /* In unknown order, so that rows of `solve` follow IDENT_*. */
        int sorted[IDENT_N_UNKNOWNS];
        size_t m = 0;
        for (int q = 0; q < IDENT_N_UNKNOWNS; q++)
            for (size_t j = 0; j < k; j++)
                if (cols[j] == q)
                    sorted[m++] = q;
        /* the least-squares solve: the pseudo-inverse of the chosen columns
         * (their condition is within max_condition: every value is kept) */
        columns_of(design, n, sorted, k, work);
        double cond = INFINITY;
        st = shimmy_pinv(work, n, k, INFINITY, solve, NULL, &cond, err, errlen);
        if (st == SHIMMY_ERR_NUMERIC)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC, "layout: SVD failed");
        if (st == SHIMMY_OK) {
            out->kind = kind;
            out->n_sensors = n;
            out->design = design;
            out->solve = solve;
            out->n_solved = k;
            out->condition = cond;
            for (size_t j = 0; j < k; j++) {
                out->solved[j] = sorted[j];
                out->is_solved[sorted[j]] = 1;
            }
            design = solve = NULL;
        }
    }
    free(design);
    free(work);
    free(solve);
    return st;
}

void ident_layout_describe(const ident_layout *layout, char *buf, size_t len)
{
    if (len == 0)
        return;
    size_t used = (size_t)snprintf(buf, len, "solved");
    for (size_t j = 0; j < layout->n_solved && used < len; j++)
        used += (size_t)snprintf(buf + used, len - used, "%s %s", j ? "," : "",
                                 ident_unknown_name(layout->kind, layout->solved[j]));
    int first = 1;
    for (int q = 0; q < IDENT_N_UNKNOWNS && used < len; q++)
        if (!layout->is_solved[q]) {
            used += (size_t)snprintf(buf + used, len - used, "%s%s",
                                     first ? "; assumed zero: " : ", ",
                                     ident_unknown_name(layout->kind, q));
            first = 0;
        }
    /* DESIGN.md section 3: y_c = y_axle + R phi needs roll. */
    if (!layout->is_solved[IDENT_ROLL] && used < len)
        snprintf(buf + used, len - used, " (so y_c = y_axle)");
}
