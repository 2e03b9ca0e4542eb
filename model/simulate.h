/*
 * simulate.h - time-domain simulation of a gear model with its non-linear
 * elements (thesis chapter 5): `shimmy simulate --model`.
 *
 * The linear part is the gear model's first-order state space with the yaw
 * element opened (model_gear_ports, model/gear.h): dx/dt = A(V) x + B(V) u,
 * y = C(V) x + D(V) u with the inputs and outputs of MODEL_SIM_U_* and
 * MODEL_SIM_Y_*. The simulation closes the yaw element with the linear
 * stiffness and damping of the model, or with the non-linear elements of
 * model/nonlinear.h, and adds the tyre saturation and the disturbances.
 *
 * Integrator: GSL odeiv2, the embedded Runge-Kutta Prince-Dormand 8(9)
 * (rk8pd) with adaptive step control (absolute and relative tolerance on
 * every state), stepping to every output time (no interpolation between
 * steps), with event location on top: the element characteristics are
 * smooth between their switching surfaces (free-play edges |d_psi - x_d| =
 * a_fp, the preload edges |x_d| = x_p, the friction regularisation edges,
 * the saturation limit, the damper's zero-force point); a step that crosses
 * one is retried shorter by bisection on the step length until the crossing
 * is bracketed within event_tol_s, the solution continues from just past
 * the switch with the stepper reset. Pulses start and end exactly on step
 * boundaries. Why not an implicit method: the gear models are only mildly
 * stiff (the tyre's V/sigma and the structure's fastest modes, a few
 * hundred 1/s), so an explicit high-order method at 1e-9 relative tolerance
 * takes steps of the order of the output interval anyway; SUNDIALS (root
 * finding built in) would cost CI about 130 Debian packages.
 *
 * Speed: V(t) = V0 - decel t (decel >= 0; a landing roll); A, B, C, D are
 * taken affine in V (checked when the model is built at three speeds: the
 * straight tangent and every rational tyre model of model/ have V only as
 * a factor of their state equations, gyroscopic terms V / R_e likewise).
 */
#ifndef SHIMMY_MODEL_SIMULATE_H
#define SHIMMY_MODEL_SIMULATE_H

#include <stddef.h>

#include "common/common.h"
#include "ingest/ingest.h"
#include "model/nonlinear.h"

/* Inputs u of the opened state space (TEAM interface). */
enum {
    MODEL_SIM_U_YAW_MOMENT = 0, /* moment of the yaw element on the wheel axle (N m) */
    MODEL_SIM_U_TYRE_FORCE = 1, /* correction added to the linear tyre force (N) */
    MODEL_SIM_U_LAT_FORCE = 2,  /* external lateral force at the contact point (N) */
    MODEL_SIM_U_YAW_EXT = 3,    /* external yaw moment (N m) */
    MODEL_SIM_NU = 4
};
/* Outputs y. */
enum {
    MODEL_SIM_Y_DPSI = 0,   /* relative yaw across the element (rad) */
    MODEL_SIM_Y_DPSI_RATE,  /* its rate (rad/s) */
    MODEL_SIM_Y_TYRE_FORCE, /* linear tyre side force, all tyres (N) */
    MODEL_SIM_Y_YC,         /* y_c (m) */
    MODEL_SIM_Y_PSI,        /* psi (rad) */
    MODEL_SIM_Y_YC_RATE,    /* dy_c/dt (m/s) */
    MODEL_SIM_Y_PSI_RATE,   /* dpsi/dt (rad/s) */
    MODEL_SIM_Y_YAXLE,      /* y_axle (m) */
    MODEL_SIM_Y_ROLL,       /* roll (rad) */
    MODEL_SIM_NY = 9
};

#define MODEL_SIM_MAX_WHEELS 4

/*
 * The linear plant at one speed: the builder fills row-major A (n x n),
 * B (n x MODEL_SIM_NU), C (ny x n), D (ny x MODEL_SIM_NU); ny >=
 * MODEL_SIM_NY. acc_row[0..2] (when >= 0) are the output rows of
 * d2y_axle/dt2, d2psi/dt2 and d2roll/dt2 (C x + D u; model_gear_ports gives
 * them as y[9], y[10], y[11]); a row < 0 is derived instead: psi'' as the
 * derivative of the dpsi/dt output, C_6 dx/dt, y_axle'' as that of dy_c/dt
 * (models without roll, y_axle = y_c), roll'' as 0.
 */
typedef shimmy_status (*model_sim_build_fn)(void *ctx, double v_mps, double *a, double *b,
                                            double *c, double *d, char *err, size_t errlen);

typedef struct model_sim_plant {
    size_t n;                  /* states, >= 1 */
    size_t ny;                 /* outputs, >= MODEL_SIM_NY */
    model_sim_build_fn build;  /* the state space with the yaw element opened */
    void *ctx;
    double yaw_stiffness;      /* c_psi of the opened element (N m/rad), > 0 */
    double yaw_damping;        /* k_psi of the opened element (N m s/rad), >= 0 */
    size_t n_tyres;            /* tyres sharing the side force (saturation), >= 1 */
    double vertical_load_n;    /* F_z per tyre (N), NAN when the model has none */
    double rolling_radius_m;   /* R_e: wheel speed = ground speed / R_e (m), > 0 */
    double loaded_radius_m;    /* R (m), > 0 */
    size_t n_wheels;           /* 1..MODEL_SIM_MAX_WHEELS */
    double wheel_y_m[MODEL_SIM_MAX_WHEELS]; /* lateral position of each wheel (m):
                                  its ground speed is V - psi' y */
    int acc_row[3];
} model_sim_plant;

typedef enum model_sim_disturbance_kind {
    MODEL_SIM_DIST_NONE = 0,
    MODEL_SIM_DIST_YAW,          /* initial yaw angle of the wheel (rad) */
    MODEL_SIM_DIST_LAT_VELOCITY, /* initial lateral velocity (m/s) */
    MODEL_SIM_DIST_PULSE         /* lateral force pulse at the contact (N) */
} model_sim_disturbance_kind;

typedef struct model_sim_params {
    double v0_mps;          /* speed at t = 0 (m/s), > 0 */
    double decel_mps2;      /* deceleration (m/s^2), >= 0; V stays > 0 */
    double duration_s;      /* > 0 */
    double rate_hz;         /* output rate (Hz), > 0; default 2048 */
    model_sim_disturbance_kind disturbance;
    double disturbance_value; /* rad, m/s or N */
    double pulse_t0_s;      /* pulse start (s) */
    double pulse_width_s;   /* pulse length (s), > 0; default 0.01 */
    double rel_tol;         /* GSL relative tolerance, default 1e-9 */
    double abs_tol;         /* absolute tolerance (state units), default 1e-12 */
    double event_tol_s;     /* switch location, default 1e-9 s */
    size_t max_samples;     /* memory limit on output samples x channels;
                               default MODEL_SIM_MAX_VALUES */
    int linear_only;        /* 1: ignore the non-linear elements */
    const double *x0;       /* initial state (n values), or NULL: zero plus
                               the disturbance */
} model_sim_params;

/* 2^27 doubles = 1 GiB of output. */
#define MODEL_SIM_MAX_VALUES ((size_t)1 << 27)

void model_sim_params_init(model_sim_params *p);

/* Sensor to synthesise: reading = axis . (a + alpha x position). */
typedef struct model_sim_sensor {
    const char *name;     /* borrowed */
    double position_m[3]; /* gear frame */
    double axis[3];       /* unit vector */
} model_sim_sensor;

/* What a run gives, besides the recording: counts and the final state. */
typedef struct model_sim_stats {
    size_t steps, rejected, events, rhs_calls;
} model_sim_stats;

/*
 * Runs the simulation and appends to rec (initialised, empty) one time
 * base "time" at rate_hz from 0 to duration (both ends) and the channels
 *   y_c [m], psi [rad], ground_speed [m/s], wheel_1_speed .. [rad/s],
 *   y_axle [m], roll [rad], yaw_element_angle [rad], yaw_element_moment [N m],
 *   tyre_force [N], damper_angle [rad] (x_d, with a [nonlinear_damper]),
 * then one channel per sensor [m/s^2]. Accelerations a = (V'(t), y_axle'',
 * 0) and alpha = (roll'', 0, psi'') are exact derivatives of the state
 * (the linear small-angle model of testdata.h that identify/ inverts).
 * Errors: bad parameters, more than max_samples values ("... would write N
 * values, more than the limit M"), a builder failure, a model whose
 * matrices are not affine in V when decel > 0, the integrator failing.
 * stats may be NULL.
 */
shimmy_status model_sim_run(const model_sim_plant *plant, const model_nonlinear *nl,
                            const model_sim_params *p, const model_sim_sensor *sensors,
                            size_t n_sensors, ingest_recording *rec, model_sim_stats *stats,
                            char *err, size_t errlen);

/* --------------------------------------------- harmonic-balance sweep -- */

/*
 * The linearised closed loop at speed v for an element amplitude a_m (the
 * amplitude of d_psi, rad): every non-linear element replaced by its
 * describing function at a_m and the frequency of the least damped mode
 * (iterated to a fixed point, since eq. 5.7 and 5.19 depend on it); for
 * the damper in series, a_m is the damper's amplitude and the yaw element
 * gets the extra state x_d. Gives the least damped oscillatory mode's
 * damping ratio -Re/|lambda| and frequency (Hz). Tyre saturation is left
 * linear (amplitudes of interest stay below the friction limit).
 */
shimmy_status model_sim_linearised(const model_sim_plant *plant, const model_nonlinear *nl,
                                   double v_mps, double a_m, double *damping, double *freq_hz,
                                   char *err, size_t errlen);

/*
 * The least damping against amplitude (figure 5.27): model_sim_linearised at
 * n_points amplitudes evenly spaced over [a0, a1] (rad; 0 < a0 < a1,
 * n_points >= 2) into damping[] and freq_hz[] (caller's, n_points each), and
 * the predicted limit cycles where the least damping crosses zero, refined
 * by bisection: the first crossing from below (unstable to stable with
 * growing amplitude: a stable limit cycle, as free-play and the damper give)
 * and the first from above (stable to unstable: an unstable one, the
 * threshold amplitude friction gives: smaller disturbances decay, larger
 * grow); NAN when there is none in the range.
 */
typedef struct model_sim_cycles {
    double a_stable, f_stable;     /* rad, Hz */
    double a_unstable, f_unstable; /* rad, Hz */
} model_sim_cycles;
shimmy_status model_sim_limit_cycle(const model_sim_plant *plant, const model_nonlinear *nl,
                                    double v_mps, double a0, double a1, size_t n_points,
                                    double *damping, double *freq_hz, model_sim_cycles *out,
                                    char *err, size_t errlen);

/*
 * The linear closed loop's eigenvalues at v (the yaw element closed with
 * c_psi and k_psi, no non-linear element): n complex values as re/im
 * arrays (caller's, n each).
 */
shimmy_status model_sim_eigenvalues(const model_sim_plant *plant, double v_mps, double *re,
                                    double *im, char *err, size_t errlen);

/* ------------------------------------------------------ gear models -- */

struct model_gear;
/*
 * The plant of a gear model (model/gear.h): model_gear_ports with the yaw
 * element opened at every speed the run needs (pl->ctx borrows g, which
 * must outlive the plant); c_psi and, for the trailing wheel, k_psi close
 * it; twin-wheel gear: two tyres and wheels at y = +w (wheel 1) and -w,
 * R and R_e of eq. 3.10-3.13; trailing wheel: one wheel, R = R_e =
 * rolling_radius. v_mps: a speed the ports can be built at (checks them).
 */
shimmy_status model_sim_plant_from_gear(const struct model_gear *g, double v_mps,
                                        model_sim_plant *pl, char *err, size_t errlen);
/* The gear's linear shimmy damper (section 3.6, opened with the yaw element)
 * as the series element of nl; an error when nl has a [nonlinear_damper] too. */
shimmy_status model_sim_elements_for_gear(const struct model_gear *g, model_nonlinear *nl,
                                          char *err, size_t errlen);

#endif /* SHIMMY_MODEL_SIMULATE_H */
