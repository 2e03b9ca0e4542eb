/*
 * testdata.h - synthetic landing recordings with exact, known truth
 * (`shimmy simulate`). A scenario is a documented parameter set (the table in
 * scenarios.c, described in testdata/README.md); a seed varies it within
 * documented ranges. From a scenario the generator builds a recording (the
 * model of ingest.h), its gear file and a truth file.
 *
 * Motion is prescribed kinematically so that the truth is exact (DESIGN.md
 * section 3, gear frame: origin at the wheel-axle centre, x forward, y left,
 * z up; yaw psi about +z, roll phi about +x):
 *
 *   psi(t)    = A(t) sin(theta(t))
 *   y_c(t)    = eta A(t) sin(theta(t) + xi)          contact centre, road level
 *   phi(t)    = rho A(t) sin(theta(t) + zeta)         roll (rho = 0: none)
 *   y_axle(t) = y_c(t) - R phi(t)                     R = loaded radius
 *   A(t)      = A0 exp(g (t - t_ref)) w(t)            w = 1 on the interior
 *   theta'(t) = 2 pi f(t),  theta(t_ref) = theta0
 *   f(t)      = f0 + f1 (t - t_ref) + (df/2) tanh((t - t_f) / tau_f)
 *
 * w(t) rises from 0 to 1 between the event start and the interior start and
 * falls back between the interior end and the event end, with the septic
 * smootherstep S(u) = 35u^4 - 84u^5 + 70u^6 - 20u^7 (continuous acceleration
 * and jerk); on the
 * interior the envelope's growth rate is exactly g.
 *
 * Accelerometer readings follow the LINEAR SMALL-ANGLE rigid-body model that
 * the kinematics of identify/ inverts: for a sensor at r (gear frame) with
 * sensing axis n,
 *
 *   reading = n . (a + alpha x r),  a = (x_axle'' + V'(t), y_axle'' + y_ac'', 0),
 *                                   alpha = (phi'', 0, psi'')
 *
 * with V'(t) the aircraft's deceleration, y_ac the aircraft's low-frequency
 * (< 2 Hz) lateral motion and x_axle the fore-aft transients of the gear
 * (spin-up spring-back, runway bumps). No centripetal term omega x (omega x r),
 * no gravity component, no vertical motion. Derivatives are analytic.
 *
 * Ownership: testdata_scenario is a plain caller-owned struct without
 * pointers (fixed-size arrays), so it needs no release.
 */
#ifndef SHIMMY_TESTDATA_H
#define SHIMMY_TESTDATA_H

#include <stddef.h>
#include <stdint.h>

#include "common/common.h"
#include "ingest/ingest.h"

#define TESTDATA_NAME_MAX 32
#define TESTDATA_MAX_SENSORS 12
#define TESTDATA_MAX_WAVES 24     /* fore-aft transients */
#define TESTDATA_MAX_SINES 4      /* aircraft lateral motion components */
#define TESTDATA_MAX_BUMPS 24     /* strut-deflection bumps */
#define TESTDATA_MAX_DROPOUTS 4
#define TESTDATA_MAX_VARIED 16

/* Standard gravity (m/s^2): the `g` of accelerometer channels. */
#define TESTDATA_G0 9.80665

/* ------------------------------------------------------------ building blocks -- */

/* Smooth window: 0 before t_start_s and after t_end_s, 1 on the interior
 * [t_in_s, t_out_s], septic smootherstep edges (S above). Requires
 * t_start_s < t_in_s <= t_out_s < t_end_s. */
typedef struct testdata_window {
    double t_start_s, t_in_s, t_out_s, t_end_s;
} testdata_window;

/*
 * A windowed oscillation s(t) = amp exp(g (t - t_ref)) w(t) sin(theta(t)),
 * theta' = 2 pi f(t) with the frequency law of the file comment
 * (f0, f1, df, t_f, tau_f; tau_f > 0 whenever df != 0), theta(t_ref) = phase0.
 */
typedef struct testdata_wave {
    double amp;            /* envelope at t_ref (m or rad), >= 0 */
    double growth_per_s;   /* g (1/s): > 0 grows, < 0 decays */
    double t_ref_s;        /* reference time of envelope, phase and f1 */
    testdata_window win;
    double f0_hz;          /* frequency at t_ref without the tanh term (Hz) */
    double f1_hz_per_s;    /* linear drift (Hz/s) */
    double df_hz;          /* total change of the tanh term (Hz) */
    double t_f_s;          /* centre of the tanh term (s) */
    double tau_f_s;        /* time scale of the tanh term (s), > 0 */
    double phase0_rad;     /* theta(t_ref) (rad) */
} testdata_wave;

/* Value and first and second time derivatives. */
typedef struct testdata_kin {
    double v, d1, d2;
} testdata_kin;

/* Evaluates the envelope A(t) (and derivatives), theta(t) (value, theta',
 * theta'') and the wave itself, with an extra phase (rad) and a scale. */
void testdata_wave_envelope(const testdata_wave *w, double t, testdata_kin *out);
void testdata_wave_theta(const testdata_wave *w, double t, testdata_kin *out);
void testdata_wave_eval(const testdata_wave *w, double t, double phase_rad,
                        double scale, testdata_kin *out);
/* f(t) (Hz). */
double testdata_wave_frequency(const testdata_wave *w, double t);

/* A sinusoid amp sin(2 pi f t + phase). */
typedef struct testdata_sine {
    double amp;        /* m */
    double f_hz;       /* > 0 */
    double phase_rad;
} testdata_sine;

/* ------------------------------------------------------------------ scenario -- */

/* The lateral-yaw event: psi = the wave; y_c and phi from it (file comment). */
typedef struct testdata_event {
    int present;             /* 0: no oscillation (quiet) */
    testdata_wave yaw;       /* psi(t) (rad) */
    double eta_m;            /* |y_c| / |psi| (m per rad), >= 0 */
    double xi_deg;           /* phase lead of y_c over psi (deg), [0, 360) */
    double roll_ratio;       /* rho = |phi| / |psi| (rad/rad), >= 0 */
    double roll_phase_deg;   /* zeta: phase lead of phi over psi (deg) */
    int wheel_locked;        /* 1: f(t) = V(t) / (2 pi R_e) (forced, unbalance) */
} testdata_event;

/* Ground speed: V(t) = v_td - d1 (t - t_td) - (d2 - d1) [L(t) - L(t_td)],
 * L(t) = tau_b ln(1 + exp((t - t_b) / tau_b)): the deceleration rises
 * smoothly from d1 to d2 around t_b (lift dumpers, thrust reversers). */
typedef struct testdata_speed_law {
    double v_td_mps;       /* ground speed at the first touchdown (m/s) */
    double d1_mps2;        /* deceleration before t_b (m/s^2), >= 0 */
    double d2_mps2;        /* deceleration after t_b (m/s^2), >= 0 */
    double t_b_s;          /* centre of the change (s) */
    double tau_b_s;        /* its time scale (s), > 0 */
} testdata_speed_law;

/* Touchdown(s): first contact t_td1; with a bounce, lift-off t_lo1 and second
 * contact t_td2 (bounce = 0: one contact from t_td1 on). */
typedef struct testdata_landing {
    double t_td1_s;
    int bounce;
    double t_lo1_s, t_td2_s;
} testdata_landing;

/* Wheel spin-up: on a contact a wheel's angular velocity goes smoothly
 * (smootherstep over spinup_s) from its speed to fraction x V/R_e (first
 * contact) or V/R_e (second contact, or after one contact without bounce);
 * airborne it spins down as exp(-t / air_tau). Index 0 inboard, 1 outboard. */
typedef struct testdata_wheels {
    double first_fraction[2]; /* of V/R_e reached on the first contact, (0, 1] */
    double spinup_s[2];       /* spin-up duration (s), > 0 */
    double air_tau_s;         /* spin-down time constant airborne (s), > 0 */
} testdata_wheels;

/* A strut-deflection bump h sin^2(pi (t - t0) / duration) on [t0, t0 + duration]. */
typedef struct testdata_bump {
    double t0_s, duration_s, height_m;
} testdata_bump;

/*
 * Strut deflection s(t) (m): zero before the first contact and airborne;
 * on the ground the sum of the bumps, a settling term ext (smootherstep over
 * settle_s after the last contact), a drift term rise (1 + tanh((t - t_f) /
 * tau_f)) / 2 (tied to the frequency drift of flight228), and a lift-dumper
 * term dump x smootherstep over [t_dump, t_dump + dump_s].
 * Strut pressure: eq. 5.1, gauge pressure P = P0 (V0 / (V0 - A0 s))^n - P_b
 * (= F_s / A0).
 */
typedef struct testdata_strut {
    size_t n_bumps;
    testdata_bump bumps[TESTDATA_MAX_BUMPS];
    double ext_m, settle_s;
    double rise_m, t_f_s, tau_f_s;
    double dump_m, t_dump_s, dump_s;
    double p0_pa;      /* precharge pressure, absolute (Pa) */
    double pb_pa;      /* ambient pressure (Pa) */
    double a0_m2;      /* piston area (m^2) */
    double v0_m3;      /* initial gas volume (m^3) */
    double n_poly;     /* polytropic coefficient (1 isothermal, 1.1 open strut) */
} testdata_strut;

typedef enum testdata_quantity {
    TESTDATA_Q_ACCELERATION = 0,
    TESTDATA_Q_WHEEL_SPEED,
    TESTDATA_Q_GROUND_SPEED,
    TESTDATA_Q_STRUT_DEFLECTION,
    TESTDATA_Q_STRUT_PRESSURE
} testdata_quantity;

/* One recorded channel. Noise, bias and drift are in the channel's unit. */
typedef struct testdata_sensor {
    char name[TESTDATA_NAME_MAX];
    testdata_quantity quantity;
    double position_m[3];  /* acceleration: gear frame (m) */
    double axis[3];        /* acceleration: unit sensing direction */
    int wheel;             /* wheel speed: 0 inboard, 1 outboard */
    char unit[16];         /* as written: g, m/s^2, rad/s, rpm, m/s, kt, mm, bar */
    double si_per_unit;    /* 1 unit = si_per_unit SI units */
    double noise_sd;       /* white Gaussian noise, standard deviation */
    double bias;           /* constant offset */
    double drift_per_s;    /* bias drift: + drift (t - t_start) */
} testdata_sensor;

/* Amplifier clipping: from t_s on, the channel's samples are clamped to
 * [-level, +level] (in its unit). level (computed by the scenario) lies just
 * above everything the channel reads before t_s: the largest |clean reading|
 * before t_s + |bias| + |drift| (t_s - t_start) + 6 noise_sd; the growing
 * oscillation then saturates the amplifier from t_s on and the samples stick
 * at the extremes. */
typedef struct testdata_clip {
    int present;
    size_t sensor;
    double t_s;
    double level;
} testdata_clip;

/* A dropout: samples with t_start <= t < t_end are NaN. */
typedef struct testdata_dropout {
    size_t sensor;
    double t_start_s, t_end_s;
} testdata_dropout;

/* A parameter the seed varies: its realised value and range. */
typedef struct testdata_varied {
    char name[TESTDATA_NAME_MAX];
    double value, lo, hi;
} testdata_varied;

typedef struct testdata_scenario {
    char name[TESTDATA_NAME_MAX];
    uint64_t seed;               /* 0: the nominal set */
    const char *description;     /* static string */
    const char *expected_verdict;/* static: shimmy | damped | forced | none */
    double rate_hz;              /* sample rate (Hz), > 0 */
    double t_start_s, t_end_s;   /* recorded span (s) */
    double loaded_radius_m;      /* R */
    double rolling_radius_m;     /* R_e */
    double a_m, sigma_m, tp_m;   /* tyre: half contact length, relaxation
                                    length, pneumatic trail (m) */
    /* tyre load: written to the gear file (with the strut's piston area and
     * eq. 5.1 constants) when tyre_r0_m > 0, for a from the strut load */
    double tyre_r0_m;            /* unloaded radius R0 (m); 0: none */
    double tyre_cz_npm;          /* vertical stiffness c_z (N/m) */
    unsigned wheels_per_strut;   /* wheels sharing the strut load */
    testdata_event event;
    size_t n_waves;
    testdata_wave fore_aft[TESTDATA_MAX_WAVES]; /* x_axle(t) = sum (m) */
    size_t n_sines;
    testdata_sine lateral[TESTDATA_MAX_SINES];  /* y_ac(t) = sum (m), < 2 Hz */
    testdata_speed_law speed;
    testdata_landing landing;
    testdata_wheels wheels;
    testdata_strut strut;
    size_t n_sensors;
    testdata_sensor sensors[TESTDATA_MAX_SENSORS];
    int noise;                   /* 1: add noise, bias and drift */
    int faults;                  /* 1: apply clipping and dropouts */
    testdata_clip clip;
    size_t n_dropouts;
    testdata_dropout dropouts[TESTDATA_MAX_DROPOUTS];
    size_t n_varied;
    testdata_varied varied[TESTDATA_MAX_VARIED];
} testdata_scenario;

/* Names of the scenarios, NULL-terminated (static). */
const char *const *testdata_scenario_names(void);
/* One-line description of a scenario, NULL when unknown (static). */
const char *testdata_scenario_summary(const char *name);

/*
 * Builds scenario `name` with `seed` (0: nominal; otherwise each varied
 * parameter uniform in its documented range, drawn from the seed).
 * Unknown names are SHIMMY_ERR_NOT_FOUND with the list of names in err.
 */
shimmy_status testdata_scenario_make(const char *name, uint64_t seed,
                                     testdata_scenario *scn, char *err, size_t errlen);

/* Checks a (possibly edited) scenario: windows ordered, rate and span,
 * sensors; recomputes the clip level. */
shimmy_status testdata_scenario_check(testdata_scenario *scn, char *err, size_t errlen);

/* The value of varied parameter `name`, NAN when the scenario has none. */
double testdata_scenario_varied(const testdata_scenario *scn, const char *name);

/* -------------------------------------------------------------------- motion -- */

typedef struct testdata_motion {
    testdata_kin psi;        /* yaw (rad) */
    testdata_kin phi;        /* roll (rad) */
    testdata_kin y_c;        /* contact-centre lateral displacement (m) */
    testdata_kin y_axle;     /* axle-centre lateral displacement (m) */
    testdata_kin x_axle;     /* fore-aft transients of the gear (m) */
    testdata_kin y_aircraft; /* aircraft low-frequency lateral motion (m) */
    double ax_aircraft;      /* aircraft acceleration V'(t) (m/s^2, < 0 braking) */
} testdata_motion;

void testdata_motion_eval(const testdata_scenario *scn, double t, testdata_motion *m);

/* Frequency of the event f(t) (Hz) and wavelength V/f (m). */
double testdata_event_frequency(const testdata_scenario *scn, double t);
double testdata_event_wavelength(const testdata_scenario *scn, double t);

/* ------------------------------------------------------- operating conditions -- */

double testdata_ground_speed(const testdata_scenario *scn, double t);       /* m/s */
double testdata_ground_accel(const testdata_scenario *scn, double t);       /* m/s^2 */
double testdata_wheel_speed(const testdata_scenario *scn, int wheel, double t); /* rad/s */
double testdata_strut_deflection(const testdata_scenario *scn, double t);   /* m */
/* Eq. 5.1: gauge gas pressure (Pa) at deflection s (m), 0 <= s < V0/A0. */
double testdata_strut_pressure(const testdata_strut *strut, double s_m);
/* 1 when the gear is on the ground at t. */
int testdata_on_ground(const testdata_scenario *scn, double t);

/* ------------------------------------------------------------------- sensors -- */

/* Clean reading of sensor k at t in its unit (no noise, bias, faults). */
double testdata_sensor_clean(const testdata_scenario *scn, size_t k, double t);

/* ----------------------------------------------------------------- generator -- */

/*
 * Generates the recording (one uniform time base from t_start at rate_hz,
 * channels in sensor order, units as written) and fills the gear description
 * (time channel "time", radii, tyre, one entry per channel). rec and gear
 * must be initialised; gear may be NULL (recording only). On failure both
 * are released. scn is checked (testdata_scenario_check) on a copy first.
 */
shimmy_status testdata_generate(const testdata_scenario *scn, ingest_recording *rec,
                                ingest_gear *gear, char *err, size_t errlen);

/* Writes the truth file (JSON, keys documented in testdata/README.md). */
shimmy_status testdata_truth_write(const testdata_scenario *scn, const char *recording,
                                   const char *path, char *err, size_t errlen);

/*
 * Writes RECORDING (format CSV, MAT_V5 or MAT_V73), RECORDING's name with the
 * extension replaced by ".gear" and by ".truth.json". Each written atomically;
 * on failure the ones this call wrote are removed again.
 */
shimmy_status testdata_write(const testdata_scenario *scn, const char *path,
                             ingest_format format, char *err, size_t errlen);

/* The companion path: `path` with its extension replaced by `suffix`
 * (".gear", ".truth.json"). Owned string, NULL when out of memory. */
char *testdata_companion_path(const char *path, const char *suffix);

#endif /* SHIMMY_TESTDATA_H */
