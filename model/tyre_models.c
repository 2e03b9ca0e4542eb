/*
 * tyre_models.c - the table of linear tyre models (thesis chapter 4): for each
 * model its name, parameters, a binder that validates and resolves them, and
 * the evaluation of its four transfer functions H_Fy,alpha, H_Mz,alpha,
 * H_Fy,phi, H_Mz,phi at the path frequency q = s/V, normalised by C_f,alpha
 * (model/tyre.h). Everything else (energy, circles, Bode) is generic.
 *
 * Numerics: the string-based models contain the delay e^{-2aq} (eq. 4.24) in
 * combinations like (1 - e^{-2aq}) / q^2 that cancel catastrophically as
 * q -> 0. They are written here, by exact algebra on the thesis's formulas,
 * with the functions phi_k(z) = (e^z - sum_{j<k} z^j/j!) / z^k (phi_k(0) =
 * 1/k!), which are evaluated without cancellation. The literal thesis
 * formulas are kept in the tests as the oracle for that algebra.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "model/tyre.h"

/* ------------------------------------------------------------ helpers -- */

/* phi_0..phi_5 of z (see above): series for |z| <= 4 (terms until they are
 * below 1e-17 of the sum), forward recurrence from e^z beyond (where it is
 * well conditioned because |z| > k). */
#define PHI_N 6
static void phi_functions(double complex z, double complex phi[PHI_N])
{
    static const double inv_fact[PHI_N] = {1.0, 1.0, 0.5, 1.0 / 6, 1.0 / 24, 1.0 / 120};
    if (cabs(z) <= 4.0) {
        for (int k = 0; k < PHI_N; k++) {
            double complex sum = 0.0, term = inv_fact[k]; /* z^j / (j+k)! */
            for (int j = 0; j < 200; j++) {
                sum += term;
                if (cabs(term) <= 1e-17 * cabs(sum))
                    break;
                term *= z / (double)(j + k + 1);
            }
            phi[k] = sum;
        }
        return;
    }
    phi[0] = cexp(z);
    for (int k = 1; k < PHI_N; k++)
        phi[k] = (phi[k - 1] - inv_fact[k - 1]) / z;
}

static double complex poly_eval(const double *c, int deg, double complex x)
{
    double complex s = 0.0;
    for (int k = deg; k >= 0; k--)
        s = s * x + c[k];
    return s;
}

static int is_nan(double x) { return isnan(x); }

static shimmy_status need_positive(const char *what, double x, const char *unit,
                                   char *err, size_t errlen)
{
    if (!(isfinite(x) && x > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s = %g %s: must be > 0",
                           what, x, unit);
    return SHIMMY_OK;
}

static shimmy_status need_nonneg(const char *what, double x, const char *unit,
                                 char *err, size_t errlen)
{
    if (!(isfinite(x) && x >= 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s = %g %s: must be >= 0",
                           what, x, unit);
    return SHIMMY_OK;
}

/* ---------------------------------------------- straight tangent 4.9-12 -- */

static void eval_straight_tangent(const model_tyre *t, double complex q, double complex h[4])
{
    double complex d = t->sigma * q + 1.0;
    h[0] = 1.0 / d;
    h[1] = -t->t_p / d;
    h[2] = t->a / d;
    h[3] = -t->t_p * t->a / d;
}

/* ------------------------------------------------- Segel 4.19-4.23 ------ */
/*
 * With z = -2aq, phi_k = phi_k(z), d = sigma q + 1, c_c = C_fa / (2 (sigma+a)^2)
 * (eq. 4.23), the thesis's 4.19-4.22 are exactly
 *   H_Fa = c_c [2 s (s+a) + 2 a s phi1 + 4 a^2 phi2] / d
 *   P    = 2 a s (s+a) phi1 + 4 a^3 (phi2 - 2 phi3)
 *   H_Ma = -c_c P / d,   H_Fp = c_c P / d  (= -H_Ma)
 *   R    = 4 a^2 s (s+a) phi2 + 8 a^4 (phi3 - 2 phi4)
 *   H_Mp = c_c q [(s+a) R - 8 a^3 s (s+a) phi3 - 16 a^5 (phi4 - 2 phi5)] / d
 * (s = sigma). At q = 0: C_fa, -2 c_c a (s(s+a) + a^2/3) = C_ma (eq. 4.23),
 * -C_ma, 0.
 */
static double segel_tp(double a, double s)
{
    return a * (s * (s + a) + a * a / 3.0) / ((s + a) * (s + a));
}

static void eval_segel(const model_tyre *t, double complex q, double complex h[4])
{
    const double a = t->a, s = t->sigma, cc = 1.0 / (2.0 * (s + a) * (s + a));
    double complex phi[PHI_N];
    phi_functions(-2.0 * a * q, phi);
    double complex d = s * q + 1.0;
    double complex p = 2 * a * s * (s + a) * phi[1] + 4 * a * a * a * (phi[2] - 2 * phi[3]);
    double complex r = 4 * a * a * s * (s + a) * phi[2] + 8 * pow(a, 4) * (phi[3] - 2 * phi[4]);
    h[0] = cc * (2 * s * (s + a) + 2 * a * s * phi[1] + 4 * a * a * phi[2]) / d;
    h[1] = -cc * p / d;
    h[2] = cc * p / d;
    h[3] = cc * q * ((s + a) * r - 8 * a * a * a * s * (s + a) * phi[3] -
                     16 * pow(a, 5) * (phi[4] - 2 * phi[5])) / d;
}

/* ------------------------ Von Schlippe family: 4.27-4.30, 4.49-4.52, 4.54-57 -- */
/*
 * The leading contact point follows eq. 4.18 and the aft point its delayed
 * copy y2 = G y1, G = e^{-x}, x = 2aq (eq. 4.24), or a Pade approximant of
 * it (eq. 4.46). With g0 = G and g_k = (g_{k-1} - 1/(k-1)!) / (-x) (so
 * g_k = phi_k(-x) for the exact delay), eq. 4.25-4.26 give exactly
 *   H_Fa / C_fa = (s + a g1) / ((s+a) d)
 *   H_Ma / C_fa = -t_p g1 / d
 *   H_Fp / C_fa = a ((s+a) g1 - 2a g2) / ((s+a) d)
 *   H_Mp / C_fa = 2 a t_p q ((s+a) g2 - 2a g3) / d  [+ t_p eps / (d P(x)), Rogers]
 * (d = sigma q + 1). For a Pade filter G = P(-x)/P(x) the g_k are
 * polynomials N_k(x) / P(x); N_k follows from P exactly (pade_g).
 * model_tyre.c for Kluiters/Rogers: P in c[0..n]; Rogers' epsilon in
 * c[PADE_STRIDE].
 */
#define PADE_STRIDE (MODEL_TYRE_MAX_ORDER + 1)

static void pade_coefficients(int n, double *p)
{
    p[0] = 1.0; /* eq. 4.47 */
    for (int k = 1; k <= n; k++)
        p[k] = (double)(n - k + 1) / ((double)(2 * n - k + 1) * k) * p[k - 1];
}

/* g0..g3 of the Pade approximant with coefficients p[0..n] at x. */
static void pade_g(const double *p, int n, double complex x, double complex g[4])
{
    static const double inv_fact[3] = {1.0, 1.0, 0.5};
    double num[MODEL_TYRE_MAX_ORDER + 1], next[MODEL_TYRE_MAX_ORDER + 1];
    for (int k = 0; k <= n; k++) /* N_0(x) = P(-x) */
        num[k] = (k % 2 ? -p[k] : p[k]);
    int deg = n;
    double complex den = poly_eval(p, n, x);
    g[0] = poly_eval(num, deg, x) / den;
    for (int k = 1; k <= 3; k++) {
        /* N_k = (N_{k-1} - P/(k-1)!) / (-x); the constant term vanishes
         * because the approximant matches e^{-x} to order 2n >= 2. */
        int top = deg > n ? deg : n;
        for (int j = 0; j <= top; j++) {
            double nj = j <= deg ? num[j] : 0.0;
            double pj = j <= n ? p[j] : 0.0;
            next[j] = nj - pj * inv_fact[k - 1];
        }
        for (int j = 1; j <= top; j++)
            num[j - 1] = -next[j];
        deg = top - 1;
        g[k] = poly_eval(num, deg, x) / den;
    }
}

static void family_eval(const model_tyre *t, const double complex g[4], double complex q,
                        double complex den_pade, double eps, double complex h[4])
{
    const double a = t->a, s = t->sigma;
    double complex d = s * q + 1.0;
    h[0] = (s + a * g[1]) / ((s + a) * d);
    h[1] = -t->t_p * g[1] / d;
    h[2] = a * ((s + a) * g[1] - 2 * a * g[2]) / ((s + a) * d);
    h[3] = 2 * a * t->t_p * q * ((s + a) * g[2] - 2 * a * g[3]) / d;
    if (eps != 0.0)
        h[3] += t->t_p * eps / (d * den_pade);
}

static void eval_von_schlippe(const model_tyre *t, double complex q, double complex h[4])
{
    double complex phi[PHI_N], g[4];
    phi_functions(-2.0 * t->a * q, phi);
    for (int k = 0; k < 4; k++)
        g[k] = phi[k];
    family_eval(t, g, q, 1.0, 0.0, h);
}

/* Kluiters (any n) and Rogers (n = 1, eq. 4.58, with epsilon in c[PADE_STRIDE]). */
static void eval_pade(const model_tyre *t, double complex q, double complex h[4])
{
    double complex x = 2.0 * t->a * q, g[4];
    pade_g(t->c, t->n, x, g);
    double eps = t->model == MODEL_TYRE_ROGERS ? t->c[PADE_STRIDE] : 0.0;
    family_eval(t, g, q, poly_eval(t->c, t->n, x), eps, h);
}

/* ------------------------------------------------- Smiley 4.34-4.39 ----- */
/*
 * Taylor expansion of order n of the contact line (eq. 4.32-4.34):
 * D(q) = 1 + sum_i d_i q^i, d_i = (i sigma + a) a^{i-1} / i! (d_1 = sigma+a),
 * D1 = sum_i d_i q^{i-1}, D2 = sum_{i>=2} d_i q^{i-2}. With eq. 4.35 and
 * c_v = C_fa/(sigma+a), c_beta = -C_ma:
 *   H_Fa = C_fa D1 / (d_1 D), H_Ma = C_ma / D, H_Fp = C_fa D2 / (d_1 D),
 *   H_Mp = -C_ma q D2 / D;  n = 3 is eq. 4.36-4.39. c[0..n-1] = d_1..d_n.
 */
static void eval_smiley(const model_tyre *t, double complex q, double complex h[4])
{
    const double *d = t->c;
    int n = t->n;
    double complex d1 = 0.0, d2 = 0.0;
    for (int i = n; i >= 1; i--) /* D1 = sum d_i q^{i-1} (Horner) */
        d1 = d1 * q + d[i - 1];
    for (int i = n; i >= 2; i--)
        d2 = d2 * q + d[i - 1];
    double complex dd = 1.0 + q * d1;
    h[0] = d1 / (d[0] * dd);
    h[1] = -t->t_p / dd;
    h[2] = d2 / (d[0] * dd);
    h[3] = t->t_p * q * d2 / dd;
}

/* ---------------------------------------------- parabolic 4.42-4.45 ----- */

static void eval_parabolic(const model_tyre *t, double complex q, double complex h[4])
{
    const double a = t->a, s = t->sigma, k = t->c[0]; /* K = (a/(s+a))^2 (s + 2a/3) */
    double complex d = s * q + 1.0;
    h[0] = (1.0 - k * q) / d;
    h[1] = -t->t_p * (1.0 - a * q) / d;
    h[2] = (a - k * (s + a) * q - k) / d;
    h[3] = t->t_p * a * (s + a) * q / d;
}

/* ------------------------------------------------ Keldysh 4.64-4.67 ----- */
/* c[0] = p_alpha (1/m^2), c[1] = p_beta (1/m), c[2] = c_v/C_fa (1/m),
 * c[3] = c_beta/C_fa (m), c[4] = k_v V / C_fa, c[5] = k_beta V / C_fa (m^2),
 * so that c_v + k_v s = C_fa (c[2] + c[4] q). */
static void eval_keldysh(const model_tyre *t, double complex q, double complex h[4])
{
    const double *c = t->c;
    double complex den = q * q + c[1] * q + c[0];
    double complex fv = c[2] + c[4] * q, mb = c[3] + c[5] * q;
    h[0] = fv * (q + c[1]) / den;
    h[1] = -mb * c[0] / den;
    h[2] = fv / den;
    h[3] = mb * q / den;
}

/* ----------------------------------- Moreland 4.73-4.76, modified 4.78 -- */
/* c[0] = c_v / C_fa (1/m), c[1] = tau V (m), c[2] = k_v V / C_fa: eq. 4.73
 * with s = qV divided by C_fa. */
static void eval_moreland(const model_tyre *t, double complex q, double complex h[4])
{
    const double cv = t->c[0], tv = t->c[1], kv = t->c[2];
    double complex num = kv * tv * q * q + (kv + cv * tv) * q + cv;
    double complex den = tv * q * q + (kv + 1.0) * q + cv;
    h[0] = num / den;
    h[1] = t->model == MODEL_TYRE_MODIFIED_MORELAND ? -t->t_p * num / den /* 4.78 */
                                                     : -t->t_p * (kv * q + cv) / den;
    h[2] = 0.0; /* 4.75, 4.76 */
    h[3] = 0.0;
}

/* --------------------------------------------------------- binders ------ */

static shimmy_status bind_none(model_tyre *t, const model_tyre_params *p, char *err,
                               size_t errlen)
{
    (void)t, (void)p, (void)err, (void)errlen;
    return SHIMMY_OK;
}

static shimmy_status bind_segel(model_tyre *t, const model_tyre_params *p, char *err,
                                size_t errlen)
{
    (void)err, (void)errlen;
    double tp = segel_tp(t->a, t->sigma);
    if (fabs(tp - p->t_p) > 1e-12 * (t->a + t->sigma)) {
        if (t->a > 0)
            snprintf(t->note, sizeof t->note,
                     "segel: t_p = %.4ga from the string (eq. 4.23) replaces the given "
                     "%.4ga", tp / t->a, p->t_p / t->a);
        else
            snprintf(t->note, sizeof t->note,
                     "segel: t_p = %.4g m from the string (eq. 4.23) replaces the given "
                     "%.4g m", tp, p->t_p);
    }
    t->t_p = tp;
    return SHIMMY_OK;
}

static shimmy_status bind_order(int n, const char *what, char *err, size_t errlen)
{
    if (n < 1 || n > MODEL_TYRE_MAX_ORDER)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s = %d: the order must be 1..%d", what, n, MODEL_TYRE_MAX_ORDER);
    return SHIMMY_OK;
}

static shimmy_status bind_smiley(model_tyre *t, const model_tyre_params *p, char *err,
                                 size_t errlen)
{
    shimmy_status st = bind_order(p->smiley_n, "smiley n", err, errlen);
    if (st)
        return st;
    t->n = p->smiley_n;
    double apow = 1.0, fact = 1.0; /* a^{i-1}, i! */
    for (int i = 1; i <= t->n; i++) {
        fact *= i;
        t->c[i - 1] = (i * t->sigma + t->a) * apow / fact;
        apow *= t->a;
    }
    return SHIMMY_OK;
}

static shimmy_status bind_parabolic(model_tyre *t, const model_tyre_params *p, char *err,
                                    size_t errlen)
{
    (void)p, (void)err, (void)errlen;
    double r = t->a / (t->sigma + t->a);
    t->c[0] = r * r * (t->sigma + 2.0 * t->a / 3.0);
    return SHIMMY_OK;
}

static shimmy_status bind_kluiters(model_tyre *t, const model_tyre_params *p, char *err,
                                   size_t errlen)
{
    shimmy_status st = bind_order(p->kluiters_n, "kluiters n", err, errlen);
    if (st)
        return st;
    t->n = p->kluiters_n;
    pade_coefficients(t->n, t->c);
    return SHIMMY_OK;
}

static shimmy_status bind_rogers(model_tyre *t, const model_tyre_params *p, char *err,
                                 size_t errlen)
{
    if (!isfinite(p->rogers_eps))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "rogers epsilon = %g m: must be finite", p->rogers_eps);
    t->n = 1; /* eq. 4.58: first-order Pade */
    pade_coefficients(1, t->c);
    t->c[PADE_STRIDE] = p->rogers_eps;
    return SHIMMY_OK;
}

/* An absolute override x (unit) given: needs C_fa to be normalised. */
static shimmy_status need_cfa(const char *what, const model_tyre_params *p, char *err,
                              size_t errlen)
{
    if (!(isfinite(p->cfa) && p->cfa > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s is given in absolute units: the cornering stiffness "
                           "C_f,alpha (cfa, N/rad) must be given too", what);
    return SHIMMY_OK;
}

static shimmy_status need_v(const char *what, const model_tyre_params *p, char *err,
                            size_t errlen)
{
    if (!(isfinite(p->v) && p->v > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s makes the model speed dependent: the forward speed V "
                           "(m/s, > 0) must be given", what);
    return SHIMMY_OK;
}

static shimmy_status bind_keldysh(model_tyre *t, const model_tyre_params *p, char *err,
                                  size_t errlen)
{
    const double a = t->a, s = t->sigma;
    shimmy_status st;
    int need_a = is_nan(p->keldysh_p_alpha) || is_nan(p->keldysh_p_beta);
    if (need_a && !(a > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "keldysh: a = %g m: the equivalence eq. 4.68 needs a > 0", a);
    /* eq. 4.68 defaults, normalised by C_fa */
    double pa = 1.0 / (a * s), pb = (a + s) / (a * s), cv = 1.0 / (a + s), cb = t->t_p;
    double kv = 0.0, kb = 0.0;
    if (!is_nan(p->keldysh_p_alpha)) {
        if ((st = need_positive("keldysh p_alpha", p->keldysh_p_alpha, "1/m^2", err, errlen)))
            return st;
        pa = p->keldysh_p_alpha;
    }
    if (!is_nan(p->keldysh_p_beta)) {
        if ((st = need_positive("keldysh p_beta", p->keldysh_p_beta, "1/m", err, errlen)))
            return st;
        pb = p->keldysh_p_beta;
    }
    if (!is_nan(p->keldysh_c_v)) {
        if ((st = need_positive("keldysh c_v", p->keldysh_c_v, "N/m", err, errlen)) ||
            (st = need_cfa("keldysh c_v", p, err, errlen)))
            return st;
        cv = p->keldysh_c_v / p->cfa;
    }
    if (!is_nan(p->keldysh_c_beta)) {
        if ((st = need_nonneg("keldysh c_beta", p->keldysh_c_beta, "N m/rad", err, errlen)) ||
            (st = need_cfa("keldysh c_beta", p, err, errlen)))
            return st;
        cb = p->keldysh_c_beta / p->cfa;
    }
    if (!is_nan(p->keldysh_k_v) && p->keldysh_k_v != 0.0) {
        if ((st = need_nonneg("keldysh k_v", p->keldysh_k_v, "N s/m", err, errlen)) ||
            (st = need_cfa("keldysh k_v", p, err, errlen)) ||
            (st = need_v("keldysh k_v", p, err, errlen)))
            return st;
        kv = p->keldysh_k_v * p->v / p->cfa;
    }
    if (!is_nan(p->keldysh_k_beta) && p->keldysh_k_beta != 0.0) {
        if ((st = need_nonneg("keldysh k_beta", p->keldysh_k_beta, "N m s/rad", err, errlen)) ||
            (st = need_cfa("keldysh k_beta", p, err, errlen)) ||
            (st = need_v("keldysh k_beta", p, err, errlen)))
            return st;
        kb = p->keldysh_k_beta * p->v / p->cfa;
    }
    t->c[0] = pa, t->c[1] = pb, t->c[2] = cv, t->c[3] = cb, t->c[4] = kv, t->c[5] = kb;
    return SHIMMY_OK;
}

static shimmy_status bind_moreland(model_tyre *t, const model_tyre_params *p, char *err,
                                   size_t errlen)
{
    const double a = t->a, s = t->sigma;
    shimmy_status st;
    int tau_default = is_nan(p->moreland_tau);
    double tv, cv, kv = 0.0;
    if (tau_default) {
        tv = a * s / (a + s); /* eq. 4.81 times V */
    } else {
        if ((st = need_nonneg("moreland tau", p->moreland_tau, "s", err, errlen)))
            return st;
        if (p->moreland_tau == 0.0)
            tv = 0.0;
        else if ((st = need_v("moreland tau", p, err, errlen)))
            return st;
        else
            tv = p->moreland_tau * p->v;
    }
    if (!is_nan(p->moreland_c_v)) {
        if ((st = need_positive("moreland c_v", p->moreland_c_v, "N/m", err, errlen)) ||
            (st = need_cfa("moreland c_v", p, err, errlen)))
            return st;
        cv = p->moreland_c_v / p->cfa;
    } else {
        cv = tau_default ? 1.0 / (a + s) /* eq. 4.68 */ : 1.0 / s /* eq. 4.82 */;
    }
    if (!is_nan(p->moreland_k_v) && p->moreland_k_v != 0.0) {
        if ((st = need_nonneg("moreland k_v", p->moreland_k_v, "N s/m", err, errlen)) ||
            (st = need_cfa("moreland k_v", p, err, errlen)) ||
            (st = need_v("moreland k_v", p, err, errlen)))
            return st;
        kv = p->moreland_k_v * p->v / p->cfa;
    }
    t->c[0] = cv, t->c[1] = tv, t->c[2] = kv;
    return SHIMMY_OK;
}

/* ------------------------------------------------------------ table ----- */

typedef struct tyre_model_def {
    const char *name;
    const char *title;
    const char *params;
    shimmy_status (*bind)(model_tyre *t, const model_tyre_params *p, char *err, size_t errlen);
    void (*eval)(const model_tyre *t, double complex q, double complex h[4]);
} tyre_model_def;

static const tyre_model_def models[MODEL_TYRE_N_MODELS] = {
    [MODEL_TYRE_STRAIGHT_TANGENT] = {"straight_tangent", "straight tangent (eq. 4.9-4.12)",
                                     "a sigma t_p", bind_none, eval_straight_tangent},
    [MODEL_TYRE_SEGEL] = {"segel", "Segel, exact stretched string (eq. 4.19-4.23)",
                          "a sigma (t_p from the string, eq. 4.23)", bind_segel, eval_segel},
    [MODEL_TYRE_VON_SCHLIPPE] = {"von_schlippe", "Von Schlippe (eq. 4.27-4.30)",
                                 "a sigma t_p", bind_none, eval_von_schlippe},
    [MODEL_TYRE_SMILEY] = {"smiley", "Smiley, Taylor order n (eq. 4.34-4.39)",
                           "a sigma t_p n (3)", bind_smiley, eval_smiley},
    [MODEL_TYRE_PARABOLIC] = {"parabolic", "Pacejka parabolic (eq. 4.42-4.45)",
                              "a sigma t_p", bind_parabolic, eval_parabolic},
    [MODEL_TYRE_KLUITERS] = {"kluiters", "Kluiters, Pade order n (eq. 4.46-4.52)",
                             "a sigma t_p n (2)", bind_kluiters, eval_pade},
    [MODEL_TYRE_ROGERS] = {"rogers", "Rogers (eq. 4.54-4.57)", "a sigma t_p epsilon (0)",
                           bind_rogers, eval_pade},
    [MODEL_TYRE_KELDYSH] = {"keldysh", "Keldysh (eq. 4.64-4.67)",
                            "p_alpha p_beta c_v c_beta (eq. 4.68) k_v k_beta (0)",
                            bind_keldysh, eval_keldysh},
    [MODEL_TYRE_MORELAND] = {"moreland", "Moreland (eq. 4.72-4.76)",
                             "sigma t_p tau (eq. 4.81) c_v k_v (0)", bind_moreland,
                             eval_moreland},
    [MODEL_TYRE_MODIFIED_MORELAND] = {"modified_moreland",
                                      "modified Moreland (eq. 4.77-4.78)",
                                      "sigma t_p tau (eq. 4.81) c_v k_v (0)", bind_moreland,
                                      eval_moreland},
};

static const tyre_model_def *def_of(model_tyre_model id)
{
    return (unsigned)id < MODEL_TYRE_N_MODELS ? &models[id] : NULL;
}

const char *model_tyre_model_name(model_tyre_model id)
{
    const tyre_model_def *d = def_of(id);
    return d ? d->name : NULL;
}

const char *model_tyre_model_title(model_tyre_model id)
{
    const tyre_model_def *d = def_of(id);
    return d ? d->title : NULL;
}

const char *model_tyre_model_params(model_tyre_model id)
{
    const tyre_model_def *d = def_of(id);
    return d ? d->params : NULL;
}

int model_tyre_model_find(const char *name)
{
    if (name == NULL)
        return -1;
    for (int i = 0; i < MODEL_TYRE_N_MODELS; i++)
        if (strcmp(models[i].name, name) == 0)
            return i;
    return -1;
}

void model_tyre_params_init(model_tyre_params *p, double a, double sigma, double t_p)
{
    p->a = a;
    p->sigma = sigma;
    p->t_p = t_p;
    p->cfa = NAN;
    p->v = NAN;
    p->line_rtol = MODEL_TYRE_LINE_RTOL_DEFAULT;
    p->smiley_n = 3;
    p->kluiters_n = 2;
    p->rogers_eps = 0.0;
    p->keldysh_p_alpha = NAN;
    p->keldysh_p_beta = NAN;
    p->keldysh_c_v = NAN;
    p->keldysh_c_beta = NAN;
    p->keldysh_k_v = 0.0;
    p->keldysh_k_beta = 0.0;
    p->moreland_tau = NAN;
    p->moreland_c_v = NAN;
    p->moreland_k_v = 0.0;
}

#define TROW(key, unit, type, field, lo, hi, flags, help)                                 \
    {key, unit, SHIMMY_P_##type, offsetof(model_tyre_params, field), lo, hi, flags, 0, help}
#define T_GT0 SHIMMY_P_LO_OPEN
#define T_NAN SHIMMY_P_NAN_OK

/* One row per user-settable field (defaults: model_tyre_params_init). */
const shimmy_param model_tyre_params_table[] = {
    TROW("a_m", "m", DOUBLE, a, 0, INFINITY, T_GT0 | T_NAN, "half contact length a"),
    TROW("sigma_m", "m", DOUBLE, sigma, 0, INFINITY, T_GT0 | T_NAN, "relaxation length sigma"),
    TROW("t_p_m", "m", DOUBLE, t_p, 0, INFINITY, T_NAN, "pneumatic trail t_p"),
    TROW("cfa", "N/rad", DOUBLE, cfa, 0, INFINITY, T_GT0 | T_NAN,
         "cornering stiffness C_f,alpha"),
    TROW("v", "m/s", DOUBLE, v, 0, INFINITY, T_GT0 | T_NAN, "forward speed"),
    TROW("smiley_n", "", INT, smiley_n, 1, MODEL_TYRE_MAX_ORDER, 0,
         "Smiley Taylor order (eq. 4.34)"),
    TROW("kluiters_n", "", INT, kluiters_n, 1, MODEL_TYRE_MAX_ORDER, 0,
         "Kluiters Pade order (eq. 4.46-4.47)"),
    TROW("rogers_eps", "m", DOUBLE, rogers_eps, -INFINITY, INFINITY, 0,
         "Rogers' turn-slip parameter epsilon (eq. 4.53)"),
    TROW("keldysh_p_alpha", "1/m^2", DOUBLE, keldysh_p_alpha, 0, INFINITY, T_GT0 | T_NAN,
         "Keldysh p_alpha (default eq. 4.68)"),
    TROW("keldysh_p_beta", "1/m", DOUBLE, keldysh_p_beta, 0, INFINITY, T_GT0 | T_NAN,
         "Keldysh p_beta (default eq. 4.68)"),
    TROW("keldysh_c_v", "N/m", DOUBLE, keldysh_c_v, 0, INFINITY, T_GT0 | T_NAN,
         "Keldysh lateral stiffness c_v"),
    TROW("keldysh_c_beta", "N m/rad", DOUBLE, keldysh_c_beta, 0, INFINITY, T_NAN,
         "Keldysh yaw stiffness c_beta"),
    TROW("keldysh_k_v", "N s/m", DOUBLE, keldysh_k_v, 0, INFINITY, 0,
         "Keldysh lateral damping k_v"),
    TROW("keldysh_k_beta", "N m s/rad", DOUBLE, keldysh_k_beta, 0, INFINITY, 0,
         "Keldysh yaw damping k_beta"),
    TROW("moreland_tau", "s", DOUBLE, moreland_tau, 0, INFINITY, T_NAN,
         "Moreland tyre time constant (default eq. 4.81)"),
    TROW("moreland_c_v", "N/m", DOUBLE, moreland_c_v, 0, INFINITY, T_GT0 | T_NAN,
         "Moreland lateral stiffness c_v (default eq. 4.68 or 4.82)"),
    TROW("moreland_k_v", "N s/m", DOUBLE, moreland_k_v, 0, INFINITY, 0,
         "Moreland lateral damping k_v"),
};
const size_t model_tyre_params_table_n =
    sizeof model_tyre_params_table / sizeof model_tyre_params_table[0];

shimmy_status model_tyre_bind(model_tyre *t, model_tyre_model id,
                              const model_tyre_params *p, char *err, size_t errlen)
{
    const tyre_model_def *d = def_of(id);
    if (d == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "tyre model id %d is unknown",
                           (int)id);
    memset(t, 0, sizeof *t);
    t->model = id;
    shimmy_status st;
    if ((st = need_nonneg("a", p->a, "m (half contact length)", err, errlen)) ||
        (st = need_positive("sigma", p->sigma, "m (relaxation length)", err, errlen)) ||
        (st = need_nonneg("t_p", p->t_p, "m (pneumatic trail)", err, errlen)))
        return st;
    if (!is_nan(p->cfa) &&
        (st = need_positive("cfa", p->cfa, "N/rad (cornering stiffness)", err, errlen)))
        return st;
    if (!is_nan(p->v) && (st = need_positive("v", p->v, "m/s (forward speed)", err, errlen)))
        return st;
    if ((st = need_nonneg("line_rtol", p->line_rtol, "", err, errlen)))
        return st;
    t->a = p->a;
    t->sigma = p->sigma;
    t->t_p = p->t_p;
    t->v = p->v;
    t->line_rtol = p->line_rtol;
    return d->bind(t, p, err, errlen);
}

void model_tyre_transfer(const model_tyre *t, double complex q, double complex h[4])
{
    models[t->model].eval(t, q, h);
}
