/*
 * tyre_bode.c - transfer-function data for Bode plots of the tyre models
 * against a/lambda (the curves of thesis figures 4.12-4.14: side slip, turn
 * slip and pure yaw, eq. 4.13).
 */
#include <math.h>

#include "common/numeric.h"
#include "model/tyre.h"

static const char *const bode_names[MODEL_TYRE_BODE_N] = {
    "fy_alpha", "mz_alpha", "fy_phi", "mz_phi", "fy_psi", "mz_psi"};

const char *model_tyre_bode_name(size_t j)
{
    return j < MODEL_TYRE_BODE_N ? bode_names[j] : NULL;
}

shimmy_status model_tyre_bode(const model_tyre *t, const double *a_over_lambda,
                              size_t n, double *mag, double *phase_deg,
                              char *err, size_t errlen)
{
    if (!(t->a > 0) || !(t->t_p > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "Bode data are normalised by a and C_m,alpha = -t_p C_f,alpha: "
                           "need a > 0 and t_p > 0 (a = %g m, t_p = %g m)", t->a, t->t_p);
    for (size_t i = 0; i < n; i++)
        if (!(isfinite(a_over_lambda[i]) && a_over_lambda[i] > 0))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "a/lambda[%zu] = %g: must be > 0", i, a_over_lambda[i]);
    const double cma = -t->t_p; /* C_m,alpha / C_f,alpha */
    for (size_t i = 0; i < n; i++) {
        const double complex q = I * 2.0 * M_PI * a_over_lambda[i] / t->a;
        double complex h[4], r[MODEL_TYRE_BODE_N];
        model_tyre_transfer(t, q, h);
        r[0] = h[0];
        r[1] = h[1] / cma;
        r[2] = h[2] / t->a;
        r[3] = h[3] / (cma * t->a);
        r[4] = h[0] - q * h[2]; /* eq. 4.13 */
        r[5] = (h[1] - q * h[3]) / cma;
        for (size_t j = 0; j < MODEL_TYRE_BODE_N; j++) {
            double m = cabs(r[j]);
            double ph = m > 0 ? carg(r[j]) * SHIMMY_DEG_PER_RAD : 0.0;
            if (i > 0) { /* unwrap along the points */
                double prev = phase_deg[MODEL_TYRE_BODE_N * (i - 1) + j];
                ph -= 360.0 * round((ph - prev) / 360.0);
            }
            mag[MODEL_TYRE_BODE_N * i + j] = m;
            phase_deg[MODEL_TYRE_BODE_N * i + j] = ph;
        }
    }
    return SHIMMY_OK;
}
