/* sim_fixture.h - a trailing wheel on a rigid support (thesis eq. 2.3, straight
 * tangent tyre) written out by hand in the ports form of model/simulate.h, as
 * an oracle independent of the gear-model code: states x = (psi', psi,
 * alpha'), the yaw element (c_psi, k_psi) opened. */
#ifndef SHIMMY_TESTS_SIM_FIXTURE_H
#define SHIMMY_TESTS_SIM_FIXTURE_H

#include <string.h>

#include "model/simulate.h"

typedef struct tw_params {
    double inertia, c_psi, k_psi, cfa, e, a, sigma, t_p;
} tw_params;

static shimmy_status tw_build(void *ctx, double v, double *a, double *b, double *c, double *d,
                              char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    const tw_params *p = ctx;
    const size_t n = 3;
    (void)d;
    /* I psi'' = -C (e + t_p) alpha' + u0 - (e + t_p) u1 - e u2 + u3 (yaw element open) */
    a[0 * n + 2] = -p->cfa * (p->e + p->t_p) / p->inertia;
    b[0 * MODEL_SIM_NU + 0] = 1.0 / p->inertia;
    b[0 * MODEL_SIM_NU + 1] = -(p->e + p->t_p) / p->inertia;
    b[0 * MODEL_SIM_NU + 2] = -p->e / p->inertia;
    b[0 * MODEL_SIM_NU + 3] = 1.0 / p->inertia;
    a[1 * n + 0] = 1.0;
    /* sigma alpha'' = (e - a) psi' + V psi - V alpha' (eq. 2.3 row 3) */
    a[2 * n + 0] = (p->e - p->a) / p->sigma;
    a[2 * n + 1] = v / p->sigma;
    a[2 * n + 2] = -v / p->sigma;
    c[MODEL_SIM_Y_DPSI * n + 1] = 1.0;
    c[MODEL_SIM_Y_DPSI_RATE * n + 0] = 1.0;
    c[MODEL_SIM_Y_TYRE_FORCE * n + 2] = p->cfa;
    c[MODEL_SIM_Y_YC * n + 1] = -p->e; /* contact centre e behind the swivel */
    c[MODEL_SIM_Y_PSI * n + 1] = 1.0;
    c[MODEL_SIM_Y_YC_RATE * n + 0] = -p->e;
    c[MODEL_SIM_Y_PSI_RATE * n + 0] = 1.0;
    c[MODEL_SIM_Y_YAXLE * n + 1] = -p->e;
    return SHIMMY_OK;
}

static void tw_plant(tw_params *p, model_sim_plant *pl)
{
    memset(pl, 0, sizeof *pl);
    pl->n = 3;
    pl->ny = MODEL_SIM_NY;
    pl->build = tw_build;
    pl->ctx = p;
    pl->yaw_stiffness = p->c_psi;
    pl->yaw_damping = p->k_psi;
    pl->n_tyres = 1;
    pl->vertical_load_n = 5000.0;
    pl->rolling_radius_m = 0.5;
    pl->loaded_radius_m = 0.48;
    pl->n_wheels = 1;
    pl->acc_row[0] = pl->acc_row[1] = pl->acc_row[2] = -1;
}

/* A default: table-2.1-like values in SI (F_ref 500 N, R_ref 1 m). */
static tw_params tw_default(void)
{
    tw_params p = {0.5, 7500.0, 5.0, 5000.0, 0.4, 0.4, 1.2, 0.2};
    return p;
}

#endif
