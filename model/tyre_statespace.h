/*
 * tyre_statespace.h - the linear tyre models as first-order state spaces, for
 * the gear models (eigenvalues, simulation).
 *
 * A model is written in the path domain (distance travelled s_p = V t), so
 * that one realisation serves every speed:
 *   dx/ds_p = A x + B (alpha, phi)^T,
 *   (F_y, M_z)^T / C_f,alpha = C x + D (alpha, phi)^T,
 * alpha = psi - (dy_c/dt)/V (side slip), phi = -(dpsi/dt)/V (turn slip), the
 * conventions of the transfer functions (thesis section 4.1). In time:
 * dx/dt = V A x + V B (alpha, phi)^T. The transfer functions at path
 * frequency q = s/V are then C (qI - A)^-1 B + D.
 *
 * Realisations:
 *  - straight tangent (eq. 2.1, 4.9-4.12): exact, one state (alpha').
 *  - the other rational models: a multi-point rational fit of the four
 *    transfer functions with one common denominator of the model's order
 *    (model_tyre_ss_order), realised in observer form per output (2 n states):
 *    exact to rounding for the rational models (the fit reproduces them at
 *    the fitting points and between), see model_tyre_ss_error.
 *  - Von Schlippe and Segel's exact string contain the delay exp(-2 a q):
 *    the same fit with a chosen order is a multi-point (least-squares) rational
 *    approximation over the fitted band of wavelengths; its error against the
 *    exact transfer functions is returned by model_tyre_ss_error.
 * The only link to the tyre transfer functions is tyre_statespace.c.
 */
#ifndef SHIMMY_MODEL_TYRE_STATESPACE_H
#define SHIMMY_MODEL_TYRE_STATESPACE_H

#include <complex.h>
#include <stddef.h>

#include "common/common.h"

#define MODEL_TYRE_SS_MAX 16

typedef struct model_tyre_ss {
    int model;          /* tyre-model id (the transfer-function table's) */
    size_t n;           /* states, 1..MODEL_TYRE_SS_MAX */
    double A[MODEL_TYRE_SS_MAX * MODEL_TYRE_SS_MAX]; /* 1/m, row-major n x n */
    double B[MODEL_TYRE_SS_MAX * 2];                 /* n x 2: 1/m (alpha), 1/m^2... */
    double C[2 * MODEL_TYRE_SS_MAX];                 /* 2 x n */
    double D[4];                                     /* 2 x 2 */
    double a, sigma, t_p; /* m, as bound (Segel: the string's t_p) */
} model_tyre_ss;

/* Tyre-model id of a name ("straight_tangent", "von_schlippe", ...), -1 if
 * unknown; and the name of an id (static, NULL when out of range). */
int model_tyre_ss_find(const char *name);
const char *model_tyre_ss_name(int model);
/* Number of tyre models. */
int model_tyre_ss_count(void);

/* Parameters of the realisation of the non-exact models. */
typedef struct model_tyre_ss_params {
    int order;            /* common denominator order; 0 = the model's
                             (model_tyre_ss_order) */
    double lambda_min;    /* shortest fitted wavelength, in units of a
                             (default 4: path frequency up to 2 pi / 4a) */
    size_t n_points;      /* fitting points (default 200) */
} model_tyre_ss_params;
void model_tyre_ss_params_init(model_tyre_ss_params *p);

/* The model's own order for the fit (straight tangent 1, ...); for Von
 * Schlippe and Segel the default approximation order (4). */
int model_tyre_ss_order(int model);

/*
 * Builds the realisation of `model` with half contact length a, relaxation
 * length sigma, pneumatic trail t_p (m). SHIMMY_ERR_INVALID for bad
 * parameters (message from the tyre model), SHIMMY_ERR_NUMERIC when the fit
 * fails or gives an unstable pole.
 */
shimmy_status model_tyre_ss_build(int model, double a, double sigma, double t_p,
                                  const model_tyre_ss_params *par, model_tyre_ss *out,
                                  char *err, size_t errlen);

/* The realisation's transfer functions at path frequency q (1/m), in the
 * order of the transfer-function API: h[0] = H_Fy,alpha, h[1] = H_Mz,alpha,
 * h[2] = H_Fy,phi, h[3] = H_Mz,phi, all / C_f,alpha. */
void model_tyre_ss_transfer(const model_tyre_ss *t, double complex q, double complex h[4]);

/* The exact model's transfer functions (the same order). */
void model_tyre_ss_exact(const model_tyre_ss *t, double complex q, double complex h[4]);

/* Largest relative error max_k |h_ss - h_exact| / max(|h_exact|, scale_k)
 * over n wavelengths log-spaced in [lambda_min, lambda_max] (m), with the
 * scales 1, a, a, a^2 of the four functions. */
double model_tyre_ss_error(const model_tyre_ss *t, double lambda_min, double lambda_max,
                           size_t n);

/*
 * Energy per cycle W / (a_m^2 C_f,alpha) (m) of the exact model at
 * wavelength lambda (m), amplitude ratio eta (m) and phase lead xi (rad) of
 * y_c over psi (eq. 2.15-2.16, phasor form), and its W = 0 circle: centre
 * (xc, yc) and radius r (m), *inside_unstable = 1 when W > 0 inside.
 * Returns -1 when the W = 0 set is not a circle.
 */
double model_tyre_ss_energy(const model_tyre_ss *t, double lambda, double eta, double xi);
int model_tyre_ss_circle(const model_tyre_ss *t, double lambda, double *xc, double *yc,
                         double *r, int *inside_unstable);

#endif
