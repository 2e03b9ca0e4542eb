/*
 * gear.h - the gear models of the seed thesis (chapters 2 and 3) and their
 * linear stability analysis: the model file (DESIGN.md section 11), the
 * first-order state space at a forward speed with the ports the time-domain
 * simulation needs, eigenvalues (LAPACKE dgeev), modes at road level, mode
 * tracking over a speed sweep, the threshold speed, the open-loop transfer
 * function of eq. 2.29-2.38 with its margins, and stability maps.
 *
 * Units: everything in a model_gear is SI (kg, m, s, N, rad) after reading;
 * a file in the thesis's non-dimensional units (eq. 1.1) is converted on
 * reading. Frame and signs: DESIGN.md section 3 (x forward, y left, z up,
 * yaw psi nose left positive, roll phi about +x; the mechanical trail e > 0
 * puts the wheel behind the swivel axis).
 *
 * Ownership: model_gear is caller-owned (model_gear_init/_release); the
 * matrices of model_gear_ss are owned by the struct (_init/_release).
 * Functions taking `char *err, size_t errlen` fill err on failure
 * (common/common.h).
 */
#ifndef SHIMMY_MODEL_GEAR_H
#define SHIMMY_MODEL_GEAR_H

#include <complex.h>
#include <stddef.h>

#include "common/common.h"
#include "model/tyre_statespace.h"

/* ======================================================= the model file == */

typedef enum model_gear_type {
    MODEL_GEAR_TRAILING_WHEEL = 0, /* eq. 2.3 (rigid support), 2.10, 2.26 */
    MODEL_GEAR_TWIN_WHEEL          /* section 3.1, eq. 3.1-3.13, options 3.5-3.7 */
} model_gear_type;

/*
 * A gear model in SI. Keys of the model file in brackets; NAN/0 defaults as
 * stated. Every length is in m, mass kg, inertia kg m^2, linear stiffness
 * N/m, rotational stiffness N m/rad, linear damping N s/m, rotational
 * damping N m s/rad, cornering stiffness N/rad, angles rad.
 */
typedef struct model_gear {
    model_gear_type type;
    char *path;            /* owned copy of the file's path (messages) */
    double ref_mass, ref_length, ref_force; /* eq. 1.1 references, or NAN (SI file) */
    int gyroscopic;        /* [model] gyroscopic = yes|no (default yes): no
                              leaves the wheels' polar inertia out (trailing
                              wheel: eq. 2.26; twin gear: its terms of eq. 3.2
                              and 3.3, section 3.3's "gyroscopic effects
                              excluded") */

    /* ---- trailing wheel, [structure] (eq. 2.3, 2.10, 2.26) ---- */
    double mass;           /* mass, m > 0 */
    double yaw_inertia;    /* yaw_inertia, I_z >= 0 about the c.g. */
    double polar_inertia;  /* wheel_polar_inertia, I_p >= 0 (default 0) */
    double rolling_radius; /* rolling_radius, R_e > 0 (default 1 R_ref or 1 m) */
    double gear_length;    /* gear_length, l > 0 or inf (default inf: no
                              gyroscopic coupling) */
    double lateral_damping;/* lateral_damping, k_y >= 0 (default 0) */
    double yaw_damping;    /* yaw_damping, k_psi >= 0 (default 0) */

    /* ---- shared [structure] keys ---- */
    double e;              /* mechanical_trail, e (any sign) */
    double q;              /* cg_offset, q: c.g. behind the wheel centre
                              (trailing wheel) / of the axle mass (twin) */
    double c_y;            /* lateral_stiffness > 0; trailing wheel: inf =
                              rigid support (eq. 2.3) */
    double c_psi;          /* yaw_stiffness >= 0 */

    /* ---- twin-wheel gear, [structure] (table 3.1 names) ---- */
    double m_s, m_a, m_w;  /* strut_mass, axle_mass, wheel_mass (each wheel) */
    double I_a, I_w, I_p;  /* axle_inertia, wheel_diametral_inertia,
                              wheel_polar_inertia (each wheel) */
    double kappa_m;        /* modal_damping in [0, 1) (eq. 3.7-3.9) */
    double l;              /* gear_length > 0 */
    double w;              /* half_track > 0 */
    double theta;          /* cant_angle (file: degrees; here rad) */
    double c_phi;          /* roll_stiffness > 0 */
    /* options (sections 3.5-3.7), all default 0 = absent */
    double m_b, q_b;       /* bob_mass, bob_offset: rigid on the trail at q_b
                              behind the strut centre line (negative: in front) */
    double m_t, q_t, c_t, k_t; /* tuned_mass, tuned_offset, tuned_stiffness,
                              tuned_damping: a lateral degree of freedom on a
                              spring-damper at q_t (eq. 3.14) */
    double c_sd, k_sd;     /* damper_stiffness, damper_damping: the linear
                              shimmy damper in series with c_psi (section
                              3.6); k_sd > 0 enables it */
    double c_a;            /* corotating_stiffness: torsion shaft between the
                              wheels (eq. 3.15-3.16); > 0 enables it */

    /* ---- [tyre] ---- */
    int tyre_model;        /* model: a tyre-model id of model_tyre_ss (default
                              straight_tangent) */
    double a, t_p, sigma;  /* half_contact_length > 0, pneumatic_trail >= 0,
                              relaxation_length > 0 */
    double cfa;            /* cornering_stiffness > 0, per tyre */
    double R0;             /* unloaded_radius > 0 (twin) */
    double dre_ddelta;     /* rolling_radius_slope dR_e/d delta (twin) */
    double c_z;            /* vertical_stiffness > 0 (twin) */
    double F_z;            /* vertical_load >= 0 per tyre (twin) */
    double R, R_e;         /* derived (twin): loaded radius R = R0 - F_z/c_z
                              (eq. 3.10-3.11), R_e = R0 + dR_e/d delta *
                              delta (eq. 3.13 with the slope -1/3) */
} model_gear;

void model_gear_init(model_gear *g);
void model_gear_release(model_gear *g);

/*
 * Reads a model file. overrides[0..n_overrides) are "section.key=value"
 * strings applied as if they replaced (or added) that line (--set); their
 * errors name "--set section.key". Errors (SHIMMY_ERR_FORMAT, message
 * "file:line: ..."): syntax, unknown section or key, a key given twice,
 * a value that is not a number (or yes/no, a model name), a missing required
 * key, eq. 1.1 violated, a value out of range (negative mass ...). The
 * sections of the non-linear elements (model/nonlinear.h: [freeplay],
 * [friction], [nonlinear_damper], [tyre_saturation]) are skipped here, as
 * are --set overrides of their keys: model_nonlinear_read checks them.
 */
shimmy_status model_gear_read(const char *path, const char *const *overrides,
                              size_t n_overrides, model_gear *g, char *err, size_t errlen);

/* Same from a string (tests, bundled models); `name` stands for the path in
 * messages. */
shimmy_status model_gear_read_string(const char *text, const char *name,
                                     const char *const *overrides, size_t n_overrides,
                                     model_gear *g, char *err, size_t errlen);

/*
 * One key of a read model as a double in SI (`section.key`, e.g.
 * "structure.yaw_stiffness"), and setting it (SI) with the derived
 * quantities (R, R_e) updated: used by stability maps. Returns
 * SHIMMY_ERR_NOT_FOUND for an unknown name.
 */
shimmy_status model_gear_param_get(const model_gear *g, const char *name, double *si);
shimmy_status model_gear_param_set(model_gear *g, const char *name, double si, char *err,
                                   size_t errlen);
/* The SI value of a value written in the file's units for key `name`
 * (non-dimensional files: multiplied by the reference of its dimension;
 * cant_angle: degrees to rad). */
shimmy_status model_gear_param_to_si(const model_gear *g, const char *name, double v,
                                     double *si);

/* Reference speed R_ref / t_ref (m/s) of a non-dimensional model, 1 for SI. */
double model_gear_speed_ref(const model_gear *g);

/* ======================================================== state space == */

/*
 * Ports of the linear gear at speed V (INTERFACE of the simulation):
 *   dx/dt = A x + B u,  y = C x + D u.
 *
 * State order (n = 2 nd + ne + nt):
 *   x[0 .. nd)          du/dt, the structural velocities
 *   x[nd .. 2nd)        u, the structural coordinates:
 *        trailing wheel, rigid support (eq. 2.3):  u = (psi)
 *        trailing wheel, lateral flexibility (2.10): u = (y, psi), y of the c.g.
 *        twin-wheel gear (3.1): u = (y_a, phi_a, psi_a) [, y_t tuned mass]
 *   x[2nd .. 2nd+ne)    first-order structural states: the shimmy damper's
 *                       node angle (rad), the co-rotating shaft twist
 *                       eps_a (rad, eq. 3.15)
 *   x[2nd+ne .. n)      the tyre states (model_tyre_ss; straight tangent:
 *                       the deformation angle alpha', eq. 2.1)
 * (The thesis's orders (eq. 2.3, 2.10, 2.32, 3.1) are these.)
 *
 * Inputs (nu = MODEL_GEAR_NU):
 *   u[0] moment of the yaw element between strut and wheel axle (N m) on the
 *        yaw coordinate; the linear element (c_psi, k_psi, the shimmy damper)
 *        is left out of A when open_yaw_element is set
 *   u[1] lateral force correction added to the linear tyre side force of all
 *        tyres (N), applied where that force acts (t_p behind the contact
 *        centre, so it adds the moment -t_p u[1])
 *   u[2] external lateral force at the contact centre (N)
 *   u[3] external yaw moment about the vertical (N m)
 * Outputs (ny = MODEL_GEAR_NY):
 *   y[0]  relative yaw angle across the yaw element (rad): psi (trailing
 *         wheel), psi_a (twin-wheel gear; the strut top does not yaw)
 *   y[1]  its rate (rad/s)
 *   y[2]  linear tyre side force, all tyres (N)
 *   y[3]  y_c, lateral displacement of the contact centre at road level (m)
 *   y[4]  psi, yaw angle of the wheel plane about the vertical (rad)
 *   y[5]  dy_c/dt (m/s)
 *   y[6]  dpsi/dt (rad/s)
 *   y[7]  y_axle, lateral displacement of the wheel-axle centre (m)
 *   y[8]  roll angle of the wheel axle (rad; 0 for the trailing wheel)
 *   y[9]  d2y_axle/dt2 (m/s^2)
 *   y[10] d2psi/dt2 of the wheel plane (rad/s^2)
 *   y[11] d2phi/dt2 of the axle (rad/s^2)
 *   y[12] linear self-aligning moment, all tyres (N m)
 * A wheel centre at lateral offset +-w (twin gear) then has the lateral
 * acceleration y[9] (minus R_w y[11] below the axle line: none, the centres
 * are on it) and the longitudinal acceleration -+w y[10] (cos theta).
 */
#define MODEL_GEAR_NU 4
#define MODEL_GEAR_NY 13
#define MODEL_GEAR_MAX_N 40

typedef struct model_gear_ss {
    size_t n, nu, ny;   /* states, inputs (4), outputs (13) */
    size_t nd, ne, nt;  /* structural coordinates, first-order structural
                           states, tyre states */
    double *A;          /* [n * n] row-major */
    double *B;          /* [n * nu] */
    double *C;          /* [ny * n] */
    double *D;          /* [ny * nu] */
    double v_mps;       /* speed used */
} model_gear_ss;

void model_gear_ss_init(model_gear_ss *p);
void model_gear_ss_release(model_gear_ss *p);

/* Flags of model_gear_ss_build. */
enum {
    MODEL_GEAR_OPEN_YAW_ELEMENT = 1u << 0, /* no linear yaw element in A */
    MODEL_GEAR_NO_TYRE_FORCES = 1u << 1    /* structure only: the tyre forces
                                              do not act (open loop, 2.5) */
};

/*
 * Builds the ports at v_mps (>= 0; 0 only with MODEL_GEAR_NO_TYRE_FORCES or
 * a model without the tyre states' 1/V: the tyre states need V > 0).
 * SHIMMY_ERR_INVALID for a bad speed, SHIMMY_ERR_NUMERIC for a singular
 * mass matrix, SHIMMY_ERR_NOMEM. out is released first.
 */
shimmy_status model_gear_ss_build(const model_gear *g, double v_mps, unsigned flags,
                                     model_gear_ss *out, char *err, size_t errlen);

/*
 * The structure alone at speed v_mps (the rotation of the wheels enters the
 * gyroscopic terms): nd coordinates (see the state order), M, K (damping:
 * gyroscopic + modal/viscous), Cs (stiffness) as nd x nd row-major arrays of
 * MODEL_GEAR_MAX_ND^2 doubles, with the linear yaw element included (the
 * shimmy damper's series node and the co-rotating shaft are first-order
 * states, not here). gy, gp: y_c = gy . u, psi = gp . u (contact kinematics);
 * n_tyres: 1 or 2.
 */
#define MODEL_GEAR_MAX_ND 4
typedef struct model_gear_structure {
    size_t nd;
    double M[MODEL_GEAR_MAX_ND * MODEL_GEAR_MAX_ND];
    double K[MODEL_GEAR_MAX_ND * MODEL_GEAR_MAX_ND];
    double Cs[MODEL_GEAR_MAX_ND * MODEL_GEAR_MAX_ND];
    double gy[MODEL_GEAR_MAX_ND], gp[MODEL_GEAR_MAX_ND], ga[MODEL_GEAR_MAX_ND],
        gr[MODEL_GEAR_MAX_ND];  /* y_c, psi, y_axle, roll */
    size_t i_yaw;           /* the yaw coordinate */
    double yaw_c, yaw_k;    /* linear yaw element in Cs, K at (i_yaw, i_yaw) */
    int n_tyres;
} model_gear_structure;
shimmy_status model_gear_structure_build(const model_gear *g, double v_mps,
                                         model_gear_structure *s, char *err, size_t errlen);

/* The INTERFACE's name: model_gear_ss_build with only the open-yaw flag. */
shimmy_status model_gear_ports(const model_gear *g, double v_mps, int open_yaw_element,
                               model_gear_ss *out, char *err, size_t errlen);

/* Names of the inputs and outputs ("yaw_element_moment_nm", ...), static. */
const char *model_gear_input_name(size_t i);
const char *model_gear_output_name(size_t i);

/* ========================================================== eigen-analysis == */

/* One eigenvalue (Im >= 0) with its mode at road level. */
typedef struct model_gear_mode {
    double re, im;        /* 1/s, rad/s */
    double freq_hz;       /* im / 2 pi (damped frequency, tables 2.1-2.3) */
    double damping;       /* -re / |lambda| */
    double eta_m;         /* |Y_c / Psi| of the mode (m per rad), NAN when
                             not oscillatory or psi does not move */
    double xi_deg;        /* phase lead of y_c over psi, [0, 360), or NAN */
    double wavelength_m;  /* 2 pi V / im, or NAN */
    double complex vec[MODEL_GEAR_MAX_N]; /* eigenvector, unit 2-norm,
                                            phase so that the largest entry is
                                            real positive (mode tracking) */
} model_gear_mode;

/*
 * Eigenvalues of A (dgeev) of the closed-loop gear at v_mps, those with
 * Im >= 0 (one of each conjugate pair): the oscillatory modes by increasing
 * frequency, then the real eigenvalues by decreasing real part. *n_modes receives the
 * count (<= MODEL_GEAR_MAX_N). Allocation-free apart from the ports.
 */
shimmy_status model_gear_modes(const model_gear *g, double v_mps, model_gear_mode *modes,
                               size_t *n_modes, char *err, size_t errlen);

/* Eigenvalues of any n x n row-major matrix A (n <= MODEL_GEAR_MAX_N) with
 * right eigenvectors (dgeev); re, im [n]; vecs [n * n] column j = vector j
 * (complex), may be NULL. */
shimmy_status model_eig(const double *A, size_t n, double *re, double *im,
                        double complex *vecs, char *err, size_t errlen);

/* Largest real part of the eigenvalues at v_mps (1/s): > 0 unstable. */
shimmy_status model_gear_max_real(const model_gear *g, double v_mps, double *max_re,
                                  char *err, size_t errlen);

/* Modal assurance criterion |a^H b|^2 / (|a|^2 |b|^2) in [0, 1]. */
double model_mac(const double complex *a, const double complex *b, size_t n);

/*
 * A sweep over speeds with tracked modes: every eigenvalue (conjugates
 * included, so that a real pair turning complex keeps the count) is a
 * branch; row i (speed v[i]) holds n_modes = n branches, and branch k of row
 * i+1 is the eigenvalue that best continues branch k of row i: largest MAC of
 * the eigenvectors minus 0.1 x the eigenvalue distance relative to |lambda|
 * (greedy assignment), so a mode keeps its number through a frequency
 * crossing. Branches are numbered at the first speed: oscillatory (Im > 0) by
 * increasing frequency, then real ones by decreasing real part, then the
 * conjugates (Im < 0). Users show the entries with Im >= 0.
 */
typedef struct model_gear_sweep {
    size_t n_speeds, n_modes;
    double *v_mps;          /* [n_speeds] */
    model_gear_mode *modes; /* [n_speeds * n_modes], row-major */
} model_gear_sweep;

void model_gear_sweep_init(model_gear_sweep *s);
void model_gear_sweep_release(model_gear_sweep *s);
shimmy_status model_gear_sweep_run(const model_gear *g, const double *v_mps, size_t n,
                                   model_gear_sweep *out, char *err, size_t errlen);

/*
 * The lowest speed in [v0, v1] at which max real part crosses zero from
 * below (scan on n_scan points, then bisection to tol_mps), or NAN in
 * *v_threshold when the gear is stable (or unstable) over the whole range.
 * *unstable_at_v0 tells which.
 */
shimmy_status model_gear_threshold(const model_gear *g, double v0, double v1, size_t n_scan,
                                   double tol_mps, double *v_threshold, int *unstable_at_v0,
                                   char *err, size_t errlen);

/* ================================================= open loop (2.29-2.38) == */

/*
 * Open-loop transfer function H(jw) = -H_lg(jw) H_tyre(jw) (eq. 2.38) at
 * speed v_mps for f_hz[0..n): the loop is cut at the tyres' side force:
 * H_lg is from the side force of all tyres (acting at t_p behind the
 * contact centre) to alpha_1 = psi - a dpsi/dt / V - dy_c/dt / V (eq. 2.28),
 * H_tyre = n_tyres C_f,alpha / (sigma/V s + 1) (eq. 2.29, straight tangent;
 * other models: F_y over alpha_1 of their state space at phi = 0 is not a
 * single-input loop, so they are refused with SHIMMY_ERR_UNSUPPORTED).
 */
shimmy_status model_gear_open_loop(const model_gear *g, double v_mps, const double *f_hz,
                                   size_t n, double complex *h, char *err, size_t errlen);
/* The same at complex s (1/s): a closed-loop eigenvalue lambda of the gear
 * gives H(lambda) = -1 (the loop's characteristic equation). */
shimmy_status model_gear_open_loop_s(const model_gear *g, double v_mps,
                                     const double complex *s_per_s, size_t n, double complex *h,
                                     char *err, size_t errlen);

/*
 * Margins of an open-loop response sampled on increasing frequencies
 * (phase unwrapped along them): the gain margin -20 log10 |H| (dB) at each
 * crossing of -180 deg (mod 360), the smallest one (< 0: |H| > 1 there, the
 * loop encircles (-1, 0): unstable, as in figures 2.28-2.29); the phase
 * margin 180 - |arg H| (deg, >= 0) at each |H| = 1 crossing, the smallest
 * (the phase distance to -180 deg; its sign is no verdict, the gain margin's
 * is). NAN when there is no such crossing.
 */
typedef struct model_margins {
    double gain_margin_db;   /* > 0: stable side */
    double gain_freq_hz;
    double phase_margin_deg; /* > 0: stable side */
    double phase_freq_hz;
} model_margins;
void model_margins_compute(const double *f_hz, const double complex *h, size_t n,
                           model_margins *m);

/* ===================================================== stability maps == */

/*
 * Stability map over two parameters at speed v_mps (figures 2.10, 3.6):
 * for every p1[i] (i < n1) and p2[j] (j < n2), both in SI, the gear with
 * `name1` = p1[i] and `name2` = p2[j] (section.key, model_gear_param_set) is
 * analysed; max_re[i * n2 + j] receives the largest real part (1/s, > 0:
 * unstable) and least_damping[i * n2 + j] (may be NULL) the damping ratio of
 * the least damped oscillatory mode (1 when there is none). g is not changed.
 */
shimmy_status model_gear_map(const model_gear *g, double v_mps, const char *name1,
                             const double *p1, size_t n1, const char *name2, const double *p2,
                             size_t n2, double *max_re, double *least_damping, char *err,
                             size_t errlen);

#endif /* SHIMMY_MODEL_GEAR_H */
