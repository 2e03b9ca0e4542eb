/*
 * nonlinear.h - the non-linear elements of a gear model (thesis chapter 5)
 * and their harmonic-balance linearisations (describing functions).
 *
 * Elements (each a section of the model file, DESIGN.md section 11; all
 * optional; README.md "Non-linear elements" documents the keys):
 *
 *   [freeplay]          free-play in yaw between the strut and the wheel axle
 *                       (figure 5.13): the yaw element's stiffness moment is
 *                       c_psi dz(d_psi), dz(x) = x - a_fp sgn(x) for |x| > a_fp,
 *                       0 inside the band. Its linear yaw damping stays.
 *   [friction]          Coulomb friction moment in yaw (section 5.4): M = -M_w
 *                       sgn(d_psi'), regularised as M_w sat(d_psi' / w_eps)
 *                       (linear below the regularisation rate w_eps).
 *   [nonlinear_damper]  the shimmy damper of section 5.6 (preloaded spring
 *                       F_s, figure 5.24, and velocity-squared damping, eq.
 *                       5.16) in series with the yaw stiffness c_psi: the
 *                       moment through the element is c_psi (d_psi - x_d) =
 *                       F_s(x_d) + k_l x_d' + k_q x_d' |x_d'|, x_d the
 *                       damper's rotation (regularised below w_d, below).
 *   [tyre_saturation]   the tyre's lateral force saturates at the friction
 *                       limit: F_applied = sat(F_linear, mu F_z n_tyres).
 *
 * d_psi is the relative yaw angle across the yaw element (rad). All values
 * are SI after reading: angles in rad, moments in N m, stiffnesses in
 * N m/rad, quadratic damping in N m s^2/rad^2, forces in N.
 *
 * Describing functions: the equivalent linear stiffness c_eq (eq. 5.13) and
 * damping k_eq (eq. 5.17) of an element's force F(x, x') for the motion
 * x = a_m sin(w t): c_eq = int F x dt / int x^2 dt, k_eq = int F x' dt /
 * int x'^2 dt over one period.
 */
#ifndef SHIMMY_MODEL_NONLINEAR_H
#define SHIMMY_MODEL_NONLINEAR_H

#include <stddef.h>

#include "common/common.h"

/* ------------------------------------------------- describing functions -- */

/*
 * Free-play (dead zone of half width a_fp, unit slope outside): the exact
 * describing function, the fraction of the spring's stiffness that acts at
 * amplitude a_m: N = 1 - (2/pi)(asin r + r sqrt(1 - r^2)), r = a_fp / a_m;
 * 0 for a_m <= a_fp. a_fp >= 0, a_m > 0 (same unit). 0.3910 at a_m = 2 a_fp.
 */
double model_df_freeplay(double a_m, double a_fp);
/* Grossmann's estimates (thesis eq. 5.3 and 5.4): 1 - r and 1 - r^2; 0 for
 * a_m <= a_fp. The thesis notes the true equivalent stiffness is lower. */
double model_df_freeplay_eq53(double a_m, double a_fp);
double model_df_freeplay_eq54(double a_m, double a_fp);

/* Coulomb friction F_w sgn(x') (eq. 5.7): k_eq = 4 F_w / (pi w a_m) =
 * 2 F_w / (pi^2 f a_m). F_w >= 0 (N or N m), a_m > 0, w > 0 (rad/s). */
double model_df_friction(double f_w, double a_m, double omega);

/* Preloaded piecewise-linear spring of figure 5.24: F_s(x) = c_1 x for |x| <=
 * x_p = F_p / c_1, sgn(x) (F_p + c_2 (|x| - x_p)) outside. Equivalent
 * stiffness (eq. 5.14 with theta_p of eq. 5.15) for a_m > x_p; c_1 for
 * a_m <= x_p. c_1 > 0, c_2 >= 0, F_p >= 0, a_m > 0. */
double model_df_preload_spring(double c_1, double c_2, double f_p, double a_m);
/* The spring's force F_s(x) itself. */
double model_preload_spring_force(double c_1, double c_2, double f_p, double x);

/* Velocity-squared damping k_q x' |x'| (eq. 5.16): k_eq = (8 / (3 pi)) a_m
 * k_q w = (16/3) a_m k_q f (eq. 5.19). */
double model_df_quadratic_damping(double k_q, double a_m, double omega);

/*
 * Direct numerical harmonic balance of an element force F(x, x') over
 * x = a_m sin(w t): c_eq (eq. 5.13) and k_eq (eq. 5.17) by the composite
 * midpoint rule on n_points points of one period (n_points >= 16; the error
 * of a force with kinks falls as 1/n_points^2). force(ctx, x, xdot).
 */
typedef double (*model_df_force_fn)(void *ctx, double x, double xdot);
void model_df_numeric(model_df_force_fn force, void *ctx, double a_m, double omega,
                      size_t n_points, double *c_eq, double *k_eq);

/* ----------------------------------------------------------- elements -- */

typedef struct model_freeplay {
    int present;
    double half_gap_rad;  /* a_fp (rad), > 0; key half_gap in degrees */
    unsigned line;        /* line of the section header (0: built in memory) */
} model_freeplay;

typedef struct model_friction {
    int present;
    double moment_nm;           /* M_w (N m), > 0; key moment */
    double regularisation_rps;  /* w_eps (rad/s), > 0; key regularisation_rate,
                                   default MODEL_FRICTION_REG_DEFAULT */
    unsigned line;
} model_friction;

typedef struct model_nl_damper {
    int present;
    double centre_stiffness;     /* c_1 (N m/rad), > 0 */
    double off_centre_stiffness; /* c_2 (N m/rad), >= 0, <= c_1 */
    double preload_nm;           /* F_p (N m), >= 0 */
    double quadratic_damping;    /* k_sd,q (N m s^2/rad^2), >= 0 */
    double linear_damping;       /* k_l (N m s/rad), >= 0, default 0; k_q + k_l > 0
                                    (the linear damper of section 3.6 is c_1 = c_2
                                    = c_sd, F_p = 0, k_q = 0, k_l = k_sd) */
    double regularisation_rps;   /* w_d (rad/s), > 0, default
                                    MODEL_DAMPER_REG_DEFAULT: below this damper
                                    rate the quadratic term is k_q w_d x_d'
                                    (continuous at w_d), which bounds the
                                    stiffness of the series node; key
                                    regularisation_rate */
    unsigned line;
} model_nl_damper;

typedef struct model_tyre_saturation {
    int present;
    double friction_coefficient; /* mu, > 0 */
    double vertical_load_n;      /* F_z per tyre (N), > 0; NAN: from [tyre]
                                    vertical_load (the gear model supplies it) */
    unsigned line;
} model_tyre_saturation;

typedef struct model_nonlinear {
    model_freeplay freeplay;
    model_friction friction;
    model_nl_damper damper;
    model_tyre_saturation saturation;
} model_nonlinear;

/* A linear shimmy damper (thesis section 3.6: c_sd in parallel with k_sd, in
 * series with the yaw stiffness) as the element above. */
void model_nl_damper_linear(model_nl_damper *d, double c_sd, double k_sd);

/* Default damper regularisation rate (rad/s): shimmy moves the damper at
 * tenths of a rad/s, so eq. 5.19 holds to a fraction of a per cent. */
#define MODEL_DAMPER_REG_DEFAULT 0.01

/* Default friction regularisation rate (rad/s): well below the yaw rates of
 * shimmy (a few rad/s at 0.5 deg and 13 Hz), so eq. 5.7 holds to about 1 %. */
#define MODEL_FRICTION_REG_DEFAULT 0.01

/* No element present. */
void model_nonlinear_init(model_nonlinear *nl);

/* 1 when `section` names one of the element sections above (a model-file
 * reader skips or forwards these). */
int model_nonlinear_is_section(const char *section);

/*
 * One key of an element section, for a model-file reader: returns SHIMMY_OK
 * when stored, SHIMMY_ERR_FORMAT / SHIMMY_ERR_INVALID with "path:line: [sec]
 * key: ..." for an unknown key, a duplicate, a bad number or a value out of
 * range (negative free-play among them); line 0 (a --set override, path its
 * label) gives "path: [sec] key: ...". section must satisfy
 * model_nonlinear_is_section. The first key of a section marks it present;
 * header_line is the section header's line (for later messages).
 */
shimmy_status model_nonlinear_key(model_nonlinear *nl, const char *path, unsigned line,
                                  unsigned header_line, const char *section,
                                  const char *key, const char *value, char *err,
                                  size_t errlen);
/* Marks a section present (a section header without keys). */
void model_nonlinear_section(model_nonlinear *nl, const char *section, unsigned line);

/*
 * After the file: checks every present section has its required keys
 * ("path:line: [nonlinear_damper]: missing key 'preload'") and converts
 * non-dimensional values to SI (force_ref_n, length_ref_m of eq. 1.1, t_ref =
 * 1 s; pass 1, 1 for an SI file): moments, stiffnesses per rad and quadratic
 * damping scale by F_ref R_ref, forces by F_ref; angles and rates are kept.
 */
shimmy_status model_nonlinear_finish(model_nonlinear *nl, const char *path,
                                     double force_ref_n, double length_ref_m, char *err,
                                     size_t errlen);

/*
 * Reads only the element sections (and the eq. 1.1 references of [model])
 * of a model file, ignoring every other section (model_gear_read reads
 * those and skips these): what a caller that reads the gear through the
 * gear-model reader uses for the elements. overrides[0..n) are `--set`
 * texts "section.key=value"; those for element sections replace or add
 * that key (in the file's units), the others are ignored here.
 */
shimmy_status model_nonlinear_read(const char *path, const char *const *overrides,
                                   size_t n_overrides, model_nonlinear *nl, char *err,
                                   size_t errlen);
/* 1 when a --set text "section.key=value" names an element section. */
int model_nonlinear_is_override(const char *text);

#endif /* SHIMMY_MODEL_NONLINEAR_H */
