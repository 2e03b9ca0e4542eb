/*
 * identify.h - from a recording in SI to the verdict: kinematics (sensor
 * layout -> axle motion), characteristics, events, tyre models and energy
 * circles, tyre parameters, verdict (DESIGN.md section 4). Each part keeps
 * its declarations in its own headed section, so that several people can add
 * to it.
 *
 * Ownership: structs documented "caller-owned" use _init/_release; returned
 * arrays inside them are owned by the struct. Functions taking
 * `char *err, size_t errlen` fill err on failure (common/common.h).
 */
#ifndef SHIMMY_IDENTIFY_H
#define SHIMMY_IDENTIFY_H

#include <complex.h>
#include <stddef.h>

#include "common/common.h"
#include "ingest/ingest.h"

/* ================================================ tyre models and energy == */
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

/* The models; names (ident_tyre_model_name) as DESIGN.md section 7. */
typedef enum ident_tyre_model {
    IDENT_TYRE_STRAIGHT_TANGENT = 0, /* eq. 4.9-4.12 */
    IDENT_TYRE_SEGEL,                /* exact stretched string, eq. 4.19-4.23 */
    IDENT_TYRE_VON_SCHLIPPE,         /* eq. 4.27-4.30 */
    IDENT_TYRE_SMILEY,               /* Taylor order n (3), eq. 4.34-4.39 */
    IDENT_TYRE_PARABOLIC,            /* Pacejka, eq. 4.42-4.45 */
    IDENT_TYRE_KLUITERS,             /* Pade order n (2), eq. 4.46-4.52 */
    IDENT_TYRE_ROGERS,               /* with epsilon, eq. 4.54-4.57 */
    IDENT_TYRE_KELDYSH,              /* eq. 4.64-4.68 */
    IDENT_TYRE_MORELAND,             /* eq. 4.72-4.76 */
    IDENT_TYRE_MODIFIED_MORELAND,    /* eq. 4.77-4.78 */
    IDENT_TYRE_N_MODELS
} ident_tyre_model;

/* Name ("straight_tangent"), one-line title and the parameters the model
 * uses, for help texts; NULL for an id out of range. Static strings. */
const char *ident_tyre_model_name(ident_tyre_model id);
const char *ident_tyre_model_title(ident_tyre_model id);
const char *ident_tyre_model_params(ident_tyre_model id);
/* The id of a model name (exact, as above), or -1 when unknown. */
int ident_tyre_model_find(const char *name);

/* Default tolerance for a degenerate circle (see ident_tyre_circle). */
#define IDENT_TYRE_LINE_RTOL_DEFAULT 1e-12

/*
 * Tyre parameters: common ones and per-model overrides. NAN means "not
 * given": the model then uses the documented default. Initialise with
 * ident_tyre_params_init (no memory is owned; no _release needed).
 */
typedef struct ident_tyre_params {
    double a;       /* m, half contact length, >= 0 (> 0 for Keldysh defaults) */
    double sigma;   /* m, relaxation length, > 0 */
    double t_p;     /* m, pneumatic trail >= 0: C_m,alpha = -t_p C_f,alpha.
                       Segel replaces it by the string's value (eq. 4.23). */
    double cfa;     /* N/rad, cornering stiffness C_f,alpha > 0, or NAN when
                       unknown: only the absolute overrides below need it */
    double v;       /* m/s, forward speed > 0, or NAN: needed only by Moreland
                       with a given tau or k_v, and Keldysh with k_v, k_beta */
    double line_rtol; /* ident_tyre_circle: a circle is a line when
                         |q2| (a + sigma) <= line_rtol (|qx| + |qy|); default
                         IDENT_TYRE_LINE_RTOL_DEFAULT */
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
} ident_tyre_params;

/* Sets a, sigma, t_p (m) and every other field to its default (NAN/0/3/2). */
void ident_tyre_params_init(ident_tyre_params *p, double a, double sigma, double t_p);

/*
 * A model bound to resolved parameters (plain caller-owned struct, no
 * memory). Made by ident_tyre_bind; read-only afterwards.
 */
#define IDENT_TYRE_MAX_ORDER 16   /* largest Smiley / Kluiters order n */
typedef struct ident_tyre {
    ident_tyre_model model;
    double a, sigma, t_p;  /* m; t_p as used (Segel: the string's, eq. 4.23) */
    double v;              /* m/s or NAN */
    double line_rtol;
    int n;                 /* order (Smiley, Kluiters; Rogers = 1), else 0 */
    double c[2 * IDENT_TYRE_MAX_ORDER + 2]; /* resolved model coefficients */
    char note[256];        /* "" or a remark for the user, e.g. Segel's t_p */
} ident_tyre;

/*
 * Validates the parameters for model `id` and resolves the defaults.
 * Returns SHIMMY_ERR_INVALID naming the parameter (e.g. "sigma = -1 m: the
 * relaxation length must be > 0"). t->note is set when a given value is
 * replaced (Segel: "segel: t_p = 0.7708a from the string (eq. 4.23) replaces
 * the given 0.5a").
 */
shimmy_status ident_tyre_bind(ident_tyre *t, ident_tyre_model id,
                              const ident_tyre_params *p, char *err, size_t errlen);

/* The four normalised transfer functions h[4] (see above) at path frequency
 * q = s/V (1/m, complex; q = j 2 pi / lambda on the imaginary axis). */
void ident_tyre_transfer(const ident_tyre *t, double complex q, double complex h[4]);

/* The pure-yaw transfer functions (eq. 4.13), normalised by C_f,alpha:
 * hpsi[0] = H_Fy,psi / C_f,alpha (1), hpsi[1] = H_Mz,psi / C_f,alpha (m). */
void ident_tyre_transfer_yaw(const ident_tyre *t, double complex q,
                             double complex hpsi[2]);

/*
 * Energy per cycle W / (a_m^2 C_f,alpha) in metres, by the phasor method,
 * for wavelength lambda (m, > 0), amplitude ratio eta (m) and phase lead
 * xi (rad) of y_c over psi.
 */
double ident_tyre_energy(const ident_tyre *t, double lambda, double eta, double xi);

typedef enum ident_tyre_circle_kind {
    IDENT_TYRE_CIRCLE = 0,  /* W = 0 on a circle */
    IDENT_TYRE_LINE,        /* quadratic term vanishes: W = 0 on a line */
    IDENT_TYRE_EMPTY        /* r^2 < 0: W has one sign over the whole plane */
} ident_tyre_circle_kind;

/*
 * The W = 0 set at one wavelength. W / (a_m^2 C_f,alpha) =
 *   pi (q2 (x^2 + y^2) + qx x + qy y + q0), x, y = x_p, y_p in m,
 * with q2 = -k Re h0, qx = Im f0 + Im m1, qy = Re m1 - Re f0, q0 = Im m0,
 * k = 2 pi / lambda, f0 = h0 - jk h2, f1 = -jk h0, m0 = h1 - jk h3,
 * m1 = -jk h1 (the coefficients come from the transfer functions directly).
 */
typedef struct ident_tyre_circle {
    ident_tyre_circle_kind kind;
    double q2, qx, qy, q0;  /* 1/m, 1, 1, m */
    double xc, yc;          /* m: centre (CIRCLE, EMPTY); for a LINE the point
                               of the line nearest the origin */
    double r;               /* m: radius (CIRCLE), INFINITY (LINE), NAN (EMPTY) */
    int inside_is_unstable; /* CIRCLE/EMPTY: 1 if W > 0 inside (q2 < 0), 0 if
                               W > 0 outside (for EMPTY "inside" is empty: 1
                               means W < 0 everywhere). LINE: 1 if W > 0 on
                               the side away from the origin (1 also when
                               the line passes through the origin). */
} ident_tyre_circle;

/* The W = 0 circle of a bound model at wavelength lambda (m, > 0). */
void ident_tyre_circle_at(const ident_tyre *t, double lambda, ident_tyre_circle *c);

/*
 * The plausible tyre-parameter box of DESIGN.md section 7 (thesis 4.6):
 * sigma in [sigma_min, sigma_max] a and t_p in [tp_min, tp_max] a, sampled on
 * a uniform n_sigma x n_tp grid including the edges. Defaults
 * (ident_tyre_box_init): sigma 2a..3.5a in 16 points (step 0.1a), t_p
 * 0.3a..0.9a in 13 points (step 0.05a).
 */
typedef struct ident_tyre_box {
    double sigma_min, sigma_max; /* multiples of a, 0 < min <= max */
    double tp_min, tp_max;       /* multiples of a, 0 <= min <= max */
    size_t n_sigma, n_tp;        /* >= 1 each (1: the min value only) */
} ident_tyre_box;
void ident_tyre_box_init(ident_tyre_box *box);

/*
 * Robustness: the fraction (0..1) of the box's grid points at which model
 * `id`, with `base` but sigma and t_p set to the grid point, gives W > 0 at
 * the point (eta m, xi rad) and wavelength lambda (m). Other overrides in
 * `base` are kept. Segel ignores t_p (eq. 4.23), so its fraction depends on
 * sigma only.
 */
shimmy_status ident_tyre_robustness(ident_tyre_model id, const ident_tyre_params *base,
                                    const ident_tyre_box *box, double lambda,
                                    double eta, double xi, double *fraction,
                                    char *err, size_t errlen);

/* One model's judgement of a measured point (ident_tyre_assess). */
typedef struct ident_tyre_assessment {
    ident_tyre_model model;
    double w_over_a;        /* W / (a_m^2 C_f,alpha a), dimensionless */
    int inside;             /* 1 if W > 0 (the point is on the unstable side) */
    double robustness;      /* fraction of the box with W > 0 */
    ident_tyre_circle circle; /* at the point's wavelength, in m */
} ident_tyre_assessment;

/*
 * The verdict's view of a measured point: for every model (out[i].model = i,
 * out has IDENT_TYRE_N_MODELS entries), W, inside or not, and the robustness
 * over `box` (NULL: the default box). The point is given as eta/a, xi in
 * degrees and lambda/a (> 0); p supplies a (> 0, m) and the nominal sigma,
 * t_p and overrides. Fails only on invalid parameters.
 */
shimmy_status ident_tyre_assess(const ident_tyre_params *p, double eta_over_a,
                                double xi_deg, double lambda_over_a,
                                const ident_tyre_box *box,
                                ident_tyre_assessment out[IDENT_TYRE_N_MODELS],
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
#define IDENT_TYRE_BODE_N 6
shimmy_status ident_tyre_bode(const ident_tyre *t, const double *a_over_lambda,
                              size_t n, double *mag, double *phase_deg,
                              char *err, size_t errlen);
/* Short column stem of Bode response j (0..5): "fy_alpha", "mz_alpha",
 * "fy_phi", "mz_phi", "fy_psi", "mz_psi"; NULL out of range. */
const char *ident_tyre_bode_name(size_t j);

/* ------------------------------------- tyre parameters from load (4.6) -- */
/*
 * Empirical formulas of thesis section 4.6 (Smiley and Horne, Alsobrook,
 * Besselink) and the strut force of section 5.1. All are dimensionally
 * homogeneous, so any consistent units work; the documentation uses SI.
 * delta: vertical tyre deflection (m, 0 <= delta < 2 R0), R0: unloaded tyre
 * radius (m, > 0), w_t: tyre width (m, > 0), p, p_r: inflation and rated
 * pressure (Pa, > 0). Each returns SHIMMY_ERR_INVALID naming the bad input.
 */
#define IDENT_TYRE_RA1_DEFAULT 0.4   /* eq. 4.85, aircraft tyres (fig. 4.33) */
#define IDENT_TYRE_RA2_DEFAULT 2.25
#define IDENT_TYRE_TRAIL_FACTOR_DEFAULT 0.8 /* t_p = 0.8 a (Smiley and Horne) */

/* Half contact length a (m), Smiley and Horne, eq. 4.83. */
shimmy_status ident_tyre_half_contact_sh(double r0, double delta, double *a,
                                         char *err, size_t errlen);
/* Half contact length a (m), eq. 4.85: a = r_a1 R0 (d/R0 + r_a2 sqrt(d/R0));
 * r_a1, r_a2 > 0 (defaults above). */
shimmy_status ident_tyre_half_contact(double r0, double delta, double r_a1,
                                      double r_a2, double *a, char *err, size_t errlen);
/* Cornering stiffness C_f,alpha (N/rad), Smiley and Horne, eq. 4.86. */
shimmy_status ident_tyre_cornering_stiffness(double w_t, double p, double p_r,
                                             double r0, double delta, double *cfa,
                                             char *err, size_t errlen);
/* Relaxation length sigma (m), Smiley and Horne, eq. 4.88 (three ranges of
 * delta / 2R0). */
shimmy_status ident_tyre_relaxation_sh(double w_t, double p, double p_r, double r0,
                                       double delta, double *sigma, char *err,
                                       size_t errlen);
/* Relaxation length sigma (m), Alsobrook, eq. 4.89; delta_max (m) > 0 is the
 * bottoming deflection, 0 <= delta <= delta_max. */
shimmy_status ident_tyre_relaxation_alsobrook(double r0, double delta,
                                              double delta_max, double *sigma,
                                              char *err, size_t errlen);
/* Relaxation length sigma = C_f,alpha / c_v - a (m), stretched string,
 * eq. 4.90; cfa (N/rad) > 0, c_v (N/m) > 0, a (m) >= 0; the result must be > 0. */
shimmy_status ident_tyre_relaxation_string(double cfa, double c_v, double a,
                                           double *sigma, char *err, size_t errlen);
/* Lateral stiffness c_v (N/m), Smiley and Horne, eq. 4.91;
 * 0 <= delta < w_t / 0.7 (the stiffness stays positive). */
shimmy_status ident_tyre_lateral_stiffness(double w_t, double p, double p_r,
                                           double delta, double *c_v, char *err,
                                           size_t errlen);
/* Pneumatic trail t_p = factor a (m); factor default 0.8 (range 0.3-0.9 in
 * the measurements of figure 4.40). */
double ident_tyre_pneumatic_trail(double a, double factor);

/*
 * Strut (shock absorber) spring force F_s (N) from deflection, eq. 5.1:
 *   F_s = P0 A0 (V0 / (V0 - A0 dl))^n - P_b A0
 * p0: precharge pressure (Pa, > 0), p_b: ambient pressure (Pa, >= 0),
 * a0: piston area (m^2, > 0), v0: initial air volume (m^3, > 0), dl: strut
 * deflection (m, >= 0 and A0 dl < V0), n: polytropic coefficient (1 slow
 * isothermal, about 1.1 open strut, 1.4 separated; valid 1 <= n <= 2).
 */
shimmy_status ident_strut_force(double p0, double p_b, double a0, double v0,
                                double dl, double n, double *force, char *err,
                                size_t errlen);
/* Strut force from the measured gas pressure: F_s = (p - p_b) A0 (N), the
 * pressure term of eq. 5.1; p (Pa, absolute, >= 0; give p_b = 0 for gauge
 * pressure), p_b (Pa, >= 0), a0 (m^2, > 0). */
shimmy_status ident_strut_force_pressure(double p, double p_b, double a0,
                                         double *force, char *err, size_t errlen);

/* ============================================ end tyre models and energy == */


/* ------------------------------------------------ accelerometer layout -- */
/*
 * Which rigid-body motions of the axle a set of sensors observes.
 *
 * Model (DESIGN.md section 3, gear frame: origin at the axle centre, x
 * forward, y left, z up): an accelerometer at position r with unit axis n
 * reads
 *     n . (a + alpha x r) = [n, r x n] . (a_x, a_y, a_z, alpha_x, alpha_y, alpha_z)
 * (gravity and centripetal terms neglected: small motions). A displacement
 * sensor reads the same row with displacements and small angles; an angle
 * sensor (rotational) reads [0, n] . (d, theta).
 *
 * The unknowns are, in this order, translation along x, y, z and rotation
 * about x (roll), y (pitch), z (yaw). Lateral translation and yaw are
 * required (the shimmy motion); the others are included greedily, in the
 * order longitudinal (x), roll, pitch, vertical (z), when the stacked design
 * matrix keeps full column rank with them (condition number <= max_condition).
 * The unknowns left out are assumed zero. Example: the layout of thesis
 * section 6.1 (jacking dome with x and y accelerometers above and ahead of
 * the axle, x accelerometers at both wheel centres) solves a_x, a_y, pitch
 * and yaw; roll is assumed zero and y_c = y_axle, as the thesis does.
 */

enum {
    IDENT_X = 0,     /* longitudinal translation (a_x or d_x) */
    IDENT_Y = 1,     /* lateral translation */
    IDENT_Z = 2,     /* vertical translation */
    IDENT_ROLL = 3,  /* rotation about x */
    IDENT_PITCH = 4, /* rotation about y */
    IDENT_YAW = 5,   /* rotation about z */
    IDENT_N_UNKNOWNS = 6
};

typedef enum ident_layout_kind {
    IDENT_LAYOUT_ACCELERATION = 0, /* accelerometers: a and alpha */
    IDENT_LAYOUT_DISPLACEMENT      /* displacement and angle sensors: d and theta */
} ident_layout_kind;

/* Short name of an unknown: "a_x", "a_y", "a_z", "roll", "pitch", "yaw" for
 * accelerations; "x", "y", "z", "roll", "pitch", "yaw" for displacements. */
const char *ident_unknown_name(ident_layout_kind kind, int unknown);

typedef struct ident_sensor {
    double position_m[3]; /* gear frame (m), finite; unused when rotational */
    double axis[3];       /* sensing direction, unit vector (|n|^2 within 1e-9
                             of 1), gear frame */
    int rotational;       /* 0: translation sensor (row [n, r x n]);
                             1: rotation sensor (row [0, n]) */
} ident_sensor;

typedef struct ident_layout_params {
    double max_condition; /* largest accepted 2-norm condition number of the
                             design matrix on the solved unknowns (metres
                             for the rotation columns); >= 1, default 1e6 */
} ident_layout_params;

void ident_layout_params_init(ident_layout_params *p);

/* Caller-owned result (ident_layout_init / ident_layout_release). */
typedef struct ident_layout {
    ident_layout_kind kind;
    size_t n_sensors;
    double *design;     /* n_sensors x 6, row-major: row i = [n, r x n] of
                           sensor i (owned) */
    size_t n_solved;
    int solved[IDENT_N_UNKNOWNS];    /* the solved unknowns (IDENT_*), in
                                        unknown order; n_solved entries */
    int is_solved[IDENT_N_UNKNOWNS]; /* 1 when unknown k is solved */
    double *solve;      /* n_solved x n_sensors, row-major: the least-squares
                           solve matrix (pseudo-inverse of the design columns
                           of the solved unknowns): unknowns = solve * readings
                           (owned) */
    double condition;   /* condition number of those design columns */
    size_t *gear_channel; /* for ident_layout_from_gear: index into
                             gear->channels of sensor i (owned); else NULL */
} ident_layout;

void ident_layout_init(ident_layout *layout);
void ident_layout_release(ident_layout *layout);

/*
 * Analyses a layout of n sensors. p may be NULL (defaults). out must be
 * initialised; it is released first. When lateral translation or yaw is not
 * observable: SHIMMY_ERR_INVALID with a message naming what is missing
 * ("yaw is not observable: needs two longitudinal accelerometers at
 * different lateral positions, or two lateral accelerometers at different
 * longitudinal positions"); out is left empty.
 */
shimmy_status ident_layout_analyse(const ident_sensor *sensors, size_t n,
                                   ident_layout_kind kind,
                                   const ident_layout_params *p, ident_layout *out,
                                   char *err, size_t errlen);

/*
 * The same for the channels of a gear file: kind ACCELERATION uses its
 * acceleration channels, DISPLACEMENT its displacement channels and (as
 * rotation sensors) its angle channels. Errors are prefixed with the gear
 * file and list the sensors used. out->gear_channel maps sensors to gear
 * channels.
 */
shimmy_status ident_layout_from_gear(const ingest_gear *gear, ident_layout_kind kind,
                                     const ident_layout_params *p, ident_layout *out,
                                     char *err, size_t errlen);

/* One sentence: "solved a_x, a_y, pitch, yaw; assumed zero: a_z, roll
 * (so y_c = y_axle)". Always NUL-terminated (truncated to len). */
void ident_layout_describe(const ident_layout *layout, char *buf, size_t len);

/* ============================================================ axle motion == */
/*
 * From a recording (channels in SI: ingest_gear_apply) and its gear file to
 * the motion of the axle (issue 4; DESIGN.md sections 2-3; thesis 6.1 and
 * figure 6.10): lateral displacement of the axle centre y_axle, of the
 * contact centre y_c, yaw psi, roll phi, on one uniform time base, with the
 * ground speed, strut deflection and pressure interpolated onto it.
 *
 * Pipeline (ident_motion_compute):
 *  1. Layout. The displacement/angle channels when they observe lateral
 *     translation and yaw (no integration then: as from a simulation), else
 *     the accelerometers (ident_layout_from_gear; its error names what is
 *     missing). The layout's solved unknowns S are the model for the whole
 *     recording; unknowns outside S are assumed zero (thesis 6.1: roll is not
 *     observable with dome x, y and both wheel-centre x accelerometers, so
 *     phi is not measured and y_c = y_axle).
 *  2. Common rate: the highest rate among the layout's channels. Slower
 *     channels are resampled to it by polyphase filtering (dsp_resample,
 *     scipy's resample_poly) after zeroing their invalid samples; output
 *     samples within the filter's reach of an invalid input are invalid.
 *     Starts that differ by a fraction of a sample are aligned by cubic
 *     interpolation. The span is where every layout channel has data.
 *  3. Invalid samples of a sensor: NaN, INGEST_FLAG_CLIPPED/MISSING from
 *     ingest_check_clipping (run here with p->clip when a channel carries no
 *     flags), and plateaus: runs of >= p->clip.min_run equal samples (within
 *     p->clip.rel_tol of the range) whose value lies beyond
 *     p->plateau_fraction of the channel's largest deviation from its median.
 *     Why the plateaus: an amplifier that saturates after a larger transient
 *     (or whose range is below an earlier peak) sticks at a level that is
 *     not the channel's extreme, which ingest's check does not see.
 *  4. Per-sample least squares: at each sample the sensors with a valid
 *     reading form an availability pattern; for each pattern (few: cached)
 *     the pseudo-inverse of the design rows of those sensors on S is made by
 *     SVD (rank: singular values > s_max / p->layout.max_condition). A
 *     component (lateral, yaw, roll) is valid at a sample when it is
 *     estimable from the pattern (e_k lies in the row space: the diagonal of
 *     the projector V V^T is 1 within 1e-9); otherwise it is NaN there. So a
 *     lost sensor is dropped while the others still observe the component,
 *     and a component that depended on it becomes invalid (flight228 after
 *     the lateral clip at 18 s: lateral invalid, yaw still valid).
 *  5. Segments: each component is split at its invalid samples
 *     (dsp_gaps_process): interior gaps of at most p->max_bridge_s are
 *     bridged by cubic interpolation (counted; flagged BRIDGED), longer ones
 *     split; stretches shorter than p->min_segment_s are dropped (invalid).
 *     Nothing is ever filtered or integrated through a gap.
 *  6. Double integration of each segment of each component with the same
 *     chain (an xi-neutral choice: any phase difference between the lateral
 *     and yaw chains would bias xi): linear detrend (bias and bias drift),
 *     AR prediction padding of p->ar_extend_s at both ends (dsp_arpad:
 *     Burg, order p->ar_order_s x rate, fitted on p->ar_fit_s next to the
 *     end, the outer p->ar_taper_s of the extension tapered to 0), then
 *     dsp_dblint (zero-
 *     phase Butterworth high-pass order p->highpass_order at
 *     p->highpass_hz, trapezoid, high-pass, trapezoid, high-pass; no taper,
 *     no further detrend), and the padding cut off. The first and last
 *     p->unreliable_s of every segment are marked unreliable. No gain
 *     correction (dsp_dblint_gain) is applied: it is exact only for a
 *     steady sinusoid, and in the band the chain is within 1.2 % of the
 *     ideal double integral (below).
 *  7. y_c = y_axle + R phi with R = gear loaded_radius when roll is solved
 *     (an error when R is missing), else y_c = y_axle.
 *  8. Ground speed: the first ground_speed channel; else the LARGEST of the
 *     wheel_speed channels at each sample times rolling_radius R_e (a wheel
 *     that has not spun up, or skids, under-reads: flight228's outboard
 *     wheel spins up to 35 % on the first contact), linearly interpolated
 *     onto the motion's time base (NaN runs bridged linearly, NaN outside the
 *     channel's span); NaN when the gear has neither. Strut deflection and
 *     pressure: the first strut_deflection and strut_pressure channels,
 *     likewise; NULL when absent.
 *
 * Default high-pass (4th order, 2.5 Hz), why: the shimmy band is 5-40 Hz;
 * the chain's response relative to the ideal double integral is
 * |H|^6 (x / tan x)^2 (dsp_dblint_gain): 0.988 at 5 Hz, 0.9998 at 10 Hz,
 * 0.99 at 40 Hz (the trapezoid, fs = 1024 Hz); below the band it is 3e-3 at
 * 2 Hz and 8e-5 at 1.7 Hz, so the aircraft's own lateral motion (< 2 Hz)
 * and deceleration are removed (a 1.5 Hz corner leaves 39 % of 1.7 Hz, and
 * flight228 then fails 2 % / 1 deg from 16.3 s on).
 *
 * Edge accuracy, measured. Criterion: local amplitude within 2 % and phase
 * within 1 deg of the truth, from a least-squares fit of the estimate on
 * [truth, quadrature of the truth] over sliding one-period windows.
 * (a) Padding and corner (tests/identify/study/edge_padding.py, SciPy):
 * flight228 seed 0 with noise, lateral segment ending at the first clipped
 * sample (18.003 s); distance before the end from which every window meets
 * the criterion:
 *   padding                          fc = 2     2.5     3       4 Hz
 *   odd, 15 samples (scipy default)  2.0 s     1.70 s  1.22 s  0.81 s
 *   cosine taper 1/fc (dblint dflt)  0.46 s    0.37 s  0.32 s  0.25 s
 *   cosine taper 0.2 s               0.23 s    0.23 s  0.21 s  0.20 s
 *   AR prediction (order 32, 1 s)    <0.04 s   <0.04 s <0.04 s <0.04 s
 * (odd padding: up to 96 % / 75 deg wrong on 16.0-17.6 s at fc = 2 Hz; AR:
 * worst window there 0.81 %, 0.58 deg). Noise-free exponential sinusoids
 * (growth 1.2/s towards the edge) at 5-40 Hz, fc = 2.5 Hz, AR padding: the
 * chain's own passband error (1.1 % at 5 Hz, 1.0 % at 40 Hz, < 0.3 % in
 * between) and < 0.4 deg up to 0.02 s from the edge.
 * (b) The pipeline itself (tests/identify/study/motion_edges.c): flight228,
 * 16 seeds, every accelerometer cut for 0.01 s inside the event; worst
 * window within 0.05 s of an edge / 0.2-0.25 s / 0.3-0.4 s:
 *   start edge at 16.81 s, AR order 32 samples:  14 %/8.3 deg, 3.9 %/2.4, 1.9 %/1.2
 *   start edge, AR order 0.25 s (256):  0.91 %/0.59 deg, 0.44 %/0.23, 0.50 %/0.30
 *   end edge at 17.30 s, order 0.25 s:  0.41 %/0.20 deg, 0.54 %/0.29, 0.75 %/0.41
 *   end edge at the clip (18.003 s):    0.26 %/0.13 deg within 0.4 s
 * (start edges of a growing oscillation are the hard case: the model must
 * continue it backwards from its small end; a long predictor separates the
 * oscillation from the noise). With order 0.25 s: fc = 2 Hz 1.8 %/1.1 deg
 * within 0.05 s of a start edge, fc = 3 Hz 0.71 %/0.48 deg. Hence the
 * defaults: order 0.25 s, and 0.1 s unreliable at each end (every window
 * met the criterion even within 0.05 s of an edge; the margin doubles it).
 * tests/identify/test_motion_faults.c checks it on shimmy, roll and
 * flight228 with cuts: next to every cut, cut and uncut runs differ by
 * < 1.5 % of the amplitude beyond the unreliable ends.
 */

/* Bits of ident_motion.valid[i]. */
enum {
    IDENT_MOTION_LATERAL = 1u,  /* y_axle valid */
    IDENT_MOTION_YAW = 2u,      /* psi valid */
    IDENT_MOTION_ROLL = 4u,     /* phi valid (never set when roll is not
                                   observable: phi is NaN) */
    IDENT_MOTION_CONTACT = 8u,  /* y_c valid: lateral valid, and roll valid
                                   when the layout observes roll */
    IDENT_MOTION_RELIABLE = 16u,/* y_c and psi valid, and the sample is
                                   outside the unreliable ends of the
                                   segments they (and phi) come from: the
                                   samples later stages may analyse */
    IDENT_MOTION_BRIDGED = 32u  /* some component was interpolated across a
                                   short gap here */
};

#define IDENT_MOTION_HIGHPASS_DEFAULT 2.5   /* Hz, see above */
#define IDENT_MOTION_UNRELIABLE_DEFAULT 0.1 /* s, see above */

typedef struct ident_motion_params {
    double highpass_hz;     /* high-pass corner (Hz), 0 < f < rate / 2;
                               default IDENT_MOTION_HIGHPASS_DEFAULT */
    int highpass_order;     /* 1 .. DSP_BUTTER_MAX_ORDER (10); default 4 */
    double unreliable_s;    /* marked unreliable at each end of every
                               integrated segment (s), >= 0; default 0.1 */
    double max_bridge_s;    /* longest interior gap bridged by cubic
                               interpolation (s), >= 0; default 0.002: 2
                               samples at 1024 Hz, where the cubic's error
                               bound is 2e-3 of the amplitude at 40 Hz and
                               2e-5 at 13 Hz */
    double min_segment_s;   /* shortest valid stretch that is integrated
                               (s), > 0; default 1.0 (enough for the AR fit,
                               5 periods at 5 Hz); shorter ones are invalid */
    double ar_order_s;      /* AR padding order as a time span (s): order =
                               round(ar_order_s x rate), at least 2; > 0,
                               < ar_fit_s; default 0.25 (256 at 1024 Hz) */
    double ar_fit_s;        /* samples fitted at each end (s); default 1.0 */
    double ar_extend_s;     /* extension at each end (s), > 0; default 1.0 */
    double ar_taper_s;      /* tapered outer part of it (s); default 0.5 */
    double plateau_fraction;/* plateau check (step 3): 0 < f <= 1, or 0 to
                               disable; default 0.5 */
    ident_layout_params layout; /* defaults of ident_layout_params_init */
    ingest_clip_params clip;    /* defaults of ingest_clip_params_init */
    size_t threads;         /* filter threads, 0 = one per CPU */
} ident_motion_params;

void ident_motion_params_init(ident_motion_params *p);

#define IDENT_MOTION_MAX_WHEELS 4

/* What was done, for the file header and the report. */
#define IDENT_MOTION_TEXT 512
typedef struct ident_motion_settings {
    char source[IDENT_MOTION_TEXT];     /* recording path (or "") */
    char layout_kind[16];               /* "acceleration" | "displacement" */
    char layout[IDENT_MOTION_TEXT];     /* ident_layout_describe */
    char sensors[IDENT_MOTION_TEXT];    /* channels of the layout, in order */
    double condition;                   /* of the full layout's design on S */
    double condition_worst;             /* worst over the availability patterns
                                           used (estimable part) */
    size_t n_patterns;                  /* availability patterns met */
    int roll_observable;                /* 1: phi measured, y_c = y_axle + R phi */
    double loaded_radius_m;             /* R used for y_c, NAN when not used */
    int integrated;                     /* 1: accelerations integrated twice */
    double highpass_hz;                 /* NAN when not integrated */
    int highpass_order;
    double unreliable_s;                /* 0 when not integrated */
    char padding[IDENT_MOTION_TEXT];    /* edge padding used */
    double max_bridge_s, min_segment_s;
    char resampling[IDENT_MOTION_TEXT]; /* "none (all channels at 1024 Hz)" or
                                           which channels were resampled */
    size_t n_segments[3];               /* valid segments: lateral, yaw, roll */
    size_t n_bridged_runs, n_bridged_samples;
    char speed[IDENT_MOTION_TEXT];      /* source of v_mps */
    char strut[IDENT_MOTION_TEXT];      /* source of strut_m, "none" */
    char wheels[IDENT_MOTION_TEXT];     /* channels of wheel_hz[], in order, "none" */
    char time_base[IDENT_MOTION_TEXT];  /* the layout's time base as read
                                           (ingest_timebase_describe) */
    int time_origin;                    /* INGEST_ORIGIN_* of the recording's times */
    double time_origin_s;               /* its origin_s: with time_origin, t_s
                                           gives wall-clock times
                                           (ingest_timebase_clock) */
} ident_motion_settings;

/* Caller-owned result (ident_motion_init / ident_motion_release). */
typedef struct ident_motion {
    size_t n;            /* samples */
    double rate_hz;      /* uniform rate of t_s (Hz) */
    double *t_s;         /* n times (s) */
    double *y_axle_m;    /* n: lateral displacement of the axle centre (m),
                            NaN where not IDENT_MOTION_LATERAL */
    double *y_c_m;       /* n: of the contact centre (m), NaN where not CONTACT */
    double *psi_rad;     /* n: yaw (rad), NaN where not YAW */
    double *phi_rad;     /* n: roll (rad), NaN where not ROLL (all NaN when
                            roll is not observable) */
    double *v_mps;       /* n: ground speed (m/s), NaN where unknown */
    double *strut_m;     /* n: strut deflection (m), or NULL when none */
    double *strut_pa;    /* tyre load: n: strut gauge pressure (Pa) of the first
                            strut_pressure channel, interpolated as strut_m, or
                            NULL when none; not written to motion files */
    size_t n_wheels;     /* wheel_speed channels (first IDENT_MOTION_MAX_WHEELS) */
    double *wheel_hz[IDENT_MOTION_MAX_WHEELS]; /* n each: wheel rotation
                            frequency (rev/s = rad/s / 2 pi), NaN where
                            unknown; for the forced-oscillation check */
    unsigned char *valid;/* n: IDENT_MOTION_* bits */
    double *psi_acc_rad_s2; /* n: the solved yaw acceleration (rad/s^2) before
                            the double integration (step 4, after the gaps
                            of step 5: NaN where not IDENT_MOTION_YAW), or
                            NULL when not integrated (displacement layout)
                            or read from a motion file (not written there).
                            For the report's spectrogram. */
    ident_motion_settings settings;
    size_t n_notes;
    char **notes;        /* sentences about what was assumed or repaired */
} ident_motion;

void ident_motion_init(ident_motion *m);
void ident_motion_release(ident_motion *m);

/*
 * The pipeline above. rec: converted by ingest_gear_apply(gear, rec) (every
 * channel the motion uses must be in SI; rec is not modified; clipping flags
 * are computed on copies). p may be NULL (defaults). out must be
 * initialised; it is released first and left empty on failure. Errors:
 * layout not observable (the message names what is missing), missing
 * loaded_radius with roll or rolling_radius with wheel speed only, a
 * layout channel without a uniform rate, no valid stretch of at least
 * min_segment_s where lateral and yaw are observable, bad parameters.
 */
shimmy_status ident_motion_compute(const ingest_recording *rec, const ingest_gear *gear,
                                   const ident_motion_params *p, ident_motion *out,
                                   char *err, size_t errlen);

/*
 * Motion file, chosen by the extension: ".mat" MAT v5, anything else (and
 * "-" = stdout) CSV. Columns (CSV) / variables (MAT): time_s, y_axle_m,
 * y_c_m, psi_deg, phi_deg (NaN when unobservable), v_mps,
 * strut_deflection_m (only when present), wheel_1_hz .. wheel_<k>_hz (one
 * per wheel_speed channel, named in the setting `wheels`), valid (the
 * IDENT_MOTION_* bits).
 * CSV: `# key: value` comment lines first (the settings, one `# note:` line
 * per note), then the header line, then one row per sample, numbers with
 * the fewest digits that read back exactly (shimmy_format_double), NaN as
 * "NaN". MAT: the columns as n x 1 double (valid as uint8), a struct
 * `settings` with one field per setting (numbers as double, text as char)
 * and a cell `notes`. Written atomically.
 */
shimmy_status ident_motion_write(const ident_motion *m, const char *path, char *err,
                                 size_t errlen);

/* 1 when path is a motion file written by ident_motion_write (CSV or MAT:
 * both carry "shimmy motion file" in their first 128 bytes), else 0. */
int ident_motion_file_detect(const char *path);

/* Reads a motion file written by ident_motion_write (CSV or MAT by content),
 * settings and notes included. out must be initialised; released first. */
shimmy_status ident_motion_read(const char *path, ident_motion *out, char *err,
                                size_t errlen);

/*
 * The characteristics stage's input from a motion (the arrays are
 * borrowed: valid while m is): y_c, psi, v, the wheel frequencies, and
 * per-sample reason codes into `reason` (caller's, m->n bytes):
 * IDENT_CHAR_LATERAL_INVALID where not IDENT_MOTION_CONTACT,
 * IDENT_CHAR_YAW_INVALID where not IDENT_MOTION_YAW, IDENT_CHAR_UNRELIABLE
 * where both are valid but not IDENT_MOTION_RELIABLE, IDENT_CHAR_NO_SPEED
 * where v is NaN. Declared after the characteristics section's types.
 */
struct ident_char_input;
void ident_motion_char_input(const ident_motion *m, unsigned char *reason,
                             struct ident_char_input *in);

/* ======================================================== end axle motion == */

/* ========================================== characteristics and verdict == */
/*
 * From the axle motion (y_c, psi, V per sample) to the shimmy
 * characteristics of thesis section 6.1 (figure 6.11), the events and the
 * verdict of DESIGN.md section 7. Works on plain arrays, so that it is
 * independent of how the motion was obtained.
 *
 * 1. Windows. The record is cut into windows of `window_cycles` (default 4)
 *    periods of the dominant frequency f_dom, every `hop_cycles` (default 1)
 *    period. f_dom is the peak, in the shimmy band [band_lo_hz, band_hi_hz]
 *    (default 5-40 Hz), of the Welch spectrum of yaw plus lateral motion,
 *    each normalised by its RMS, over the usable samples; window_s / hop_s
 *    set the lengths in seconds instead.
 * 2. Fit (ident_dsfit). In each window y_c and psi are fitted jointly as
 *      x_k(t) = A_k e^{g tau} sin(2 pi f tau + phi_k) + c_k + d_k tau + e_k tau^2,
 *      tau = t - t_mid,
 *    with ONE frequency f and ONE growth rate g, by Levenberg-Marquardt on
 *    (f, g) with the linear parameters (amplitude and phase as sine and
 *    cosine coefficients; offset, slope and curvature for what the motion
 *    stage's high-pass leaves of slow motion, `trend`) solved exactly at every step
 *    (variable projection), started at the spectral peak in the band
 *    (Hann window, zero-padded FFT, parabolic interpolation of the log
 *    power) with g = 0. The amplitude change is the exponential e^{g t}
 *    itself, never linear-trend terms on the sine and cosine parts (those
 *    absorb frequency errors). Each signal is divided by its RMS in the
 *    window first, so that metres and radians weigh alike.
 *    Standard errors come from the Jacobian at the solution and the
 *    residual variance (s^2 (J^T J)^-1, white residuals assumed; residuals
 *    correlated in time make them optimistic), propagated to eta and xi to
 *    first order.
 * 3. Per window: V = mean ground speed, lambda = V / f, eta = A_y / A_psi
 *    (m/rad), xi = phi_y - phi_psi in [0, 360) deg (DESIGN.md section 3),
 *    damping ratio -g / (2 pi f), fit quality R^2 = 1 - SS_res / SS_osc
 *    (SS_osc: the sum of squares left after removing the trend terms
 *    alone), per signal and joint, W / (a_m^2 C_f,alpha a) of every tyre
 *    model at the window's lambda, eta, xi (ident_tyre_energy).
 *    A window containing any sample whose reason code is not 0, or whose
 *    mean speed is missing or below v_min_mps, is NOT usable: it is kept in
 *    the table with its reasons and excluded from events and verdict.
 * 4. Events: maximal runs of consecutive usable windows with the oscillation
 *    present (fit converged with f in the band, yaw amplitude >=
 *    min_amp_psi_rad, joint R^2 >= min_r2), at least min_event_windows
 *    long. Per event: medians and ranges of the window values; the growth
 *    rate of the envelope by a least-squares line through ln A_psi(t_mid)
 *    over the longest run of at least growth_min_windows of the event's
 *    windows whose residual RMS is <= growth_rms_tol (the exponential part
 *    of the envelope; onset and fade-out bend it), or over all the event's
 *    windows when no run qualifies; its standard error is the larger of the
 *    regression's and the one propagated from the windows' amplitude errors,
 *    times sqrt(window / hop) for the overlap. Standard error of a median:
 *    sqrt(pi / 2) median(se_i) / sqrt(n_eff), n_eff = event span / window
 *    length (overlapping windows are not independent); lambda's from f's
 *    alone (V taken as exact). xi's median and range are taken on the
 *    branch around the circular mean (the range may leave [0, 360)).
 * 5. Forced check: when wheel-rotation frequencies are given, a window is
 *    locked when |f - h F| <= lock_tol h F for a wheel's mean rotation
 *    frequency F over the window and h = 1..lock_harmonics; the event is
 *    forced when at least lock_fraction of its windows with wheel data are.
 * 6. Energy: ident_tyre_assess at the event's median lambda/a, eta/a, xi.
 * 7. Verdict of an event, tests in this order: forced (step 5); damped when
 *    growth <= growth_threshold_per_s; shimmy when the point is inside the
 *    reference model's circle (W > 0), else other. Recording: the first of
 *    shimmy > other > forced > damped present among its events, else none.
 */

/* Per-sample reason codes (bits; 0 = usable). */
enum {
    IDENT_CHAR_LATERAL_INVALID = 1u << 0, /* y_c not valid (e.g. clipped channel) */
    IDENT_CHAR_YAW_INVALID = 1u << 1,     /* psi not valid */
    IDENT_CHAR_UNRELIABLE = 1u << 2,      /* filter transient (record ends, gaps) */
    IDENT_CHAR_NO_SPEED = 1u << 3,        /* ground speed missing */
    IDENT_CHAR_NONFINITE = 1u << 4,       /* y_c, psi not finite (set internally) */
    IDENT_CHAR_LOW_SPEED = 1u << 5,       /* window mean speed < v_min (window only) */
    IDENT_CHAR_NO_A = 1u << 6,            /* tyre load: a per sample given, but no
                                             finite a > 0 in the window (window only) */
    IDENT_CHAR_N_REASONS = 7
};
/* Name of reason bit i (0..IDENT_CHAR_N_REASONS-1): "lateral_invalid",
 * "yaw_invalid", "unreliable", "no_speed", "nonfinite", "low_speed",
 * "no_contact_length"; NULL out of range. */
const char *ident_char_reason_name(unsigned bit_index);
/* The reason bits as text, names joined by '+' ("ok" for 0); always
 * NUL-terminated (truncated to len). */
void ident_char_reason_text(unsigned reasons, char *buf, size_t len);

/* ------------------------------------------- damped-sinusoid window fit -- */

typedef struct ident_dsfit ident_dsfit;

/* Fit settings (defaults by ident_dsfit_params_init). */
typedef struct ident_dsfit_params {
    double band_lo_hz, band_hi_hz; /* start search band, 0 < lo < hi < rate/2;
                                      default 5, 40 */
    double pad_factor;   /* zero padding of the start FFT, >= 1; default 8 */
    int trend;           /* per-signal nuisance terms: 0 none, 1 offset,
                            2 offset + slope, 3 offset + slope + curvature
                            (default: what a high-pass filter leaves of slow
                            motion is smooth over a window) */
    int max_iter;        /* Levenberg-Marquardt iterations >= 1; default 50 */
    double tol;          /* stop when the step in f is below tol f and in g
                            below tol 2 pi f; > 0, default 1e-10 */
} ident_dsfit_params;
void ident_dsfit_params_init(ident_dsfit_params *p);

/* One window's result. Amplitudes and phases are at t_mid (tau = 0). */
typedef struct ident_dsfit_result {
    int ok;              /* 1: converged, finite, f inside the band */
    int iterations;
    double f0_hz;        /* the spectral start value */
    double f_hz, g_per_s;
    double amp[2];       /* A_k, unit of signal k, >= 0 */
    double phase_rad[2]; /* phi_k in (-pi, pi] */
    double r2[2], r2_joint; /* fraction of oscillatory variance explained */
    double f_se_hz, g_se_per_s;
    double amp_se[2], phase_se_rad[2];
    double ratio, ratio_se;          /* A_0 / A_1 */
    double dphase_rad, dphase_se_rad; /* phi_0 - phi_1 in [0, 2 pi) */
} ident_dsfit_result;

/*
 * Makes a fitter for windows of n samples (>= 8) at rate_hz (> 0); the band
 * must lie inside (0, rate_hz / 2). p may be NULL (defaults). Allocates
 * everything (the start spectrum's FFTW plan through dsp_welch, buffers).
 */
shimmy_status ident_dsfit_create(size_t n, double rate_hz, const ident_dsfit_params *p,
                                 ident_dsfit **out, char *err, size_t errlen);
/*
 * Fits the two signals x0, x1 of n samples each, sample i at
 * t = t_mid + (i - (n - 1) / 2) / rate. Never allocates; a degenerate input
 * (non-finite samples, zero RMS, no convergence, f outside the band) gives
 * r->ok = 0 with the numbers that could be found (NAN otherwise).
 */
void ident_dsfit_execute(ident_dsfit *h, const double *x0, const double *x1,
                         ident_dsfit_result *r);
void ident_dsfit_destroy(ident_dsfit *h);

/* --------------------------------------------------- characteristics -- */

#define IDENT_CHAR_MAX_WHEELS 4
#define IDENT_CHAR_MAX_REASONS 12
#define IDENT_CHAR_REASON_LEN 320

/* Verdict vocabulary of DESIGN.md section 7. */
typedef enum ident_verdict {
    IDENT_VERDICT_NONE = 0,
    IDENT_VERDICT_DAMPED,
    IDENT_VERDICT_FORCED,
    IDENT_VERDICT_OTHER,
    IDENT_VERDICT_SHIMMY
} ident_verdict;
/* "none", "damped", "forced", "other", "shimmy"; NULL out of range. */
const char *ident_verdict_name(ident_verdict v);

/* Settings (ident_char_params_init sets the defaults given here). */
typedef struct ident_char_params {
    ident_dsfit_params fit;    /* band 5-40 Hz, also the f_dom search band */
    double window_cycles;      /* window length in periods of f_dom, >= 1; 4 */
    double hop_cycles;         /* hop in periods, > 0; 1 */
    double window_s, hop_s;    /* > 0: lengths in s instead (NAN: from cycles) */
    double f_dom_hz;           /* > 0: dominant frequency given (NAN: Welch) */
    double welch_segment_s;    /* f_dom Welch segment length (s), > 0; 2 */
    double v_min_mps;          /* lowest usable mean ground speed, > 0; 2 m/s */
    double min_amp_psi_rad;    /* oscillation present: yaw amplitude >= this;
                                  0.05 deg (quiet scenario: < 0.01 deg) */
    double min_r2;             /* and joint R^2 >= this, 0..1; 0.8 */
    size_t min_event_windows;  /* shortest event, >= 1; 3 */
    size_t growth_min_windows; /* shortest run for the envelope fit, >= 2; 5 */
    double growth_rms_tol;     /* ln-amplitude residual RMS of that run; 0.1 */
    double lock_tol;           /* forced: relative frequency match; 0.02 */
    int lock_harmonics;        /* forced: harmonics 1..n of the wheel
                                  rotation, 1..8; 2 */
    double lock_fraction;      /* forced: fraction of windows locked; 0.7 */
    double wheel_min_hz;       /* a wheel turning slower is not used; 0.5 */
    double growth_threshold_per_s; /* damped when growth <= this; -0.1 */
    ident_tyre_model reference;    /* verdict model; straight tangent */
    ident_tyre_params tyre;        /* a (> 0), sigma, t_p (m) and overrides;
                                      init: NAN (must be set). With a per
                                      sample (ident_char_input.a_m) tyre.a is
                                      the nominal a */
    ident_tyre_box box;            /* robustness box; default box */
    /* tyre load: with a per sample, each window (event) uses its own a,
     * and sigma (t_p) keeps the ratio tyre.sigma / tyre.a (tyre.t_p /
     * tyre.a) when sigma_follows_a (t_p_follows_a) is 1, else stays in m.
     * Default 1 (the thesis gives both as multiples of a). */
    int sigma_follows_a, t_p_follows_a;
} ident_char_params;
void ident_char_params_init(ident_char_params *p);

/*
 * The input: n uniform samples from t0_s at rate_hz. Arrays are borrowed
 * (not copied, not modified).
 *   y_c    contact-centre lateral displacement (m), n values
 *   psi    yaw angle (rad), n values
 *   v      ground speed (m/s), n values, NaN where unknown; NULL: none (error)
 *   reason per-sample reason bits (IDENT_CHAR_*), n values; NULL: all usable
 *   wheel_hz[w] rotation frequency Omega / 2 pi of wheel w (Hz), n values,
 *          NaN where unknown; n_wheels <= IDENT_CHAR_MAX_WHEELS (0: no check)
 *   a_m    tyre load: half contact length per sample (m), n values, NaN
 *          where unknown; NULL: p->tyre.a throughout. A window's a is the
 *          mean of its finite values (none: reason IDENT_CHAR_NO_A); an
 *          event's a the median of its windows'. lambda/a, eta/a, W and the
 *          circles use the window's (event's) a.
 */
typedef struct ident_char_input {
    size_t n;
    double t0_s, rate_hz;
    const double *y_c, *psi, *v;
    const unsigned char *reason;
    size_t n_wheels;
    const double *wheel_hz[IDENT_CHAR_MAX_WHEELS];
    const double *a_m; /* tyre load */
} ident_char_input;

/* One row of the characteristics table (DESIGN.md section 7). */
typedef struct ident_char_window {
    size_t i0, n;             /* first sample, sample count */
    double t_start_s, t_end_s, t_mid_s;
    double f_hz, v_mps, lambda_m, a_m, lambda_over_a;
    double amp_y_m, amp_psi_rad, eta_m, eta_over_a, xi_deg;
    double growth_per_s, damping_ratio;
    double w_over_a[IDENT_TYRE_N_MODELS]; /* W / (a_m^2 C_f,alpha a) */
    double f_se_hz, eta_se_m, xi_se_deg, growth_se_per_s, amp_psi_se_rad;
    double r2_y, r2_psi, r2;
    double f0_hz;             /* spectral start value */
    double wheel_hz[IDENT_CHAR_MAX_WHEELS]; /* mean over the window (NAN) */
    int locked_harmonic;      /* 0 none, else h of the first locked wheel */
    int locked_wheel;         /* that wheel, -1 none */
    int fit_ok;               /* converged, f in the band; else the fitted
                                 fields are NAN */
    int present;              /* oscillation present (thresholds met) */
    int usable;               /* reasons == 0 */
    unsigned reasons;         /* IDENT_CHAR_* bits found in the window */
    long event;               /* index into events, -1 none */
} ident_char_window;

/* Median, range and standard error of a quantity over an event. */
typedef struct ident_char_stat {
    double median, min, max, se; /* se: standard error of the median */
} ident_char_stat;

typedef struct ident_char_event {
    size_t first, last;       /* window indices (inclusive) */
    double t_start_s, t_end_s;
    ident_char_stat f_hz, v_mps, lambda_m, lambda_over_a, eta_m, eta_over_a, xi_deg,
        amp_y_m, amp_psi_rad;
    double a_m;               /* median of the windows' a (m) */
    double a_min_m, a_max_m;  /* tyre load: range of the windows' a (m) */
    double growth_per_s, growth_se_per_s;  /* envelope log-linear fit */
    double growth_t0_s, growth_t1_s;       /* span used for it (t_mid) */
    size_t growth_windows;
    double damping_ratio, damping_ratio_se; /* -g / (2 pi f_median) */
    int wheel_data;           /* windows with wheel data */
    double lock_fraction;     /* of those, the fraction locked (NAN: none) */
    int lock_harmonic;        /* most frequent locked harmonic (0 none) */
    ident_tyre_assessment assess[IDENT_TYRE_N_MODELS];
    ident_verdict verdict;
    size_t n_reasons;
    char reasons[IDENT_CHAR_MAX_REASONS][IDENT_CHAR_REASON_LEN];
} ident_char_event;

/* Caller-owned result (ident_char_result_init / _release). */
typedef struct ident_char_result {
    double f_dom_hz;            /* dominant frequency used for the windows */
    double window_s, hop_s;     /* as used */
    size_t window_n, hop_n;     /* in samples */
    size_t n_windows;
    ident_char_window *windows; /* owned */
    size_t n_events;
    ident_char_event *events;   /* owned */
    size_t n_usable, n_present; /* usable windows; usable and present */
    unsigned unusable_reasons;  /* union of the reasons of unusable windows */
    double max_amp_psi_quiet_rad; /* largest yaw amplitude of the usable
                                     windows outside events whose fit
                                     converged in the band (NAN: none): the
                                     margin to min_amp_psi_rad */
    size_t n_wheels;            /* wheel-speed signals given */
    ident_verdict verdict;
    size_t n_reasons;
    char reasons[IDENT_CHAR_MAX_REASONS][IDENT_CHAR_REASON_LEN];
} ident_char_result;

void ident_char_result_init(ident_char_result *r);
void ident_char_result_release(ident_char_result *r);

/*
 * The whole analysis (steps 1-7). out must be initialised; it is released
 * first. Errors (SHIMMY_ERR_INVALID, naming the parameter or input): invalid
 * parameters; no ground speed (v == NULL, or no finite sample of v); fewer
 * samples than one window.
 * A record without a usable window or event is not an error: verdict none,
 * with the reason in out->reasons.
 */
shimmy_status ident_char_analyse(const ident_char_input *in, const ident_char_params *p,
                                 ident_char_result *out, char *err, size_t errlen);

/* Validates p (message names the field). */
shimmy_status ident_char_params_check(const ident_char_params *p, double rate_hz,
                                      char *err, size_t errlen);

/*
 * The characteristics table as CSV (DESIGN.md section 7 columns in order,
 * W_<model> per model, then f_stderr_hz, eta_stderr_m, xi_stderr_deg,
 * growth_stderr_per_s, amp_psi_stderr_deg, r2_y, r2_psi, r2, f_start_hz
 * (spectral start of the fit), wheel_<i>_hz (i = 1..n_wheels: mean rotation
 * frequency), locked_harmonic (0: not locked), fit_ok, present, usable (0/1),
 * reason (ident_char_reason_text), event (1-based number, empty: none));
 * empty cells for NaN (a window whose fit did not converge to a frequency
 * in the band has no fitted numbers, only f_start_hz and the wheel and
 * reason columns). ident_char_write_csv writes it atomically to path ("-":
 * stdout).
 */
shimmy_status ident_char_write_csv_stream(const ident_char_result *r, FILE *fp);
shimmy_status ident_char_write_csv(const ident_char_result *r, const char *path,
                                   char *err, size_t errlen);

/*
 * The JSON summary of DESIGN.md section 7 (schema tests/schema/
 * summary.schema.json) as a jansson object (new reference, caller owns;
 * NULL when out of memory): version, verdict, reasons, settings
 * ("characteristics": every parameter of p), windows (counts), events[].
 * The caller adds "recording" and further settings (e.g. "motion").
 */
struct json_t;
struct json_t *ident_char_summary_json(const ident_char_result *r,
                                       const ident_char_params *p);

/* ====================================== end characteristics and verdict == */

/* ============================================================= tyre load == */
/*
 * a from the strut load (thesis section 6.1: "a may be calculated using the
 * measured (oil) pressure in the strut and the characteristics supplied by
 * the tyre manufacturer"). Per sample:
 *   F_strut = p A0                          gauge strut pressure p (Pa), or
 *   F_strut = P0 A0 (V0/(V0 - A0 s))^n - P_b A0   eq. 5.1, strut deflection s
 *                                           (m; s < 0, sensor offset or noise
 *                                           at full extension, taken as 0)
 *   F_z     = F_strut / wheels              per tyre: the load is shared
 *                                           equally; the strut's inclination
 *                                           and the unsprung weight are
 *                                           neglected
 *   delta   = F_z / c_z                     tyre deflection, the tyre's
 *                                           load-deflection taken as linear
 *   a       = r_a1 R0 (delta/R0 + r_a2 sqrt(delta/R0))   eq. 4.85 (r_a1 = 0.4,
 *                                           r_a2 = 2.25 for aircraft tyres)
 * NaN where the input is NaN, F_z <= 0 (no load: no contact patch), A0 s >=
 * V0 or delta >= 2 R0.
 */
#define IDENT_AMBIENT_PRESSURE_DEFAULT 101325.0 /* Pa, ISA sea level: P_b of
                                                   eq. 5.1 when not given */

typedef struct ident_tyre_load {
    double piston_area_m2; /* A0 (m^2) > 0 */
    unsigned wheels;       /* wheels sharing the strut load, >= 1 */
    double r0_m;           /* unloaded tyre radius R0 (m) > 0 */
    double cz_npm;         /* tyre vertical stiffness c_z (N/m) > 0 */
    double r_a1, r_a2;     /* eq. 4.85 coefficients > 0 (IDENT_TYRE_RA1_DEFAULT,
                              IDENT_TYRE_RA2_DEFAULT) */
    double p0_pa;          /* eq. 5.1 P0 (Pa, absolute) > 0; NAN: not given
                              (then only the pressure works) */
    double v0_m3;          /* eq. 5.1 V0 (m^3) > 0 */
    double n_poly;         /* eq. 5.1 n, 1..2 */
    double pb_pa;          /* eq. 5.1 P_b (Pa) >= 0 */
} ident_tyre_load;

/* Which strut inputs can give a (bits of ident_tyre_load_from_gear). */
enum {
    IDENT_TYRE_LOAD_PRESSURE = 1u,  /* tyre data, piston_area, a strut_pressure
                                       channel */
    IDENT_TYRE_LOAD_DEFLECTION = 2u /* tyre data, piston_area, the eq. 5.1
                                       constants, a strut_deflection channel */
};

/* The tyre-load data of a gear file into *out (eq. 4.85 defaults, P_b
 * default when absent); returns the IDENT_TYRE_LOAD_* bits the gear allows
 * (0: a cannot come from the strut load). */
unsigned ident_tyre_load_from_gear(const ingest_gear *gear, ident_tyre_load *out);

/* a (m) from the strut force F_strut (N) by the chain above; NAN when
 * F_strut is not finite, F_z <= 0 or delta >= 2 R0. L must be valid
 * (ident_tyre_load_series checks it). */
double ident_tyre_load_a(const ident_tyre_load *L, double f_strut_n);

/*
 * a_m[i] (m) for n samples from the gauge strut pressure (pressure_pa, Pa)
 * or, when pressure_pa is NULL, the strut deflection (deflection_m, m; needs
 * the eq. 5.1 constants). a_m: caller's, n values. Errors (SHIMMY_ERR_INVALID,
 * naming the field): invalid L, both inputs NULL, deflection without the
 * eq. 5.1 constants. *n_bad (may be NULL): samples with a finite input that
 * gave NaN.
 */
shimmy_status ident_tyre_load_series(const ident_tyre_load *L, const double *pressure_pa,
                                     const double *deflection_m, size_t n, double *a_m,
                                     size_t *n_bad, char *err, size_t errlen);

/* ========================================================= end tyre load == */

/* ======================================================= landing events == */
/*
 * Touchdown, lift-off and wheel spin-up from the operating channels (for the
 * report's figures 6.5-6.6; thesis section 6.1: the flight 228 landing
 * bounces, and the outboard wheel spins up only on the second contact).
 * Documented thresholds, all parameters:
 *  - On the ground by the strut: deflection > strut_threshold_m (deflection 0
 *    = fully extended, as the gear file's calibration makes it). Default
 *    2 mm: 10 x the 0.2 mm noise of the synthetic channels, a tenth of the
 *    smallest touchdown compression there (45 mm). A contact starts where
 *    the deflection rises through the threshold and ends (lift-off) where it
 *    falls back through it and stays below for min_air_s.
 *  - On the ground by a wheel: its rim speed 2 pi f R_e exceeds
 *    wheel_fraction x V (ground speed V > v_min_mps). Default 5 %.
 *  - Touchdown: the earlier of the strut's first contact and the first wheel
 *    on the ground. Both lag the physical first contact by the time the
 *    signal needs to rise to its threshold (15-30 ms in the synthetic
 *    landings, whose strut and wheels start with zero slope).
 *  - Spin-up of wheel k: the first time its rim speed reaches
 *    spinup_fraction x V (default 90 %).
 * Every condition must hold for hold_s (default 0.01 s) so that a single
 * noisy sample does not count; crossing times are interpolated linearly
 * between the two samples around the threshold.
 */

#define IDENT_LANDING_MAX_CONTACTS 4

typedef struct ident_landing_params {
    double strut_threshold_m; /* m, > 0; default 0.002 */
    double min_air_s;         /* s, >= 0; default 0.05 */
    double wheel_fraction;    /* 0 < f < spinup_fraction; default 0.05 */
    double spinup_fraction;   /* 0 < f <= 1; default 0.9 */
    double hold_s;            /* s, >= 0; default 0.01 */
    double v_min_mps;         /* m/s, > 0; default 2 */
} ident_landing_params;

void ident_landing_params_init(ident_landing_params *p);

/* Result (plain struct, no memory owned). Times in s; NAN = not found. */
typedef struct ident_landing {
    double t_touchdown_s;      /* first contact, NAN: none in the record */
    const char *touchdown_by;  /* static: "strut deflection", "wheel speed"
                                  or "" (none) */
    int on_ground_at_start;    /* 1: the record starts on the ground (a
                                  condition holds at the first sample) */
    size_t n_contacts;         /* strut contacts (bounces: more than one) */
    double t_contact_s[IDENT_LANDING_MAX_CONTACTS];
    double t_liftoff_s[IDENT_LANDING_MAX_CONTACTS]; /* NAN: stays down */
    size_t n_wheels;
    double t_spinup_s[IDENT_MOTION_MAX_WHEELS]; /* NAN: not in the record
                                  (or spun up from the start) */
} ident_landing;

/*
 * Finds the events above in n samples at times t_s (s, increasing, n >= 2):
 * strut_m deflection (m) or NULL, v_mps ground speed (m/s) or NULL,
 * wheel_hz[k] rotation frequency of wheel k (rev/s; n_wheels <=
 * IDENT_MOTION_MAX_WHEELS), rolling_radius_m R_e (m; NAN or <= 0: no wheel
 * checks). Non-finite samples never satisfy a condition. p may be NULL.
 * Errors: bad parameters, n < 2, too many wheels.
 */
shimmy_status ident_landing_events(const double *t_s, size_t n, const double *strut_m,
                                   const double *v_mps, const double *const *wheel_hz,
                                   size_t n_wheels, double rolling_radius_m,
                                   const ident_landing_params *p, ident_landing *out,
                                   char *err, size_t errlen);

/* The same on a motion (its strut_m, v_mps, wheel_hz). */
shimmy_status ident_landing_from_motion(const ident_motion *m, double rolling_radius_m,
                                        const ident_landing_params *p, ident_landing *out,
                                        char *err, size_t errlen);

/* =================================================== end landing events == */

/* ============================================================== analysis == */
/*
 * The whole identification in one call, as `shimmy identify` and `shimmy
 * analyse` run it: recording (converted by ingest_gear_apply) -> axle motion
 * (ident_motion_compute) -> characteristics, events, energy judgement and
 * verdict (ident_char_analyse), with the tyre parameters taken from the gear
 * file: a = [tyre] half_contact_length (required: the W = 0 circles are in
 * units of a); sigma = relaxation_length and t_p = pneumatic_trail, which
 * default to 3a and 0.5a, the values thesis section 6.1 assumes (figure
 * 2.15), with a note saying so.
 * Tyre load: without half_contact_length, a comes per sample from the strut
 * load (section "tyre load") when the gear file has the tyre data and the
 * piston area, and the motion has the strut pressure (recordings only) or
 * the strut deflection with the eq. 5.1 constants; pressure first. The
 * nominal a (settings) is the median over the record; sigma and t_p given
 * as multiples of a (or defaulted) follow each window's a, in metres they
 * stay. With both, the gear file's a is used and the strut load's a noted.
 */

/* Motion JSON-ready settings: every motion setting plus "notes" (new
 * reference, caller owns; NULL when out of memory). */
struct json_t *ident_motion_settings_json(const ident_motion *m);

typedef struct ident_analysis_params {
    ident_motion_params motion;  /* defaults of ident_motion_params_init */
    ident_char_params chr;       /* defaults of ident_char_params_init; its
                                    tyre a, sigma, t_p are filled from the
                                    gear file where NAN */
} ident_analysis_params;

void ident_analysis_params_init(ident_analysis_params *p);

#define IDENT_ANALYSIS_MAX_NOTES 8

/* Caller-owned result (ident_analysis_init / ident_analysis_release). */
typedef struct ident_analysis {
    int from_motion_file;        /* 1: motion read from a file, not computed */
    ident_motion motion;         /* the axle motion analysed */
    ident_char_params params;    /* characteristics parameters as used */
    ident_char_result result;    /* windows, events, verdict */
    size_t n_notes;              /* what was assumed (tyre defaults) */
    char notes[IDENT_ANALYSIS_MAX_NOTES][IDENT_MOTION_TEXT];
    /* tyre load */
    char a_source[IDENT_MOTION_TEXT]; /* where a came from: "gear file",
                                         "parameters", or "strut load: ..." */
    double *a_m;                 /* motion.n values: a per sample (m) when from
                                    the strut load, else NULL (owned) */
} ident_analysis;

void ident_analysis_init(ident_analysis *a);
void ident_analysis_release(ident_analysis *a);

/*
 * Motion from the recording, then the characteristics. rec must have been
 * converted with ingest_gear_apply(gear, rec). p may be NULL (defaults).
 * out must be initialised; it is released first. Errors: those of
 * ident_motion_compute and ident_char_analyse, a gear file without
 * [tyre] half_contact_length (nor the strut load data), and a gear file with neither a ground_speed
 * nor a wheel_speed channel (no wavelength, no energy judgement).
 */
shimmy_status ident_analysis_run(const ingest_recording *rec, const ingest_gear *gear,
                                 const ident_analysis_params *p, ident_analysis *out,
                                 char *err, size_t errlen);

/*
 * The characteristics of a motion already in out->motion (read from a motion
 * file with ident_motion_read into out->motion); sets from_motion_file.
 */
shimmy_status ident_analysis_run_motion(const ingest_gear *gear,
                                        const ident_analysis_params *p,
                                        ident_analysis *out, char *err, size_t errlen);

/*
 * The JSON summary of DESIGN.md section 7 (schema
 * tests/schema/summary.schema.json): ident_char_summary_json plus
 * "recording" (input path), "input_kind" ("recording" | "motion"), "gear"
 * (gear-file path), "notes", settings.motion, and
 * settings.characteristics.tyre.a_source (tyre load). New reference (caller
 * owns), NULL when out of memory.
 */
struct json_t *ident_analysis_summary_json(const ident_analysis *a, const char *input_path,
                                           const char *gear_path);

/* ========================================================== end analysis == */

#endif /* SHIMMY_IDENTIFY_H */
