/*
 * identify/landing.h - touchdown, lift-off and wheel spin-up from the
 * operating channels (strut deflection, ground and wheel speeds).
 *
 * Contents: ident_landing_params (thresholds, documented with their
 * reasons), ident_landing_events (plain arrays), ident_landing_from_motion.
 * ident_landing is a plain struct (no memory owned).
 */
#ifndef SHIMMY_IDENTIFY_LANDING_H
#define SHIMMY_IDENTIFY_LANDING_H

#include <stddef.h>

#include "common/common.h"
#include "identify/motion.h"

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

/* The fields of ident_landing_params as rows (common/params.h): key (the
 * summary's landing.settings key), unit, range, help. The landing check,
 * the summary's settings and the report's settings list read them. */
extern const shimmy_param ident_landing_params_table[];
extern const size_t ident_landing_params_table_n;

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

#endif /* SHIMMY_IDENTIFY_LANDING_H */
