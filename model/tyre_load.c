/*
 * tyre_load.c - the half contact length a from the strut load (model/tyre_load.h):
 * strut force (gauge pressure x piston area, or eq. 5.1 from the
 * deflection) -> vertical load per tyre -> tyre deflection (linear tyre)
 * -> a by eq. 4.85. The formulas themselves are those of
 * tyre_params.c.
 */
#include <math.h>
#include <stdio.h>

#include "model/tyre_load.h"

unsigned model_tyre_load_from_gear(const ingest_gear *gear, model_tyre_load *out)
{
    out->piston_area_m2 = gear->piston_area_m2;
    out->wheels = gear->wheels_per_strut >= 1 ? gear->wheels_per_strut : 1;
    out->r0_m = gear->unloaded_radius_m;
    out->cz_npm = gear->vertical_stiffness_npm;
    out->r_a1 = MODEL_TYRE_RA1_DEFAULT;
    out->r_a2 = MODEL_TYRE_RA2_DEFAULT;
    out->p0_pa = gear->precharge_pressure_pa;
    out->v0_m3 = gear->initial_gas_volume_m3;
    out->n_poly = gear->polytropic_exponent;
    out->pb_pa = isfinite(gear->ambient_pressure_pa) ? gear->ambient_pressure_pa
                                                     : MODEL_AMBIENT_PRESSURE_DEFAULT;
    if (!(out->piston_area_m2 > 0 && out->r0_m > 0 && out->cz_npm > 0))
        return 0;
    int eq51 = out->p0_pa > 0 && out->v0_m3 > 0 && out->n_poly >= 1;
    unsigned bits = 0;
    for (size_t i = 0; i < gear->n_channels; i++) {
        if (gear->channels[i].role == INGEST_ROLE_STRUT_PRESSURE)
            bits |= MODEL_TYRE_LOAD_PRESSURE;
        if (gear->channels[i].role == INGEST_ROLE_STRUT_DEFLECTION && eq51)
            bits |= MODEL_TYRE_LOAD_DEFLECTION;
    }
    return bits;
}

double model_tyre_load_a(const model_tyre_load *L, double f_strut_n)
{
    double fz = f_strut_n / (double)L->wheels; /* equal share per tyre */
    if (!(fz > 0) || !isfinite(fz))
        return NAN; /* no load, no contact patch */
    double delta = fz / L->cz_npm; /* linear tyre */
    double a;
    if (model_tyre_half_contact(L->r0_m, delta, L->r_a1, L->r_a2, &a, NULL, 0) != SHIMMY_OK)
        return NAN; /* delta >= 2 R0 */
    return a; /* eq. 4.85 */
}

#define BAD(...) shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, __VA_ARGS__)

static shimmy_status check(const model_tyre_load *L, int deflection, char *err,
                           size_t errlen)
{
    if (!(L->piston_area_m2 > 0 && isfinite(L->piston_area_m2)))
        return BAD("tyre load: piston area A0 = %g m^2: must be > 0", L->piston_area_m2);
    if (L->wheels < 1)
        return BAD("tyre load: wheels per strut = %u: must be >= 1", L->wheels);
    if (!(L->r0_m > 0 && isfinite(L->r0_m)))
        return BAD("tyre load: unloaded radius R0 = %g m: must be > 0", L->r0_m);
    if (!(L->cz_npm > 0 && isfinite(L->cz_npm)))
        return BAD("tyre load: vertical stiffness c_z = %g N/m: must be > 0", L->cz_npm);
    if (!(L->r_a1 > 0 && L->r_a2 > 0 && isfinite(L->r_a1) && isfinite(L->r_a2)))
        return BAD("tyre load: eq. 4.85 r_a1 = %g, r_a2 = %g: must be > 0", L->r_a1,
                   L->r_a2);
    if (!deflection)
        return SHIMMY_OK;
    if (!(L->p0_pa > 0 && L->v0_m3 > 0 && isfinite(L->p0_pa) && isfinite(L->v0_m3)))
        return BAD("tyre load from the strut deflection: eq. 5.1 needs P0 > 0 and V0 > 0 "
                   "(P0 = %g Pa, V0 = %g m^3)",
                   L->p0_pa, L->v0_m3);
    if (!(L->n_poly >= 1 && L->n_poly <= 2))
        return BAD("tyre load: eq. 5.1 polytropic exponent n = %g: must be in [1, 2]",
                   L->n_poly);
    if (!(L->pb_pa >= 0 && isfinite(L->pb_pa)))
        return BAD("tyre load: eq. 5.1 ambient pressure P_b = %g Pa: must be >= 0",
                   L->pb_pa);
    return SHIMMY_OK;
}

shimmy_status model_tyre_load_series(const model_tyre_load *L, const double *pressure_pa,
                                     const double *deflection_m, size_t n, double *a_m,
                                     size_t *n_bad, char *err, size_t errlen)
{
    if (pressure_pa == NULL && deflection_m == NULL)
        return BAD("tyre load: neither a strut pressure nor a strut deflection given");
    shimmy_status st = check(L, pressure_pa == NULL, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    size_t bad = 0;
    for (size_t i = 0; i < n; i++) {
        double x = pressure_pa != NULL ? pressure_pa[i] : deflection_m[i];
        double f = NAN;
        if (pressure_pa != NULL)
            f = x * L->piston_area_m2; /* gauge pressure x piston area */
        else if (isfinite(x) &&
                 model_strut_force(L->p0_pa, L->pb_pa, L->piston_area_m2, L->v0_m3,
                                   fmax(x, 0.0), L->n_poly, &f, NULL, 0) != SHIMMY_OK)
            f = NAN; /* A0 s >= V0 */
        a_m[i] = model_tyre_load_a(L, f);
        if (isfinite(x) && !isfinite(a_m[i]))
            bad++;
    }
    if (n_bad != NULL)
        *n_bad = bad;
    return SHIMMY_OK;
}
