/* simulate.c - time-domain simulation of a gear model with its non-linear
 * elements: GSL odeiv2 rk8pd with event location at the element switches
 * (simulate.h explains the choice). */
#include "model/simulate.h"
#include "model/sim_internal.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void model_sim_params_init(model_sim_params *p)
{
    memset(p, 0, sizeof *p);
    p->rate_hz = 2048.0;
    p->pulse_width_s = 0.01;
    p->rel_tol = 1e-9;
    p->abs_tol = 1e-12;
    p->event_tol_s = 1e-9;
    p->max_samples = MODEL_SIM_MAX_VALUES;
}

/* ------------------------------------------------------ plant matrices -- */

void sim_mats_release(sim_mats *m)
{
    free(m->a0);
    memset(m, 0, sizeof *m);
}

static shimmy_status build_at(const model_sim_plant *pl, double v, double *buf, char *err,
                              size_t errlen)
{
    size_t n = pl->n, ny = pl->ny;
    memset(buf, 0, (n * n + n * MODEL_SIM_NU + ny * n + ny * MODEL_SIM_NU) * sizeof *buf);
    return pl->build(pl->ctx, v, buf, buf + n * n, buf + n * n + n * MODEL_SIM_NU,
                     buf + n * n + n * MODEL_SIM_NU + ny * n, err, errlen);
}

shimmy_status sim_mats_build(const model_sim_plant *pl, double v_lo, double v_hi, sim_mats *m,
                             char *err, size_t errlen)
{
    memset(m, 0, sizeof *m);
    if (pl->n == 0 || pl->ny < MODEL_SIM_NY || pl->build == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: the plant needs states and at least %d outputs",
                           MODEL_SIM_NY);
    size_t n = pl->n, ny = pl->ny;
    size_t len = n * n + n * MODEL_SIM_NU + ny * n + ny * MODEL_SIM_NU;
    m->len = len;
    m->n = n;
    m->ny = ny;
    m->a0 = calloc(3 * len, sizeof *m->a0);
    if (m->a0 == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    m->a1 = m->a0 + len;
    m->work = m->a1 + len;
    shimmy_status st = build_at(pl, v_hi, m->a0, err, errlen);
    if (st == SHIMMY_OK && v_lo != v_hi)
        st = build_at(pl, v_lo, m->a1, err, errlen);
    if (st == SHIMMY_OK && v_lo != v_hi) {
        /* affine in V: M(V) = a0 + V a1 from the two ends, checked at the middle */
        double vm = 0.5 * (v_lo + v_hi);
        st = build_at(pl, vm, m->work, err, errlen);
        double worst = 0.0, scale = 0.0;
        for (size_t i = 0; st == SHIMMY_OK && i < len; i++) {
            double slope = (m->a0[i] - m->a1[i]) / (v_hi - v_lo);
            double icpt = m->a0[i] - slope * v_hi;
            m->a0[i] = icpt;
            m->a1[i] = slope;
            double d = fabs(icpt + slope * vm - m->work[i]);
            worst = fmax(worst, d);
            scale = fmax(scale, fabs(m->work[i]));
        }
        if (st == SHIMMY_OK && worst > 1e-9 * scale)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                             "simulation: the model's matrices are not affine in the speed "
                             "(off by %.3g of their largest entry at %.6g m/s), so a "
                             "deceleration cannot be simulated with it; use a constant speed",
                             worst / scale, vm);
    } else if (st == SHIMMY_OK) {
        memset(m->a1, 0, len * sizeof *m->a1);
    }
    if (st != SHIMMY_OK) {
        sim_mats_release(m);
        return st;
    }
    m->v = NAN;
    return SHIMMY_OK;
}

void sim_mats_at(sim_mats *m, double v)
{
    if (m->v == v)
        return;
    for (size_t i = 0; i < m->len; i++)
        m->work[i] = m->a0[i] + v * m->a1[i];
    m->v = v;
    m->a = m->work;
    m->b = m->a + m->n * m->n;
    m->c = m->b + m->n * MODEL_SIM_NU;
    m->d = m->c + m->ny * m->n;
}

double sim_row_dot(const double *row, const double *x, size_t n)
{
    double s = 0.0;
    for (size_t j = 0; j < n; j++)
        s += row[j] * x[j];
    return s;
}

/* ------------------------------------------------------------- elements -- */

static double sat(double x, double lim)
{
    return x > lim ? lim : x < -lim ? -lim : x;
}

static double deadzone(double x, double a)
{
    return x > a ? x - a : x < -a ? x + a : 0.0;
}

/* The yaw element (simulate.h): moment on the wheel axle u0 from the
 * relative yaw d, its rate dr and the damper's rotation xd; the damper's
 * rate into *xd_rate. */
static double yaw_moment(const sim_ctx *c, double d, double dr, double xd, double *xd_rate)
{
    const model_nonlinear *nl = c->nl;
    double cpsi = c->plant->yaw_stiffness;
    double link = c->damper ? d - xd : d;
    if (c->freeplay)
        link = deadzone(link, nl->freeplay.half_gap_rad);
    double m_link = cpsi * link;
    if (c->damper) {
        const model_nl_damper *dm = &nl->damper;
        /* series: c_psi (d - x_d) = F_s(x_d) + k_l x_d' + k_q x_d' |x_d'| (eq. 5.16):
         * |x_d'| solves k_q r^2 + k_l r = |g| */
        double g = m_link - model_preload_spring_force(dm->centre_stiffness,
                                                       dm->off_centre_stiffness,
                                                       dm->preload_nm, xd);
        double kq = dm->quadratic_damping, kl = dm->linear_damping, ag = fabs(g), r;
        double wd = dm->regularisation_rps, g_reg = (kl + kq * wd) * wd;
        if (ag <= g_reg) /* below w_d the quadratic term is k_q w_d x_d' (continuous) */
            r = ag / (kl + kq * wd);
        else
            r = 2.0 * ag / (kl + sqrt(kl * kl + 4.0 * kq * ag));
        *xd_rate = g < 0.0 ? -r : r;
    }
    double m = -m_link - c->plant->yaw_damping * dr;
    if (c->friction)
        m -= nl->friction.moment_nm * sat(dr / nl->friction.regularisation_rps, 1.0);
    return m;
}

void sim_inputs(sim_ctx *c, const double *z, double *u, double *xd_rate)
{
    const sim_mats *m = c->m;
    size_t n = m->n;
    double d = sim_row_dot(m->c + MODEL_SIM_Y_DPSI * n, z, n);
    double dr = sim_row_dot(m->c + MODEL_SIM_Y_DPSI_RATE * n, z, n);
    double xd = c->damper ? z[n] : 0.0;
    *xd_rate = 0.0;
    u[MODEL_SIM_U_YAW_MOMENT] = yaw_moment(c, d, dr, xd, xd_rate);
    u[MODEL_SIM_U_TYRE_FORCE] = 0.0;
    if (c->saturation) {
        double f = sim_row_dot(m->c + MODEL_SIM_Y_TYRE_FORCE * n, z, n);
        u[MODEL_SIM_U_TYRE_FORCE] = sat(f, c->f_max) - f;
    }
    u[MODEL_SIM_U_LAT_FORCE] = c->pulse_on ? c->p->disturbance_value : 0.0;
    u[MODEL_SIM_U_YAW_EXT] = 0.0;
}

double sim_speed(const sim_ctx *c, double t)
{
    return c->p->v0_mps - c->p->decel_mps2 * t;
}

static int rhs(double t, const double *z, double *dz, void *user)
{
    sim_ctx *c = user;
    c->rhs_calls++;
    sim_mats_at(c->m, sim_speed(c, t));
    const sim_mats *m = c->m;
    size_t n = m->n;
    double u[MODEL_SIM_NU], xd_rate;
    sim_inputs(c, z, u, &xd_rate);
    for (size_t i = 0; i < n; i++) {
        double s = sim_row_dot(m->a + i * n, z, n);
        const double *b = m->b + i * MODEL_SIM_NU;
        for (size_t j = 0; j < MODEL_SIM_NU; j++)
            s += b[j] * u[j];
        dz[i] = s;
    }
    if (c->damper)
        dz[n] = xd_rate;
    return GSL_SUCCESS;
}

/* Event functions: their signs change at the element switches. */
#define N_EVENTS 9
static void events(sim_ctx *c, double t, const double *z, signed char *sign)
{
    sim_mats_at(c->m, sim_speed(c, t));
    const sim_mats *m = c->m;
    const model_nonlinear *nl = c->nl;
    size_t n = m->n;
    double g[N_EVENTS] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
    double d = sim_row_dot(m->c + MODEL_SIM_Y_DPSI * n, z, n);
    double dr = sim_row_dot(m->c + MODEL_SIM_Y_DPSI_RATE * n, z, n);
    double xd = c->damper ? z[n] : 0.0;
    if (c->freeplay) {
        double link = c->damper ? d - xd : d;
        g[0] = link - nl->freeplay.half_gap_rad;
        g[1] = link + nl->freeplay.half_gap_rad;
    }
    if (c->damper) {
        double xp = nl->damper.preload_nm / nl->damper.centre_stiffness;
        g[2] = xd - xp;
        g[3] = xd + xp;
        if (nl->damper.quadratic_damping > 0.0) { /* the regularisation's edges */
            double rate;
            (void)yaw_moment(c, d, dr, xd, &rate);
            g[4] = fabs(rate) - nl->damper.regularisation_rps;
        }
    }
    if (c->friction) {
        g[5] = dr - nl->friction.regularisation_rps;
        g[6] = dr + nl->friction.regularisation_rps;
    }
    if (c->saturation) {
        double f = sim_row_dot(m->c + MODEL_SIM_Y_TYRE_FORCE * n, z, n);
        g[7] = f - c->f_max;
        g[8] = f + c->f_max;
    }
    for (int k = 0; k < N_EVENTS; k++)
        sign[k] = g[k] > 0.0 ? 1 : -1;
}

static int signs_differ(const signed char *a, const signed char *b)
{
    return memcmp(a, b, N_EVENTS) != 0;
}

/* ------------------------------------------------------------- outputs -- */

/* Channel order of the recording (simulate.h). */
enum { CH_YC, CH_PSI, CH_V, CH_YAXLE, CH_ROLL, CH_DPSI, CH_MOMENT, CH_FORCE, CH_FIXED };

static void record(sim_ctx *c, double t, const double *z, double **cols, size_t i,
                   const model_sim_sensor *sensors, size_t n_sensors)
{
    double v = sim_speed(c, t);
    sim_mats_at(c->m, v);
    const sim_mats *m = c->m;
    size_t n = m->n;
    double u[MODEL_SIM_NU], xd_rate, dz[SIM_MAX_STATES];
    sim_inputs(c, z, u, &xd_rate);
    rhs(t, z, dz, c);
    c->rhs_calls--;
    double y[SIM_MAX_OUTPUTS];
    for (size_t r = 0; r < m->ny && r < SIM_MAX_OUTPUTS; r++) {
        y[r] = sim_row_dot(m->c + r * n, z, n);
        for (size_t j = 0; j < MODEL_SIM_NU; j++)
            y[r] += m->d[r * MODEL_SIM_NU + j] * u[j];
    }
    size_t k = 0;
    cols[k++][i] = y[MODEL_SIM_Y_YC];
    cols[k++][i] = y[MODEL_SIM_Y_PSI];
    cols[k++][i] = v;
    double psi_rate = y[MODEL_SIM_Y_PSI_RATE];
    for (size_t w = 0; w < c->plant->n_wheels; w++)
        cols[k++][i] = (v - psi_rate * c->plant->wheel_y_m[w]) / c->plant->rolling_radius_m;
    cols[k++][i] = y[MODEL_SIM_Y_YAXLE];
    cols[k++][i] = y[MODEL_SIM_Y_ROLL];
    cols[k++][i] = y[MODEL_SIM_Y_DPSI];
    cols[k++][i] = u[MODEL_SIM_U_YAW_MOMENT];
    cols[k++][i] = y[MODEL_SIM_Y_TYRE_FORCE] + u[MODEL_SIM_U_TYRE_FORCE];
    if (c->damper)
        cols[k++][i] = z[n];
    if (n_sensors == 0)
        return;
    /* accelerations: the plant's rows, or derivatives of the rate outputs */
    const int *ar = c->plant->acc_row;
    double yaxle_dd = ar[0] >= 0 ? y[ar[0]]
                                 : sim_row_dot(m->c + MODEL_SIM_Y_YC_RATE * n, dz, n);
    double psi_dd = ar[1] >= 0 ? y[ar[1]]
                               : sim_row_dot(m->c + MODEL_SIM_Y_PSI_RATE * n, dz, n);
    double roll_dd = ar[2] >= 0 ? y[ar[2]] : 0.0;
    double ax = -c->p->decel_mps2;
    for (size_t s = 0; s < n_sensors; s++) {
        const double *r = sensors[s].position_m, *nv = sensors[s].axis;
        /* alpha = (roll'', 0, psi''); alpha x r = (-psi'' r_y, psi'' r_x - roll'' r_z,
         * roll'' r_y) (testdata.h) */
        double a_x = ax - psi_dd * r[1];
        double a_y = yaxle_dd + psi_dd * r[0] - roll_dd * r[2];
        double a_z = roll_dd * r[1];
        cols[k++][i] = nv[0] * a_x + nv[1] * a_y + nv[2] * a_z;
    }
}

/* --------------------------------------------------------------- run -- */

static shimmy_status check_params(const model_sim_plant *pl, const model_sim_params *p,
                                  char *err, size_t errlen)
{
    if (!(p->v0_mps > 0.0) || !isfinite(p->v0_mps))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: speed %g m/s must be > 0", p->v0_mps);
    if (!(p->decel_mps2 >= 0.0) || !isfinite(p->decel_mps2))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: deceleration %g m/s^2 must be >= 0", p->decel_mps2);
    if (!(p->duration_s > 0.0) || !isfinite(p->duration_s))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: duration %g s must be > 0", p->duration_s);
    if (!(p->rate_hz > 0.0) || !isfinite(p->rate_hz))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: output rate %g Hz must be > 0", p->rate_hz);
    double v_end = p->v0_mps - p->decel_mps2 * p->duration_s;
    if (!(v_end > 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: at %g m/s^2 the gear stops at t = %.6g s, before the "
                           "end (%g s); shorten the duration or lower the deceleration",
                           p->decel_mps2, p->v0_mps / p->decel_mps2, p->duration_s);
    if (!(p->rel_tol > 0.0 && p->rel_tol < 1e-2) || !(p->abs_tol > 0.0) ||
        !(p->event_tol_s > 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: tolerances must be > 0 (relative below 1e-2)");
    if (p->disturbance == MODEL_SIM_DIST_PULSE &&
        (!(p->pulse_width_s > 0.0) || !(p->pulse_t0_s >= 0.0)))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: the pulse needs a start >= 0 s and a width > 0 s");
    if (!isfinite(p->disturbance_value))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: the disturbance must be finite");
    if (pl->n + 1 > SIM_MAX_STATES || pl->ny > SIM_MAX_OUTPUTS)
        return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                           "simulation: %zu states and %zu outputs, at most %d and %d", pl->n,
                           pl->ny, SIM_MAX_STATES - 1, SIM_MAX_OUTPUTS);
    if (!(pl->yaw_stiffness > 0.0) || !(pl->yaw_damping >= 0.0) || pl->n_wheels < 1 ||
        pl->n_wheels > MODEL_SIM_MAX_WHEELS || !(pl->rolling_radius_m > 0.0) ||
        pl->n_tyres < 1)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: the plant's yaw stiffness must be > 0, its damping >= 0, "
                           "1-%d wheels with a rolling radius > 0",
                           MODEL_SIM_MAX_WHEELS);
    return SHIMMY_OK;
}

shimmy_status sim_ctx_setup(sim_ctx *c, const model_sim_plant *pl, const model_nonlinear *nl,
                            const model_sim_params *p, sim_mats *m, char *err, size_t errlen)
{
    memset(c, 0, sizeof *c);
    c->plant = pl;
    c->nl = nl;
    c->p = p;
    c->m = m;
    int use = nl != NULL && !p->linear_only;
    c->freeplay = use && nl->freeplay.present;
    c->friction = use && nl->friction.present;
    c->damper = use && nl->damper.present;
    c->saturation = use && nl->saturation.present;
    if (c->saturation) {
        double fz = isnan(nl->saturation.vertical_load_n) ? pl->vertical_load_n
                                                          : nl->saturation.vertical_load_n;
        if (!(fz > 0.0))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "[tyre_saturation]: no vertical load (give vertical_load, "
                               "or the tyre's vertical_load in the model)");
        c->f_max = nl->saturation.friction_coefficient * fz * (double)pl->n_tyres;
    }
    /* the element inputs must not feed through to the outputs they are made from */
    sim_mats_at(m, p->v0_mps);
    for (int r = MODEL_SIM_Y_DPSI; r <= MODEL_SIM_Y_TYRE_FORCE; r++)
        for (int j = 0; j < 2; j++)
            if (m->d[r * MODEL_SIM_NU + j] != 0.0)
                return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                                   "simulation: output %d depends directly on input %d "
                                   "(algebraic loop)",
                                   r, j);
    return SHIMMY_OK;
}

shimmy_status model_sim_run(const model_sim_plant *plant, const model_nonlinear *nl,
                            const model_sim_params *p, const model_sim_sensor *sensors,
                            size_t n_sensors, ingest_recording *rec, model_sim_stats *stats,
                            char *err, size_t errlen)
{
    shimmy_status st = check_params(plant, p, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    gsl_set_error_handler_off(); /* GSL's default handler aborts */
    double n_out_d = floor(p->duration_s * p->rate_hz + 1e-9) + 1.0;
    int has_damper = nl != NULL && !p->linear_only && nl->damper.present;
    size_t n_ch = CH_FIXED + plant->n_wheels + (has_damper ? 1 : 0) + n_sensors;
    if (n_out_d * (double)n_ch > (double)p->max_samples)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "simulation: %g s at %g Hz would write %.0f values (%zu channels), "
                           "more than the memory limit of %zu values; shorten --duration or "
                           "lower --rate",
                           p->duration_s, p->rate_hz, n_out_d * (double)n_ch, n_ch,
                           p->max_samples);
    size_t n_out = (size_t)n_out_d;
    sim_mats m;
    double v_end = p->v0_mps - p->decel_mps2 * p->duration_s;
    st = sim_mats_build(plant, v_end, p->v0_mps, &m, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    sim_ctx c;
    st = sim_ctx_setup(&c, plant, nl, p, &m, err, errlen);
    if (st != SHIMMY_OK) {
        sim_mats_release(&m);
        return st;
    }
    size_t n = plant->n, nz = n + (c.damper ? 1 : 0);
    double **cols = calloc(n_ch, sizeof *cols);
    double z[SIM_MAX_STATES] = {0}, z0[SIM_MAX_STATES], zt[SIM_MAX_STATES], yerr[SIM_MAX_STATES];
    int ok = cols != NULL;
    for (size_t k = 0; ok && k < n_ch; k++)
        ok = (cols[k] = malloc(n_out * sizeof **cols)) != NULL;
    gsl_odeiv2_system sys = {rhs, NULL, nz, &c};
    gsl_odeiv2_step *step = ok ? gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, nz) : NULL;
    gsl_odeiv2_control *con = ok ? gsl_odeiv2_control_y_new(p->abs_tol, p->rel_tol) : NULL;
    gsl_odeiv2_evolve *ev = ok ? gsl_odeiv2_evolve_alloc(nz) : NULL;
    if (!ok || step == NULL || con == NULL || ev == NULL) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        goto done;
    }
    /* initial state (simulate.h): the smallest state giving the disturbance */
    sim_mats_at(&m, p->v0_mps);
    if (p->x0 != NULL) {
        memcpy(z, p->x0, n * sizeof *z);
    } else if (p->disturbance == MODEL_SIM_DIST_YAW ||
               p->disturbance == MODEL_SIM_DIST_LAT_VELOCITY) {
        const double *row = m.c + (p->disturbance == MODEL_SIM_DIST_YAW ? MODEL_SIM_Y_PSI
                                                                         : MODEL_SIM_Y_YC_RATE) *
                                      n;
        double rr = sim_row_dot(row, row, n);
        if (!(rr > 0.0)) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "simulation: the model's %s output is zero",
                             p->disturbance == MODEL_SIM_DIST_YAW ? "psi" : "dy_c/dt");
            goto done;
        }
        for (size_t j = 0; j < n; j++)
            z[j] = row[j] * p->disturbance_value / rr;
    }
    if (c.damper) /* the damper starts relaxed: c_psi (d - x_d) = F_s(x_d) solved below */
        z[n] = 0.0;
    double dt = 1.0 / p->rate_hz, t = 0.0, h = dt;
    double pulse_a = p->pulse_t0_s, pulse_b = p->pulse_t0_s + p->pulse_width_s;
    int pulse = p->disturbance == MODEL_SIM_DIST_PULSE;
    signed char s_prev[N_EVENTS], s_new[N_EVENTS];
    record(&c, 0.0, z, cols, 0, sensors, n_sensors);
    events(&c, t, z, s_prev);
    size_t max_steps = 200 * n_out + 100000, events_n = 0, steps = 0, rejected = 0;
    for (size_t i = 1; i < n_out; i++) {
        double t_out = (double)i * dt;
        while (t < t_out) {
            double t_target = t_out;
            if (pulse && t < pulse_a && pulse_a < t_target)
                t_target = pulse_a;
            if (pulse && t < pulse_b && pulse_b < t_target)
                t_target = pulse_b;
            c.pulse_on = pulse && t >= pulse_a && t < pulse_b;
            double t0 = t;
            memcpy(z0, z, nz * sizeof *z);
            int rc = gsl_odeiv2_evolve_apply(ev, con, step, &sys, &t, t_target, &h, z);
            if (rc != GSL_SUCCESS || !isfinite(z[0])) {
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC,
                                 "simulation: the integrator failed at t = %.9g s (%s)", t,
                                 gsl_strerror(rc));
                goto done;
            }
            if (steps + ev->count > max_steps) {
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC,
                                 "simulation: more than %zu steps before t = %.9g s (the "
                                 "model is too stiff for the explicit integrator)",
                                 max_steps, t);
                goto done;
            }
            events(&c, t, z, s_new);
            if (signs_differ(s_prev, s_new)) {
                /* bisect the step length for the first switch */
                double lo = 0.0, hi = t - t0;
                while (hi - lo > p->event_tol_s) {
                    double mid = 0.5 * (lo + hi);
                    memcpy(zt, z0, nz * sizeof *z);
                    if (gsl_odeiv2_step_apply(step, t0, mid, zt, yerr, NULL, NULL, &sys) !=
                        GSL_SUCCESS)
                        break;
                    events(&c, t0 + mid, zt, s_new);
                    if (signs_differ(s_prev, s_new))
                        hi = mid;
                    else
                        lo = mid;
                }
                if (hi < t - t0) {
                    memcpy(z, z0, nz * sizeof *z);
                    gsl_odeiv2_step_apply(step, t0, hi, z, yerr, NULL, NULL, &sys);
                    t = t0 + hi;
                }
                events(&c, t, z, s_prev);
                steps += ev->count;
                rejected += ev->failed_steps;
                gsl_odeiv2_evolve_reset(ev);
                gsl_odeiv2_step_reset(step);
                events_n++;
            }
            if (pulse && (t == pulse_a || t == pulse_b)) {
                steps += ev->count;
                rejected += ev->failed_steps;
                gsl_odeiv2_evolve_reset(ev);
                gsl_odeiv2_step_reset(step);
            }
        }
        t = t_out; /* evolve_apply lands on t1 exactly */
        record(&c, t, z, cols, i, sensors, n_sensors);
    }
    if (stats != NULL) {
        stats->steps = steps + ev->count;
        stats->rejected = rejected + ev->failed_steps;
        stats->events = events_n;
        stats->rhs_calls = c.rhs_calls;
    }
    /* the recording */
    size_t tb;
    st = ingest_recording_add_timebase(rec, n_out, p->rate_hz, 0.0, NULL, "time", &tb, err,
                                       errlen);
    {
        char name[64];
        size_t k = 0;
        static const char *const fixed[] = {"y_c", "psi", "ground_speed"};
        static const char *const fixed_u[] = {"m", "rad", "m/s"};
        for (; st == SHIMMY_OK && k < 3; k++) {
            st = ingest_recording_add_channel(rec, fixed[k], fixed_u[k], cols[k], tb, err,
                                              errlen);
            cols[k] = NULL;
        }
        for (size_t w = 0; st == SHIMMY_OK && w < plant->n_wheels; w++, k++) {
            snprintf(name, sizeof name, "wheel_%zu_speed", w + 1);
            st = ingest_recording_add_channel(rec, name, "rad/s", cols[k], tb, err, errlen);
            cols[k] = NULL;
        }
        static const char *const rest[] = {"y_axle", "roll", "yaw_element_angle",
                                           "yaw_element_moment", "tyre_force"};
        static const char *const rest_u[] = {"m", "rad", "rad", "N m", "N"};
        for (size_t r = 0; st == SHIMMY_OK && r < 5; r++, k++) {
            st = ingest_recording_add_channel(rec, rest[r], rest_u[r], cols[k], tb, err,
                                              errlen);
            cols[k] = NULL;
        }
        if (st == SHIMMY_OK && c.damper) {
            st = ingest_recording_add_channel(rec, "damper_angle", "rad", cols[k], tb, err,
                                              errlen);
            cols[k++] = NULL;
        }
        for (size_t s = 0; st == SHIMMY_OK && s < n_sensors; s++, k++) {
            st = ingest_recording_add_channel(rec, sensors[s].name, "m/s^2", cols[k], tb, err,
                                              errlen);
            cols[k] = NULL;
        }
    }
done:
    if (cols != NULL)
        for (size_t k = 0; k < n_ch; k++)
            free(cols[k]);
    free(cols);
    if (ev != NULL)
        gsl_odeiv2_evolve_free(ev);
    if (con != NULL)
        gsl_odeiv2_control_free(con);
    if (step != NULL)
        gsl_odeiv2_step_free(step);
    sim_mats_release(&m);
    return st;
}
