/*
 * tyre_energy.c - energy per cycle by the phasor method and the W = 0 circle,
 * the same generic way for every tyre model (DESIGN.md section 2; thesis
 * section 2.3 and 4.4, eq. 2.15-2.25).
 */
#include <math.h>

#include "model/tyre.h"

/* The speed used to turn a wavelength into w = 2 pi V / lambda. The models
 * that depend on s/V only give the same W at any V; the others were bound
 * with their V (model_tyre_bind checks), which is used here. */
static double speed_of(const model_tyre *t)
{
    return isfinite(t->v) && t->v > 0 ? t->v : 1.0;
}

double model_tyre_energy(const model_tyre *t, double lambda, double eta, double xi)
{
    const double v = speed_of(t), w = 2.0 * M_PI * v / lambda; /* eq. 2.23 */
    const double complex jw = I * w;
    const double complex y = eta * cexp(I * xi), psi = 1.0; /* phasors, eq. 2.15 */
    double complex h[4];
    model_tyre_transfer(t, jw / v, h);
    /* slips of section 4.1 as phasors: alpha = psi - (dy_c/dt)/V (4.8),
     * phi = -(dpsi/dt)/V (4.4) */
    const double complex alpha = psi - jw * y / v, phi = -jw * psi / v;
    const double complex f = h[0] * alpha + h[2] * phi; /* F_y / (a_m C_fa) */
    const double complex m = h[1] * alpha + h[3] * phi; /* M_z / (a_m C_fa) */
    /* eq. 2.16 over one period: int_0^T Im(X e^{jwt}) Im(U e^{jwt}) dt
     * = (pi/w) Re{X conj U} */
    return M_PI / w * creal(f * conj(jw * y) + m * conj(jw * psi));
}

void model_tyre_circle_at(const model_tyre *t, double lambda, model_tyre_circle *c)
{
    /* W / (pi a_m^2 C_fa) = Im{f1 |Y|^2 + f0 conj Y + m1 Y + m0} with
     * F = f0 + f1 Y, M = m0 + m1 Y (Psi = 1): a quadratic in (x_p, y_p) with
     * equal x^2 and y^2 coefficients Im f1 = -k Re h0. */
    const double k = 2.0 * M_PI / lambda;
    double complex h[4];
    model_tyre_transfer(t, I * k, h);
    const double complex f0 = h[0] - I * k * h[2], f1 = -I * k * h[0];
    const double complex m0 = h[1] - I * k * h[3], m1 = -I * k * h[1];
    c->q2 = cimag(f1);
    c->qx = cimag(f0) + cimag(m1);
    c->qy = creal(m1) - creal(f0);
    c->q0 = cimag(m0);

    const double lin = fabs(c->qx) + fabs(c->qy);
    if (fabs(c->q2) * (t->a + t->sigma) <= t->line_rtol * lin && lin > 0) {
        /* W = pi (qx x + qy y + q0): a line; foot point nearest the origin */
        const double n2 = c->qx * c->qx + c->qy * c->qy;
        c->kind = MODEL_TYRE_LINE;
        c->xc = -c->q0 * c->qx / n2;
        c->yc = -c->q0 * c->qy / n2;
        c->r = INFINITY;
        c->inside_is_unstable = c->q0 <= 0; /* W(origin) = pi q0 */
        return;
    }
    if (c->q2 == 0.0) { /* W constant over the plane */
        c->kind = MODEL_TYRE_EMPTY;
        c->xc = c->yc = c->r = NAN;
        c->inside_is_unstable = c->q0 < 0;
        return;
    }
    c->xc = -c->qx / (2.0 * c->q2);
    c->yc = -c->qy / (2.0 * c->q2);
    const double r2 = c->xc * c->xc + c->yc * c->yc - c->q0 / c->q2;
    c->inside_is_unstable = c->q2 < 0;
    if (r2 < 0) {
        c->kind = MODEL_TYRE_EMPTY;
        c->r = NAN;
        return;
    }
    c->kind = MODEL_TYRE_CIRCLE;
    c->r = sqrt(r2);
}
