/*
 * model/tyre_load.h - the half contact length a per sample from the strut
 * load (thesis section 6.1), by the chain strut force (eq. 5.1) -> tyre
 * load -> deflection -> a (eq. 4.85).
 *
 * Contents: model_tyre_load (the data), model_tyre_load_from_gear (from a
 * gear file), model_tyre_load_a (one value), model_tyre_load_series (a
 * recording's samples).
 */
#ifndef SHIMMY_MODEL_TYRE_LOAD_H
#define SHIMMY_MODEL_TYRE_LOAD_H

#include <stddef.h>

#include "common/common.h"
#include "ingest/ingest.h"
#include "model/tyre_params.h"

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
#define MODEL_AMBIENT_PRESSURE_DEFAULT 101325.0 /* Pa, ISA sea level: P_b of
                                                   eq. 5.1 when not given */

typedef struct model_tyre_load {
    double piston_area_m2; /* A0 (m^2) > 0 */
    unsigned wheels;       /* wheels sharing the strut load, >= 1 */
    double r0_m;           /* unloaded tyre radius R0 (m) > 0 */
    double cz_npm;         /* tyre vertical stiffness c_z (N/m) > 0 */
    double r_a1, r_a2;     /* eq. 4.85 coefficients > 0 (MODEL_TYRE_RA1_DEFAULT,
                              MODEL_TYRE_RA2_DEFAULT) */
    double p0_pa;          /* eq. 5.1 P0 (Pa, absolute) > 0; NAN: not given
                              (then only the pressure works) */
    double v0_m3;          /* eq. 5.1 V0 (m^3) > 0 */
    double n_poly;         /* eq. 5.1 n, 1..2 */
    double pb_pa;          /* eq. 5.1 P_b (Pa) >= 0 */
} model_tyre_load;

/* Which strut inputs can give a (bits of model_tyre_load_from_gear). */
enum {
    MODEL_TYRE_LOAD_PRESSURE = 1u,  /* tyre data, piston_area, a strut_pressure
                                       channel */
    MODEL_TYRE_LOAD_DEFLECTION = 2u /* tyre data, piston_area, the eq. 5.1
                                       constants, a strut_deflection channel */
};

/* The tyre-load data of a gear file into *out (eq. 4.85 defaults, P_b
 * default when absent); returns the MODEL_TYRE_LOAD_* bits the gear allows
 * (0: a cannot come from the strut load). */
unsigned model_tyre_load_from_gear(const ingest_gear *gear, model_tyre_load *out);

/* a (m) from the strut force F_strut (N) by the chain above; NAN when
 * F_strut is not finite, F_z <= 0 or delta >= 2 R0. L must be valid
 * (model_tyre_load_series checks it). */
double model_tyre_load_a(const model_tyre_load *L, double f_strut_n);

/*
 * a_m[i] (m) for n samples from the gauge strut pressure (pressure_pa, Pa)
 * or, when pressure_pa is NULL, the strut deflection (deflection_m, m; needs
 * the eq. 5.1 constants). a_m: caller's, n values. Errors (SHIMMY_ERR_INVALID,
 * naming the field): invalid L, both inputs NULL, deflection without the
 * eq. 5.1 constants. *n_bad (may be NULL): samples with a finite input that
 * gave NaN.
 */
shimmy_status model_tyre_load_series(const model_tyre_load *L, const double *pressure_pa,
                                     const double *deflection_m, size_t n, double *a_m,
                                     size_t *n_bad, char *err, size_t errlen);

#endif /* SHIMMY_MODEL_TYRE_LOAD_H */
