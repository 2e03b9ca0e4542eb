/*
 * sosfilt.c - causal filtering of one signal by an SOS cascade (direct form
 * II transposed, the arithmetic of SciPy's sosfilt) and the steady-state
 * initial conditions of scipy.signal.sosfilt_zi.
 */
#include <string.h>

#include "dsp/dsp.h"
#include "dsp/dsp_internal.h"

void dsp_sosfilt_zi(const double *sos, size_t nsec, double *zi)
{
    double scale = 1.0;
    for (size_t s = 0; s < nsec; s++) {
        const double *c = sos + 6 * s;
        /* lfilter_zi: solve (I - companion(a)^T) zi = b[1:] - a[1:] b0, i.e.
         * [[1 + a1, -1], [a2, 1]] zi = B, a 2x2 system in closed form. */
        double b0 = c[0], b1 = c[1], b2 = c[2], a1 = c[4], a2 = c[5];
        double B0 = b1 - a1 * b0, B1 = b2 - a2 * b0;
        double z0 = (B0 + B1) / (1 + a1 + a2);
        double z1 = B1 - a2 * z0;
        zi[2 * s] = scale * z0;
        zi[2 * s + 1] = scale * z1;
        /* H(1) of this section: the steady state the next one sees. */
        scale *= (b0 + b1 + b2) / (c[3] + a1 + a2);
    }
}

shimmy_status dsp_sos_check_zi(const double *sos, size_t nsec, char *err, size_t errlen)
{
    for (size_t s = 0; s < nsec; s++) {
        const double *c = sos + 6 * s;
        if (1 + c[4] + c[5] == 0)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "SOS filter: section %zu has a pole at z = 1, so no steady "
                               "state (initial conditions) exists",
                               s);
    }
    return SHIMMY_OK;
}

shimmy_status dsp_sosfilt(const double *sos, size_t nsec, const double *x, size_t n,
                          double *zi, double *y, char *err, size_t errlen)
{
    shimmy_status st = dsp_sos_check(sos, nsec, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    if (n > 0 && (x == NULL || y == NULL))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "sosfilt: no input or output array");
    for (size_t s = 0; s < nsec; s++) {
        double z0 = zi != NULL ? zi[2 * s] : 0.0, z1 = zi != NULL ? zi[2 * s + 1] : 0.0;
        const double *c = sos + 6 * s;
        const double b0 = c[0], b1 = c[1], b2 = c[2], a1 = c[4], a2 = c[5];
        /* Section by section over the whole signal: the same operations, in
         * the same order per sample, as SciPy's sample-major loop. */
        const double *in = s == 0 ? x : y;
        for (size_t i = 0; i < n; i++) {
            double xi = in[i];
            double yi = b0 * xi + z0;
            z0 = b1 * xi - a1 * yi + z1;
            z1 = b2 * xi - a2 * yi;
            y[i] = yi;
        }
        if (zi != NULL) {
            zi[2 * s] = z0;
            zi[2 * s + 1] = z1;
        }
    }
    return SHIMMY_OK;
}
