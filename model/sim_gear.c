/* sim_gear.c - a gear model (model/gear.h) as the simulation's plant: the
 * ports with the yaw element opened, the element's linear stiffness and
 * damping, tyres, radii and wheel positions. */
#include "model/simulate.h"

#include <math.h>
#include <string.h>

#include "model/gear.h"

static shimmy_status build(void *ctx, double v_mps, double *a, double *b, double *c,
                           double *d, char *err, size_t errlen)
{
    const model_gear *g = ctx;
    model_gear_ss ss;
    model_gear_ss_init(&ss);
    shimmy_status st = model_gear_ports(g, v_mps, 1, &ss, err, errlen);
    if (st == SHIMMY_OK) {
        memcpy(a, ss.A, ss.n * ss.n * sizeof *a);
        memcpy(b, ss.B, ss.n * ss.nu * sizeof *b);
        memcpy(c, ss.C, ss.ny * ss.n * sizeof *c);
        memcpy(d, ss.D, ss.ny * ss.nu * sizeof *d);
    }
    model_gear_ss_release(&ss);
    return st;
}

shimmy_status model_sim_plant_from_gear(const model_gear *g, double v_mps,
                                        model_sim_plant *pl, char *err, size_t errlen)
{
    memset(pl, 0, sizeof *pl);
    model_gear_ss ss;
    model_gear_ss_init(&ss);
    shimmy_status st = model_gear_ports(g, v_mps, 1, &ss, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    if (ss.nu != MODEL_SIM_NU || ss.ny < MODEL_SIM_NY + 3) {
        model_gear_ss_release(&ss);
        return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                           "simulation: the gear's ports have %zu inputs and %zu outputs "
                           "(expected %d and at least %d)",
                           ss.nu, ss.ny, MODEL_SIM_NU, MODEL_SIM_NY + 3);
    }
    pl->n = ss.n;
    pl->ny = ss.ny;
    model_gear_ss_release(&ss);
    pl->build = build;
    pl->ctx = (void *)g;
    pl->yaw_stiffness = g->c_psi;
    /* the twin-wheel gear's structural damping is modal (eq. 3.7-3.9) and stays
     * in A; only the trailing wheel has a damper k_psi on the yaw element */
    pl->yaw_damping = g->type == MODEL_GEAR_TRAILING_WHEEL ? g->yaw_damping : 0.0;
    if (g->type == MODEL_GEAR_TWIN_WHEEL) {
        pl->n_tyres = 2;
        pl->vertical_load_n = g->F_z > 0.0 ? g->F_z : NAN;
        pl->rolling_radius_m = g->R_e;
        pl->loaded_radius_m = g->R;
        pl->n_wheels = 2;
        pl->wheel_y_m[0] = g->w;  /* wheel 1 on the left (+y) */
        pl->wheel_y_m[1] = -g->w;
    } else {
        pl->n_tyres = 1;
        pl->vertical_load_n = NAN;
        pl->rolling_radius_m = g->rolling_radius;
        pl->loaded_radius_m = g->rolling_radius;
        pl->n_wheels = 1;
    }
    pl->acc_row[0] = 9; /* gear.h: y[9] y_axle'', y[10] psi'', y[11] roll'' */
    pl->acc_row[1] = 10;
    pl->acc_row[2] = 11;
    return SHIMMY_OK;
}

shimmy_status model_sim_elements_for_gear(const model_gear *g, model_nonlinear *nl,
                                          char *err, size_t errlen)
{
    if (g->k_sd > 0.0) {
        if (nl->damper.present)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s:%u: [nonlinear_damper] and the linear shimmy damper "
                               "([structure] damper_damping) both given: one damper in "
                               "series with the yaw stiffness",
                               g->path != NULL ? g->path : "model", nl->damper.line);
        /* the linear damper of section 3.6 is left out of the opened ports too */
        model_nl_damper_linear(&nl->damper, g->c_sd, g->k_sd);
    }
    return SHIMMY_OK;
}
