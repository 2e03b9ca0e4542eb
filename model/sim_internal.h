/* sim_internal.h - shared between the simulation (simulate.c) and its
 * harmonic-balance linearisation (sim_linearise.c); not public. */
#ifndef SHIMMY_MODEL_SIM_INTERNAL_H
#define SHIMMY_MODEL_SIM_INTERNAL_H

#include "model/simulate.h"

#define SIM_MAX_STATES 64
#define SIM_MAX_OUTPUTS 32

/* The plant's matrices, affine in V: M(V) = a0 + V a1 (A, B, C, D packed
 * in that order, len doubles each); work holds M at speed v. */
typedef struct sim_mats {
    size_t n, ny, len;
    double *a0, *a1, *work; /* one allocation (a0) */
    double v;
    const double *a, *b, *c, *d; /* into work, valid after sim_mats_at */
} sim_mats;

shimmy_status sim_mats_build(const model_sim_plant *pl, double v_lo, double v_hi,
                             sim_mats *m, char *err, size_t errlen);
void sim_mats_at(sim_mats *m, double v);
void sim_mats_release(sim_mats *m);
double sim_row_dot(const double *row, const double *x, size_t n);

typedef struct sim_ctx {
    const model_sim_plant *plant;
    const model_nonlinear *nl;
    const model_sim_params *p;
    sim_mats *m;
    int freeplay, friction, damper, saturation, pulse_on;
    double f_max;       /* saturation: mu F_z n_tyres (N) */
    size_t rhs_calls;
} sim_ctx;

shimmy_status sim_ctx_setup(sim_ctx *c, const model_sim_plant *pl, const model_nonlinear *nl,
                            const model_sim_params *p, sim_mats *m, char *err,
                            size_t errlen);
void sim_inputs(sim_ctx *c, const double *z, double *u, double *xd_rate);
double sim_speed(const sim_ctx *c, double t);

#endif
