/*
 * model/tyre_params.h - tyre parameters from the tyre's load and data
 * (thesis section 4.6) and the strut force (section 5.1, eq. 5.1). Plain
 * formulas of numbers: no recordings, no files.
 *
 * Contents, in this order:
 *   1. contact length            model_tyre_half_contact_sh, model_tyre_half_contact
 *   2. stiffnesses               model_tyre_cornering_stiffness, model_tyre_lateral_stiffness
 *   3. relaxation length         model_tyre_relaxation_sh, _alsobrook, _string
 *   4. pneumatic trail           model_tyre_pneumatic_trail
 *   5. strut force               model_strut_force, model_strut_force_pressure
 */
#ifndef SHIMMY_MODEL_TYRE_PARAMS_H
#define SHIMMY_MODEL_TYRE_PARAMS_H

#include <stddef.h>

#include "common/common.h"

/*
 * Empirical formulas of thesis section 4.6 (Smiley and Horne, Alsobrook,
 * Besselink) and the strut force of section 5.1. All are dimensionally
 * homogeneous, so any consistent units work; the documentation uses SI.
 * delta: vertical tyre deflection (m, 0 <= delta < 2 R0), R0: unloaded tyre
 * radius (m, > 0), w_t: tyre width (m, > 0), p, p_r: inflation and rated
 * pressure (Pa, > 0). Each returns SHIMMY_ERR_INVALID naming the bad input.
 */
#define MODEL_TYRE_RA1_DEFAULT 0.4   /* eq. 4.85, aircraft tyres (fig. 4.33) */
#define MODEL_TYRE_RA2_DEFAULT 2.25
#define MODEL_TYRE_TRAIL_FACTOR_DEFAULT 0.8 /* t_p = 0.8 a (Smiley and Horne) */

/* Half contact length a (m), Smiley and Horne, eq. 4.83. */
shimmy_status model_tyre_half_contact_sh(double r0, double delta, double *a,
                                         char *err, size_t errlen);
/* Half contact length a (m), eq. 4.85: a = r_a1 R0 (d/R0 + r_a2 sqrt(d/R0));
 * r_a1, r_a2 > 0 (defaults above). */
shimmy_status model_tyre_half_contact(double r0, double delta, double r_a1,
                                      double r_a2, double *a, char *err, size_t errlen);
/* Cornering stiffness C_f,alpha (N/rad), Smiley and Horne, eq. 4.86. */
shimmy_status model_tyre_cornering_stiffness(double w_t, double p, double p_r,
                                             double r0, double delta, double *cfa,
                                             char *err, size_t errlen);
/* Relaxation length sigma (m), Smiley and Horne, eq. 4.88 (three ranges of
 * delta / 2R0). */
shimmy_status model_tyre_relaxation_sh(double w_t, double p, double p_r, double r0,
                                       double delta, double *sigma, char *err,
                                       size_t errlen);
/* Relaxation length sigma (m), Alsobrook, eq. 4.89; delta_max (m) > 0 is the
 * bottoming deflection, 0 <= delta <= delta_max. */
shimmy_status model_tyre_relaxation_alsobrook(double r0, double delta,
                                              double delta_max, double *sigma,
                                              char *err, size_t errlen);
/* Relaxation length sigma = C_f,alpha / c_v - a (m), stretched string,
 * eq. 4.90; cfa (N/rad) > 0, c_v (N/m) > 0, a (m) >= 0; the result must be > 0. */
shimmy_status model_tyre_relaxation_string(double cfa, double c_v, double a,
                                           double *sigma, char *err, size_t errlen);
/* Lateral stiffness c_v (N/m), Smiley and Horne, eq. 4.91;
 * 0 <= delta < w_t / 0.7 (the stiffness stays positive). */
shimmy_status model_tyre_lateral_stiffness(double w_t, double p, double p_r,
                                           double delta, double *c_v, char *err,
                                           size_t errlen);
/* Pneumatic trail t_p = factor a (m); factor default 0.8 (range 0.3-0.9 in
 * the measurements of figure 4.40). */
double model_tyre_pneumatic_trail(double a, double factor);

/*
 * Strut (shock absorber) spring force F_s (N) from deflection, eq. 5.1:
 *   F_s = P0 A0 (V0 / (V0 - A0 dl))^n - P_b A0
 * p0: precharge pressure (Pa, > 0), p_b: ambient pressure (Pa, >= 0),
 * a0: piston area (m^2, > 0), v0: initial air volume (m^3, > 0), dl: strut
 * deflection (m, >= 0 and A0 dl < V0), n: polytropic coefficient (1 slow
 * isothermal, about 1.1 open strut, 1.4 separated; valid 1 <= n <= 2).
 */
shimmy_status model_strut_force(double p0, double p_b, double a0, double v0,
                                double dl, double n, double *force, char *err,
                                size_t errlen);
/* Strut force from the measured gas pressure: F_s = (p - p_b) A0 (N), the
 * pressure term of eq. 5.1; p (Pa, absolute, >= 0; give p_b = 0 for gauge
 * pressure), p_b (Pa, >= 0), a0 (m^2, > 0). */
shimmy_status model_strut_force_pressure(double p, double p_b, double a0,
                                         double *force, char *err, size_t errlen);

#endif /* SHIMMY_MODEL_TYRE_PARAMS_H */
