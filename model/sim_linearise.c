/* sim_linearise.c - the closed loop of the simulation linearised: the linear
 * yaw element, or every non-linear element replaced by its describing
 * function (thesis section 5.6, figure 5.27), and its eigenvalues. */
#include "common/linalg.h"
#include "model/simulate.h"
#include "model/sim_internal.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Describing-function gains of the yaw element at one operating point. */
typedef struct lin_gains {
    double link;     /* stiffness factor of the free-play (1: none) */
    double damping;  /* yaw damping k_psi plus the friction's eq. 5.7 (N m s/rad) */
    double c_eq;     /* damper spring, eq. 5.14 (N m/rad) */
    double k_eq;     /* damper damping, eq. 5.19 (N m s/rad) */
    int damper;
} lin_gains;

/* Closed-loop matrix (N x N, N = n + damper) into acl. */
static void closed_loop(const sim_mats *m, double cpsi, const lin_gains *g, double *acl)
{
    size_t n = m->n, nn = n + (g->damper ? 1 : 0);
    const double *c0 = m->c + MODEL_SIM_Y_DPSI * n, *c1 = m->c + MODEL_SIM_Y_DPSI_RATE * n;
    double kl = cpsi * g->link;
    for (size_t i = 0; i < n; i++) {
        double b0 = m->b[i * MODEL_SIM_NU + MODEL_SIM_U_YAW_MOMENT];
        for (size_t j = 0; j < n; j++)
            acl[i * nn + j] = m->a[i * n + j] + b0 * (-kl * c0[j] - g->damping * c1[j]);
        if (g->damper)
            acl[i * nn + n] = b0 * kl; /* u0 = -kl (d - x_d) - ... */
    }
    if (g->damper) {
        /* x_d' = (kl (d - x_d) - c_eq x_d) / k_eq */
        for (size_t j = 0; j < n; j++)
            acl[n * nn + j] = kl * c0[j] / g->k_eq;
        acl[n * nn + n] = -(kl + g->c_eq) / g->k_eq;
    }
}

/* Eigenvalues (and right eigenvectors when vc != NULL) of the N x N matrix a. */
static shimmy_status eig(const double *a, size_t nn, double *wr, double *wi,
                         double complex *vc, char *err, size_t errlen)
{
    return shimmy_eig(a, nn, wr, wi, vc, err, errlen);
}

/* Index of the least damped oscillatory eigenvalue (Im > 0), or -1. */
static int least_damped(const double *wr, const double *wi, size_t nn)
{
    int best = -1;
    double best_z = INFINITY;
    for (size_t i = 0; i < nn; i++) {
        double mag = hypot(wr[i], wi[i]);
        if (!(wi[i] > 1e-9 * (mag + 1.0)))
            continue;
        double zeta = -wr[i] / mag;
        if (zeta < best_z) {
            best_z = zeta;
            best = (int)i;
        }
    }
    return best;
}

shimmy_status model_sim_eigenvalues(const model_sim_plant *plant, double v_mps, double *re,
                                    double *im, char *err, size_t errlen)
{
    sim_mats m;
    shimmy_status st = sim_mats_build(plant, v_mps, v_mps, &m, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    sim_mats_at(&m, v_mps);
    size_t n = plant->n;
    double *acl = malloc(n * n * sizeof *acl);
    if (acl == NULL) {
        sim_mats_release(&m);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    lin_gains g = {1.0, plant->yaw_damping, 0.0, 1.0, 0};
    closed_loop(&m, plant->yaw_stiffness, &g, acl);
    st = eig(acl, n, re, im, NULL, err, errlen);
    free(acl);
    sim_mats_release(&m);
    return st;
}

shimmy_status model_sim_linearised(const model_sim_plant *plant, const model_nonlinear *nl,
                                   double v_mps, double a_m, double *damping, double *freq_hz,
                                   char *err, size_t errlen)
{
    if (!(a_m > 0.0) || !isfinite(a_m))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "linearisation: amplitude %g must be > 0", a_m);
    sim_mats m;
    shimmy_status st = sim_mats_build(plant, v_mps, v_mps, &m, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    sim_mats_at(&m, v_mps);
    size_t n = plant->n;
    int damper = nl != NULL && nl->damper.present;
    int freeplay = nl != NULL && nl->freeplay.present;
    int friction = nl != NULL && nl->friction.present;
    size_t nn = n + (damper ? 1 : 0);
    double *acl = malloc((nn * nn + 2 * nn) * sizeof *acl);
    double complex *vc = malloc(nn * nn * sizeof *vc);
    if (acl == NULL || vc == NULL) {
        free(acl);
        free(vc);
        sim_mats_release(&m);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    double *wr = acl + nn * nn, *wi = wr + nn;
    /* the linear loop's least damped mode starts the fixed point */
    lin_gains g = {1.0, plant->yaw_damping, 0.0, 1.0, 0};
    closed_loop(&m, plant->yaw_stiffness, &g, acl);
    st = eig(acl, n, wr, wi, NULL, err, errlen);
    int k = st == SHIMMY_OK ? least_damped(wr, wi, n) : -1;
    double omega = k >= 0 ? wi[k] : 1.0;
    /* amplitudes of the relative yaw (friction) and of the link (free-play);
     * equal to a_m without the damper, from the mode shape with it */
    double a_dpsi = a_m, a_link = a_m;
    double zeta = NAN;
    for (int it = 0; st == SHIMMY_OK && it < 200; it++) {
        g.damper = damper;
        g.link = freeplay ? model_df_freeplay(a_link, nl->freeplay.half_gap_rad) : 1.0;
        g.damping = plant->yaw_damping +
                    (friction ? model_df_friction(nl->friction.moment_nm, a_dpsi, omega) : 0.0);
        if (damper) {
            const model_nl_damper *d = &nl->damper;
            g.c_eq = model_df_preload_spring(d->centre_stiffness, d->off_centre_stiffness,
                                             d->preload_nm, a_m);
            g.k_eq = d->linear_damping +
                     model_df_quadratic_damping(d->quadratic_damping, a_m, omega);
        }
        closed_loop(&m, plant->yaw_stiffness, &g, acl);
        st = eig(acl, nn, wr, wi, vc, err, errlen);
        if (st != SHIMMY_OK)
            break;
        k = least_damped(wr, wi, nn);
        if (k < 0) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC,
                             "linearisation at amplitude %g: no oscillatory mode", a_m);
            break;
        }
        double new_omega = wi[k];
        double na_dpsi = a_m, na_link = a_m;
        if (damper) {
            /* mode shape: column k of vc (wi[k] > 0) */
            const double *c0 = m.c + MODEL_SIM_Y_DPSI * n;
            double dre = 0.0, dim = 0.0;
            for (size_t j = 0; j < n; j++) {
                dre += c0[j] * creal(vc[j * nn + (size_t)k]);
                dim += c0[j] * cimag(vc[j * nn + (size_t)k]);
            }
            double xre = creal(vc[n * nn + (size_t)k]), xim = cimag(vc[n * nn + (size_t)k]);
            double xa = hypot(xre, xim);
            if (xa > 0.0) {
                na_dpsi = a_m * hypot(dre, dim) / xa;
                na_link = a_m * hypot(dre - xre, dim - xim) / xa;
            }
        }
        double change = fabs(new_omega - omega) / omega +
                        fabs(na_dpsi - a_dpsi) / a_dpsi + fabs(na_link - a_link) / a_link;
        omega = new_omega;
        a_dpsi = 0.5 * (a_dpsi + na_dpsi);
        a_link = 0.5 * (a_link + na_link);
        zeta = -wr[k] / hypot(wr[k], wi[k]);
        if (change < 1e-11)
            break;
    }
    if (st == SHIMMY_OK) {
        *damping = zeta;
        *freq_hz = omega / (2.0 * M_PI);
    }
    free(acl);
    free(vc);
    sim_mats_release(&m);
    return st;
}

/* Bisection of the zero of the least damping between amplitudes lo and hi
 * (damping z_lo at lo); the frequency there into *f. */
static shimmy_status crossing(const model_sim_plant *plant, const model_nonlinear *nl,
                              double v_mps, double lo, double hi, double z_lo, double *a,
                              double *f, char *err, size_t errlen)
{
    shimmy_status st = SHIMMY_OK;
    double z;
    for (int it = 0; it < 60 && st == SHIMMY_OK && hi - lo > 1e-12 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        st = model_sim_linearised(plant, nl, v_mps, mid, &z, f, err, errlen);
        if ((z < 0.0) == (z_lo < 0.0))
            lo = mid;
        else
            hi = mid;
    }
    *a = 0.5 * (lo + hi);
    return st;
}

shimmy_status model_sim_limit_cycle(const model_sim_plant *plant, const model_nonlinear *nl,
                                    double v_mps, double a0, double a1, size_t n_points,
                                    double *damping, double *freq_hz, model_sim_cycles *out,
                                    char *err, size_t errlen)
{
    if (!(a0 > 0.0) || !(a1 > a0) || n_points < 2 || !isfinite(a1))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "amplitude range %g:%g:%zu: needs 0 < A0 < A1 and N >= 2", a0, a1,
                           n_points);
    out->a_stable = out->f_stable = out->a_unstable = out->f_unstable = NAN;
    shimmy_status st = SHIMMY_OK;
    double step = (a1 - a0) / (double)(n_points - 1);
    for (size_t i = 0; i < n_points && st == SHIMMY_OK; i++) {
        double a = a0 + step * (double)i;
        st = model_sim_linearised(plant, nl, v_mps, a, &damping[i], &freq_hz[i], err, errlen);
        if (st != SHIMMY_OK || i == 0)
            continue;
        int up = damping[i - 1] < 0.0 && damping[i] >= 0.0;   /* unstable -> stable */
        int down = damping[i - 1] >= 0.0 && damping[i] < 0.0; /* stable -> unstable */
        if (up && isnan(out->a_stable))
            st = crossing(plant, nl, v_mps, a - step, a, damping[i - 1], &out->a_stable,
                          &out->f_stable, err, errlen);
        else if (down && isnan(out->a_unstable))
            st = crossing(plant, nl, v_mps, a - step, a, damping[i - 1], &out->a_unstable,
                          &out->f_unstable, err, errlen);
    }
    return st;
}
