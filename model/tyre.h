/*
 * model/tyre.h - linear tyre models of the thesis, chapter 4, and what is
 * computed from them. No recordings, no files.
 *
 * Contents, in this order (add new code to its division):
 *   1. conventions               slip, normalisation, energy, polar plane
 *   2. models and parameters     model_tyre_model, model_tyre_params, model_tyre_bind
 *   3. transfer functions        model_tyre_transfer
 *   4. energy and W = 0 circles  model_tyre_energy, model_tyre_circle_at
 *   5. robustness, assessment    model_tyre_box, model_tyre_robustness, model_tyre_assess
 *   6. Bode data                 model_tyre_bode, model_tyre_bode_name
 * Tyre parameters from the load (section 4.6) and the strut force (eq. 5.1):
 * model/tyre_params.h; a per sample from the strut load: model/tyre_load.h.
 * A new tyre model is a new row of the table in model/tyre_models.c (its
 * enum value here, its transfer function there).
 *
 * Ownership: every struct here is plain (no memory owned, no _release).
 * Functions taking `char *err, size_t errlen` fill err on failure
 * (common/common.h).
 */
#ifndef SHIMMY_MODEL_TYRE_H
#define SHIMMY_MODEL_TYRE_H

#include <complex.h>
#include <stddef.h>

#include "common/common.h"
#include "common/params.h"

/*
 * Linear tyre models of the seed thesis, chapter 4, as data: every model is
 * an entry of one table (name, parameters, a function evaluating its four
 * transfer functions), and every quantity below (energy per cycle, W = 0
 * circle, robustness, Bode data) is computed the same generic way from those
 * transfer functions.
 *
 * Conventions (thesis section 4.1, DESIGN.md section 3):
 *  - side slip alpha = psi - (dy_c/dt)/V (eq. 4.8), turn slip
 *    phi = -(dpsi/dt)/V (eq. 4.4); F_y = H_Fy,alpha alpha + H_Fy,phi phi and
 *    M_z likewise, in the Laplace domain.
 *  - C_f,alpha > 0 is the cornering stiffness, C_m,alpha = -t_p C_f,alpha < 0
 *    the self-aligning stiffness (eq. 4.7).
 *  - Transfer functions are returned NORMALISED by C_f,alpha and evaluated at
 *    the path frequency q = s/V (1/m), since all models but Moreland with a
 *    given tau (and Keldysh with damping) depend on s/V only:
 *      h[0] = H_Fy,alpha / C_f,alpha   (dimensionless)
 *      h[1] = H_Mz,alpha / C_f,alpha   (m)
 *      h[2] = H_Fy,phi   / C_f,alpha   (m)
 *      h[3] = H_Mz,phi   / C_f,alpha   (m^2)
 *  - Energy (eq. 2.15-2.16, phasor form of DESIGN.md section 2): motion
 *    y_c = a_m eta sin(wt + xi), psi = a_m sin(wt); phasors Y = eta e^{j xi},
 *    Psi = 1 at s = jw, wavelength lambda = 2 pi V / w (eq. 2.23);
 *      W = pi/w Re{F conj(jwY) + M conj(jw Psi)} a_m^2.
 *    Every W returned here is W / (a_m^2 C_f,alpha), a LENGTH in metres
 *    (J/rad^2 over N/rad); divide by a for the dimensionless W/(a_m^2 C_f,alpha a)
 *    of the characteristics table. W > 0: the tyre feeds energy into the
 *    motion (the unstable side).
 *  - Polar plane (eq. 2.21): (x_p, y_p) = eta (cos xi, sin xi), in metres.
 */

/* The models; names (model_tyre_model_name) as DESIGN.md section 7. */
typedef enum model_tyre_model {
    MODEL_TYRE_STRAIGHT_TANGENT = 0, /* eq. 4.9-4.12 */
    MODEL_TYRE_SEGEL,                /* exact stretched string, eq. 4.19-4.23 */
    MODEL_TYRE_VON_SCHLIPPE,         /* eq. 4.27-4.30 */
    MODEL_TYRE_SMILEY,               /* Taylor order n (3), eq. 4.34-4.39 */
    MODEL_TYRE_PARABOLIC,            /* Pacejka, eq. 4.42-4.45 */
    MODEL_TYRE_KLUITERS,             /* Pade order n (2), eq. 4.46-4.52 */
    MODEL_TYRE_ROGERS,               /* with epsilon, eq. 4.54-4.57 */
    MODEL_TYRE_KELDYSH,              /* eq. 4.64-4.68 */
    MODEL_TYRE_MORELAND,             /* eq. 4.72-4.76 */
    MODEL_TYRE_MODIFIED_MORELAND,    /* eq. 4.77-4.78 */
    MODEL_TYRE_N_MODELS
} model_tyre_model;

/* Name ("straight_tangent"), one-line title and the parameters the model
 * uses, for help texts; NULL for an id out of range. Static strings. */
const char *model_tyre_model_name(model_tyre_model id);
const char *model_tyre_model_title(model_tyre_model id);
const char *model_tyre_model_params(model_tyre_model id);
/* The id of a model name (exact, as above), or -1 when unknown. */
int model_tyre_model_find(const char *name);

/* Default tolerance for a degenerate circle (see model_tyre_circle). */
#define MODEL_TYRE_LINE_RTOL_DEFAULT 1e-12

/*
 * Tyre parameters: common ones and per-model overrides. NAN means "not
 * given": the model then uses the documented default. Initialise with
 * model_tyre_params_init (no memory is owned; no _release needed).
 */
typedef struct model_tyre_params {
    double a;       /* m, half contact length, >= 0 (> 0 for Keldysh defaults) */
    double sigma;   /* m, relaxation length, > 0 */
    double t_p;     /* m, pneumatic trail >= 0: C_m,alpha = -t_p C_f,alpha.
                       Segel replaces it by the string's value (eq. 4.23). */
    double cfa;     /* N/rad, cornering stiffness C_f,alpha > 0, or NAN when
                       unknown: only the absolute overrides below need it */
    double v;       /* m/s, forward speed > 0, or NAN: needed only by Moreland
                       with a given tau or k_v, and Keldysh with k_v, k_beta */
    double line_rtol; /* model_tyre_circle: a circle is a line when
                         |q2| (a + sigma) <= line_rtol (|qx| + |qy|); default
                         MODEL_TYRE_LINE_RTOL_DEFAULT */
    int smiley_n;     /* Smiley Taylor order n >= 1 (eq. 4.34); default 3 */
    int kluiters_n;   /* Kluiters Pade order n >= 1 (eq. 4.46-4.47); default 2 */
    double rogers_eps;/* m, Rogers' turn-slip parameter epsilon (eq. 4.53,
                         4.57), finite; default 0 */
    /* Keldysh (eq. 4.59-4.67); NAN = from the equivalence with Rogers,
     * eq. 4.68: p_alpha = 1/(a sigma), p_beta = (a+sigma)/(a sigma),
     * c_v = C_f,alpha/(a+sigma), c_beta = -C_m,alpha; k_v = k_beta = 0.
     * Given c_v, c_beta, k_v or k_beta need cfa; k_v, k_beta need v. */
    double keldysh_p_alpha; /* 1/m^2, > 0 */
    double keldysh_p_beta;  /* 1/m, > 0 */
    double keldysh_c_v;     /* N/m, > 0 */
    double keldysh_c_beta;  /* N m/rad, >= 0 */
    double keldysh_k_v;     /* N s/m, >= 0 */
    double keldysh_k_beta;  /* N m s/rad, >= 0 */
    /* Moreland and modified Moreland (eq. 4.72-4.78):
     * tau: s, tyre time constant >= 0; NAN = eq. 4.81,
     *      tau = a sigma / ((a+sigma) V), the path-dependent choice (V cancels).
     * c_v: N/m, lateral stiffness > 0; NAN = C_f,alpha/(a+sigma) (eq. 4.68)
     *      when tau is from eq. 4.81 (then the side-slip response is exactly
     *      Rogers', section 4.3), else C_f,alpha/sigma (eq. 4.82, the
     *      convention of sections 4.4-4.5: with tau = 0 the model is the
     *      straight tangent one with a = 0). A given c_v needs cfa.
     * k_v: N s/m, lateral damping >= 0, default 0; k_v > 0 needs cfa and v. */
    double moreland_tau;
    double moreland_c_v;
    double moreland_k_v;
} model_tyre_params;

/* The parameter table (common/params.h): one row per field a user sets
 * (key, unit, range, help; NAN "not given" where the field allows it).
 * `shimmy circles` reads its options and their ranges from it. */
extern const shimmy_param model_tyre_params_table[];
extern const size_t model_tyre_params_table_n;

/* Sets a, sigma, t_p (m) and every other field to its default (NAN/0/3/2). */
void model_tyre_params_init(model_tyre_params *p, double a, double sigma, double t_p);

/*
 * A model bound to resolved parameters (plain caller-owned struct, no
 * memory). Made by model_tyre_bind; read-only afterwards.
 */
#define MODEL_TYRE_MAX_ORDER 16   /* largest Smiley / Kluiters order n */
typedef struct model_tyre {
    model_tyre_model model;
    double a, sigma, t_p;  /* m; t_p as used (Segel: the string's, eq. 4.23) */
    double v;              /* m/s or NAN */
    double line_rtol;
    int n;                 /* order (Smiley, Kluiters; Rogers = 1), else 0 */
    double c[2 * MODEL_TYRE_MAX_ORDER + 2]; /* resolved model coefficients */
    char note[256];        /* "" or a remark for the user, e.g. Segel's t_p */
} model_tyre;

/*
 * Validates the parameters for model `id` and resolves the defaults.
 * Returns SHIMMY_ERR_INVALID naming the parameter (e.g. "sigma = -1 m: the
 * relaxation length must be > 0"). t->note is set when a given value is
 * replaced (Segel: "segel: t_p = 0.7708a from the string (eq. 4.23) replaces
 * the given 0.5a").
 */
shimmy_status model_tyre_bind(model_tyre *t, model_tyre_model id,
                              const model_tyre_params *p, char *err, size_t errlen);

/* The four normalised transfer functions h[4] (see above) at path frequency
 * q = s/V (1/m, complex; q = j 2 pi / lambda on the imaginary axis). */
void model_tyre_transfer(const model_tyre *t, double complex q, double complex h[4]);


/*
 * Energy per cycle W / (a_m^2 C_f,alpha) in metres, by the phasor method,
 * for wavelength lambda (m, > 0), amplitude ratio eta (m) and phase lead
 * xi (rad) of y_c over psi.
 */
double model_tyre_energy(const model_tyre *t, double lambda, double eta, double xi);

typedef enum model_tyre_circle_kind {
    MODEL_TYRE_CIRCLE = 0,  /* W = 0 on a circle */
    MODEL_TYRE_LINE,        /* quadratic term vanishes: W = 0 on a line */
    MODEL_TYRE_EMPTY        /* r^2 < 0: W has one sign over the whole plane */
} model_tyre_circle_kind;

/*
 * The W = 0 set at one wavelength. W / (a_m^2 C_f,alpha) =
 *   pi (q2 (x^2 + y^2) + qx x + qy y + q0), x, y = x_p, y_p in m,
 * with q2 = -k Re h0, qx = Im f0 + Im m1, qy = Re m1 - Re f0, q0 = Im m0,
 * k = 2 pi / lambda, f0 = h0 - jk h2, f1 = -jk h0, m0 = h1 - jk h3,
 * m1 = -jk h1 (the coefficients come from the transfer functions directly).
 */
typedef struct model_tyre_circle {
    model_tyre_circle_kind kind;
    double q2, qx, qy, q0;  /* 1/m, 1, 1, m */
    double xc, yc;          /* m: centre (CIRCLE, EMPTY); for a LINE the point
                               of the line nearest the origin */
    double r;               /* m: radius (CIRCLE), INFINITY (LINE), NAN (EMPTY) */
    int inside_is_unstable; /* CIRCLE/EMPTY: 1 if W > 0 inside (q2 < 0), 0 if
                               W > 0 outside (for EMPTY "inside" is empty: 1
                               means W < 0 everywhere). LINE: 1 if W > 0 on
                               the side away from the origin (1 also when
                               the line passes through the origin). */
} model_tyre_circle;

/* The W = 0 circle of a bound model at wavelength lambda (m, > 0). */
void model_tyre_circle_at(const model_tyre *t, double lambda, model_tyre_circle *c);

/*
 * The plausible tyre-parameter box of DESIGN.md section 7 (thesis 4.6):
 * sigma in [sigma_min, sigma_max] a and t_p in [tp_min, tp_max] a, sampled on
 * a uniform n_sigma x n_tp grid including the edges. Defaults
 * (model_tyre_box_init): sigma 2a..3.5a in 16 points (step 0.1a), t_p
 * 0.3a..0.9a in 13 points (step 0.05a).
 */
typedef struct model_tyre_box {
    double sigma_min, sigma_max; /* multiples of a, 0 < min <= max */
    double tp_min, tp_max;       /* multiples of a, 0 <= min <= max */
    size_t n_sigma, n_tp;        /* >= 1 each (1: the min value only) */
} model_tyre_box;
void model_tyre_box_init(model_tyre_box *box);

/*
 * Robustness: the fraction (0..1) of the box's grid points at which model
 * `id`, with `base` but sigma and t_p set to the grid point, gives W > 0 at
 * the point (eta m, xi rad) and wavelength lambda (m). Other overrides in
 * `base` are kept. Segel ignores t_p (eq. 4.23), so its fraction depends on
 * sigma only.
 */
shimmy_status model_tyre_robustness(model_tyre_model id, const model_tyre_params *base,
                                    const model_tyre_box *box, double lambda,
                                    double eta, double xi, double *fraction,
                                    char *err, size_t errlen);

/* One model's judgement of a measured point (model_tyre_assess). */
typedef struct model_tyre_assessment {
    model_tyre_model model;
    double w_over_a;        /* W / (a_m^2 C_f,alpha a), dimensionless */
    int inside;             /* 1 if W > 0 (the point is on the unstable side) */
    double robustness;      /* fraction of the box with W > 0 */
    model_tyre_circle circle; /* at the point's wavelength, in m */
} model_tyre_assessment;

/*
 * The verdict's view of a measured point: for every model (out[i].model = i,
 * out has MODEL_TYRE_N_MODELS entries), W, inside or not, and the robustness
 * over `box` (NULL: the default box). The point is given as eta/a, xi in
 * degrees and lambda/a (> 0); p supplies a (> 0, m) and the nominal sigma,
 * t_p and overrides. Fails only on invalid parameters.
 */
shimmy_status model_tyre_assess(const model_tyre_params *p, double eta_over_a,
                                double xi_deg, double lambda_over_a,
                                const model_tyre_box *box,
                                model_tyre_assessment out[MODEL_TYRE_N_MODELS],
                                char *err, size_t errlen);

/*
 * Bode data (the curves of thesis figures 4.12-4.14) at n values of a/lambda
 * (each > 0): six responses per point, in this order, with the normalisation
 * that makes every steady state a plain number:
 *   0 Fy,alpha / C_f,alpha      1 Mz,alpha / C_m,alpha
 *   2 Fy,phi / (C_f,alpha a)    3 Mz,phi / (C_m,alpha a)
 *   4 Fy,psi / C_f,alpha        5 Mz,psi / C_m,alpha     (pure yaw, eq. 4.13)
 * with C_m,alpha = -t_p C_f,alpha of the bound model. mag and phase_deg are
 * caller arrays of 6 n doubles (row-major: point i, response j at 6 i + j);
 * phases are unwrapped along the points (given order). Needs a > 0, t_p > 0.
 */
#define MODEL_TYRE_BODE_N 6
shimmy_status model_tyre_bode(const model_tyre *t, const double *a_over_lambda,
                              size_t n, double *mag, double *phase_deg,
                              char *err, size_t errlen);
/* Short column stem of Bode response j (0..5): "fy_alpha", "mz_alpha",
 * "fy_phi", "mz_phi", "fy_psi", "mz_psi"; NULL out of range. */
const char *model_tyre_bode_name(size_t j);

#endif /* SHIMMY_MODEL_TYRE_H */
