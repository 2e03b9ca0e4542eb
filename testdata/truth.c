/* truth.c - the truth file of a synthetic recording (JSON): every law and
 * parameter the generator used, so that a test can compare an analysis
 * against exact values. Keys are documented in testdata/README.md. Reals are
 * written with 17 significant digits (they read back to the same doubles). */
#include "common/numeric.h"
#include "testdata/testdata.h"

#include <jansson.h>
#include <math.h>
#include <string.h>

#define TABLE_STEP_S 0.05 /* spacing of the characteristics table */

static const char *quantity_name(testdata_quantity q)
{
    switch (q) {
    case TESTDATA_Q_ACCELERATION: return "acceleration";
    case TESTDATA_Q_WHEEL_SPEED: return "wheel_speed";
    case TESTDATA_Q_GROUND_SPEED: return "ground_speed";
    case TESTDATA_Q_STRUT_DEFLECTION: return "strut_deflection";
    case TESTDATA_Q_STRUT_PRESSURE: return "strut_pressure";
    }
    return "none";
}

/* json_real refuses non-finite values: those become null. */
static json_t *num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

static void setn(json_t *o, const char *key, double v)
{
    json_object_set_new(o, key, num(v));
}

static void sets(json_t *o, const char *key, const char *v)
{
    json_object_set_new(o, key, v ? json_string(v) : json_null());
}

static json_t *vec3(const double *v)
{
    json_t *a = json_array();
    for (int i = 0; i < 3; i++)
        json_array_append_new(a, num(v[i]));
    return a;
}

/* Eq. 2.24: the straight-tangent W = 0 circle; negative inside (W > 0 by
 * eq. 2.22: the tyre feeds energy into the motion). */
static double circle_value(const testdata_scenario *s, double lambda, double eta,
                           double xi_deg)
{
    double x = eta * cos(xi_deg * SHIMMY_RAD_PER_DEG), y = eta * sin(xi_deg * SHIMMY_RAD_PER_DEG);
    double a = s->a_m, sg = s->sigma_m, tp = s->tp_m;
    return x * x + y * y + (sg + a - tp) * x +
           (lambda / (2.0 * M_PI) - 2.0 * M_PI * sg * (tp + a) / lambda) * y -
           tp * (sg + a);
}

static json_t *wave_json(const testdata_wave *w)
{
    json_t *o = json_object();
    setn(o, "amplitude_at_t_ref", w->amp);
    setn(o, "growth_per_s", w->growth_per_s);
    setn(o, "t_ref_s", w->t_ref_s);
    setn(o, "t_start_s", w->win.t_start_s);
    setn(o, "interior_start_s", w->win.t_in_s);
    setn(o, "interior_end_s", w->win.t_out_s);
    setn(o, "t_end_s", w->win.t_end_s);
    setn(o, "f0_hz", w->f0_hz);
    setn(o, "f1_hz_per_s", w->f1_hz_per_s);
    setn(o, "df_hz", w->df_hz);
    setn(o, "t_f_s", w->t_f_s);
    setn(o, "tau_f_s", w->tau_f_s);
    setn(o, "theta0_rad", w->phase0_rad);
    return o;
}

static json_t *event_json(const testdata_scenario *s)
{
    const testdata_event *e = &s->event;
    json_t *o = json_object();
    json_object_set_new(o, "present", json_boolean(e->present));
    if (!e->present)
        return o;
    const testdata_wave *w = &e->yaw;
    setn(o, "t_start_s", w->win.t_start_s);
    setn(o, "t_end_s", w->win.t_end_s);
    setn(o, "interior_start_s", w->win.t_in_s);
    setn(o, "interior_end_s", w->win.t_out_s);
    setn(o, "t_ref_s", w->t_ref_s);
    setn(o, "yaw_amplitude_at_t_ref_rad", w->amp);
    setn(o, "growth_per_s", w->growth_per_s);
    sets(o, "envelope_law",
         "A(t) = A0 exp(g (t - t_ref)) w(t); w = 1 on the interior, septic "
         "smootherstep 35u^4 - 84u^5 + 70u^6 - 20u^7 from 0 on [t_start, interior_start] and "
         "back to 0 on [interior_end, t_end]");
    json_t *f = json_object();
    sets(f, "formula",
         "f(t) = f0 + f1 (t - t_ref) + (df/2) tanh((t - t_f) / tau_f); theta' = 2 pi f, "
         "theta(t_ref) = theta0");
    setn(f, "f0_hz", w->f0_hz);
    setn(f, "f1_hz_per_s", w->f1_hz_per_s);
    setn(f, "df_hz", w->df_hz);
    setn(f, "t_f_s", w->t_f_s);
    setn(f, "tau_f_s", w->tau_f_s);
    setn(f, "theta0_rad", w->phase0_rad);
    json_object_set_new(f, "wheel_locked", json_boolean(e->wheel_locked));
    json_object_set_new(o, "frequency_law", f);
    sets(o, "wavelength_law", "lambda(t) = V(t) / f(t) (ground_speed_law, frequency_law)");
    sets(o, "motion",
         "psi = A sin(theta); y_c = eta A sin(theta + xi); phi = rho A sin(theta + zeta); "
         "y_axle = y_c - R phi");
    setn(o, "eta_m", e->eta_m);
    setn(o, "eta_over_a", e->eta_m / s->a_m);
    setn(o, "xi_deg", e->xi_deg);
    json_t *roll = json_object();
    setn(roll, "ratio_rad_per_rad", e->roll_ratio);
    setn(roll, "phase_deg", e->roll_phase_deg);
    json_object_set_new(o, "roll", roll);
    /* The axle-centre phasor relative to psi: eta e^{j xi} - R rho e^{j zeta}. */
    double re = e->eta_m * cos(e->xi_deg * SHIMMY_RAD_PER_DEG) -
                s->loaded_radius_m * e->roll_ratio * cos(e->roll_phase_deg * SHIMMY_RAD_PER_DEG);
    double im = e->eta_m * sin(e->xi_deg * SHIMMY_RAD_PER_DEG) -
                s->loaded_radius_m * e->roll_ratio * sin(e->roll_phase_deg * SHIMMY_RAD_PER_DEG);
    double xa = atan2(im, re) / SHIMMY_RAD_PER_DEG;
    json_t *axle = json_object();
    setn(axle, "eta_m", hypot(re, im));
    setn(axle, "xi_deg", xa < 0.0 ? xa + 360.0 : xa);
    json_object_set_new(o, "axle", axle);
    double f_mid = testdata_event_frequency(s, 0.5 * (w->win.t_in_s + w->win.t_out_s));
    double wd = 2.0 * M_PI * f_mid;
    setn(o, "damping_ratio",
         w->growth_per_s == 0.0 ? 0.0 : -w->growth_per_s / hypot(w->growth_per_s, wd));

    /* Ranges over the interior and a table over the whole event. */
    double fmin = INFINITY, fmax = -INFINITY, lmin = INFINITY, lmax = -INFINITY;
    double vmin = INFINITY, vmax = -INFINITY;
    int inside_all = 1;
    json_t *table = json_array();
    size_t nrow = (size_t)floor((w->win.t_end_s - w->win.t_start_s) / TABLE_STEP_S) + 1;
    for (size_t i = 0; i < nrow; i++) {
        double t = w->win.t_start_s + (double)i * TABLE_STEP_S;
        double fr = testdata_event_frequency(s, t), v = testdata_ground_speed(s, t);
        double lam = v / fr, inside = circle_value(s, lam, e->eta_m, e->xi_deg) < 0.0;
        testdata_kin env;
        testdata_wave_envelope(w, t, &env);
        json_t *row = json_object();
        setn(row, "t_s", t);
        setn(row, "f_hz", fr);
        setn(row, "v_mps", v);
        setn(row, "lambda_m", lam);
        setn(row, "amp_psi_rad", env.v);
        setn(row, "amp_y_c_m", e->eta_m * env.v);
        setn(row, "amp_phi_rad", e->roll_ratio * env.v);
        json_object_set_new(row, "inside_straight_tangent", json_boolean(inside));
        json_array_append_new(table, row);
        if (t >= w->win.t_in_s && t <= w->win.t_out_s) {
            fmin = fmin < fr ? fmin : fr;
            fmax = fmax > fr ? fmax : fr;
            lmin = lmin < lam ? lmin : lam;
            lmax = lmax > lam ? lmax : lam;
            vmin = vmin < v ? vmin : v;
            vmax = vmax > v ? vmax : v;
            inside_all = inside_all && inside;
        }
    }
    json_t *in = json_object();
    setn(in, "f_min_hz", fmin);
    setn(in, "f_max_hz", fmax);
    setn(in, "v_min_mps", vmin);
    setn(in, "v_max_mps", vmax);
    setn(in, "lambda_min_m", lmin);
    setn(in, "lambda_max_m", lmax);
    setn(in, "lambda_over_a_min", lmin / s->a_m);
    setn(in, "lambda_over_a_max", lmax / s->a_m);
    json_object_set_new(in, "inside_straight_tangent", json_boolean(inside_all));
    sets(in, "note", "sampled every 0.05 s on the interior; inside = eq. 2.24 < 0 for "
                     "(eta, xi) of y_c at lambda = V/f with the tyre of this file");
    json_object_set_new(o, "interior", in);
    json_object_set_new(o, "table", table);
    return o;
}

static json_t *operating_json(const testdata_scenario *s, json_t *root)
{
    const testdata_speed_law *v = &s->speed;
    json_t *g = json_object();
    sets(g, "formula", "V(t) = v_td - d1 (t - t_td) - (d2 - d1) [L(t) - L(t_td)], "
                       "L(t) = tau_b ln(1 + exp((t - t_b) / tau_b))");
    setn(g, "v_td_mps", v->v_td_mps);
    setn(g, "t_td_s", s->landing.t_td1_s);
    setn(g, "d1_mps2", v->d1_mps2);
    setn(g, "d2_mps2", v->d2_mps2);
    setn(g, "t_b_s", v->t_b_s);
    setn(g, "tau_b_s", v->tau_b_s);
    json_object_set_new(root, "ground_speed_law", g);

    json_t *l = json_object();
    setn(l, "t_touchdown_s", s->landing.t_td1_s);
    json_object_set_new(l, "bounce", json_boolean(s->landing.bounce));
    setn(l, "t_liftoff_s", s->landing.bounce ? s->landing.t_lo1_s : NAN);
    setn(l, "t_second_contact_s", s->landing.bounce ? s->landing.t_td2_s : NAN);
    json_object_set_new(root, "landing", l);

    json_t *w = json_object();
    sets(w, "model", "smootherstep spin-up over spinup_s to first_fraction V/R_e on the "
                     "first contact (V/R_e without bounce), exp(-t/air_tau) airborne, "
                     "V/R_e after the second contact; index 0 inboard, 1 outboard");
    json_t *ff = json_array(), *su = json_array();
    for (int i = 0; i < 2; i++) {
        json_array_append_new(ff, num(s->wheels.first_fraction[i]));
        json_array_append_new(su, num(s->wheels.spinup_s[i]));
    }
    json_object_set_new(w, "first_fraction", ff);
    json_object_set_new(w, "spinup_s", su);
    setn(w, "air_tau_s", s->wheels.air_tau_s);
    json_object_set_new(root, "wheels", w);

    const testdata_strut *st = &s->strut;
    json_t *sj = json_object();
    sets(sj, "deflection_model",
         "on the ground: sum of bumps h sin^2(pi (t - t0)/duration) + ext S((t - "
         "t_last_contact)/settle_s) + rise (1 + tanh((t - t_f)/tau_f))/2 + dump "
         "S((t - t_dump)/dump_s); 0 airborne");
    json_t *bumps = json_array();
    for (size_t i = 0; i < st->n_bumps; i++) {
        json_t *b = json_object();
        setn(b, "t0_s", st->bumps[i].t0_s);
        setn(b, "duration_s", st->bumps[i].duration_s);
        setn(b, "height_m", st->bumps[i].height_m);
        json_array_append_new(bumps, b);
    }
    json_object_set_new(sj, "bumps", bumps);
    setn(sj, "ext_m", st->ext_m);
    setn(sj, "settle_s", st->settle_s);
    setn(sj, "rise_m", st->rise_m);
    setn(sj, "t_f_s", st->t_f_s);
    setn(sj, "tau_f_s", st->tau_f_s);
    setn(sj, "dump_m", st->dump_m);
    setn(sj, "t_dump_s", st->t_dump_s);
    setn(sj, "dump_s", st->dump_s);
    sets(sj, "pressure_model", "eq. 5.1: gauge pressure P = P0 (V0 / (V0 - A0 s))^n - P_b");
    setn(sj, "p0_pa", st->p0_pa);
    setn(sj, "pb_pa", st->pb_pa);
    setn(sj, "a0_m2", st->a0_m2);
    setn(sj, "v0_m3", st->v0_m3);
    setn(sj, "n_polytropic", st->n_poly);
    json_object_set_new(root, "strut", sj);

    json_t *lat = json_array();
    for (size_t i = 0; i < s->n_sines; i++) {
        json_t *o = json_object();
        setn(o, "amp_m", s->lateral[i].amp);
        setn(o, "f_hz", s->lateral[i].f_hz);
        setn(o, "phase_rad", s->lateral[i].phase_rad);
        json_array_append_new(lat, o);
    }
    json_object_set_new(root, "aircraft_lateral", lat);
    json_t *fa = json_array();
    for (size_t i = 0; i < s->n_waves; i++)
        json_array_append_new(fa, wave_json(&s->fore_aft[i]));
    json_object_set_new(root, "fore_aft", fa);
    return root;
}

static json_t *sensors_json(const testdata_scenario *s)
{
    json_t *a = json_array();
    for (size_t k = 0; k < s->n_sensors; k++) {
        const testdata_sensor *c = &s->sensors[k];
        json_t *o = json_object();
        sets(o, "name", c->name);
        sets(o, "role", quantity_name(c->quantity));
        if (c->quantity == TESTDATA_Q_ACCELERATION) {
            json_object_set_new(o, "position_m", vec3(c->position_m));
            json_object_set_new(o, "axis", vec3(c->axis));
        }
        if (c->quantity == TESTDATA_Q_WHEEL_SPEED)
            sets(o, "wheel", c->wheel == 0 ? "inboard" : "outboard");
        sets(o, "unit", c->unit);
        setn(o, "si_per_unit", c->si_per_unit);
        setn(o, "noise_sd", s->noise ? c->noise_sd : 0.0);
        setn(o, "bias", s->noise ? c->bias : 0.0);
        setn(o, "drift_per_s", s->noise ? c->drift_per_s : 0.0);
        json_array_append_new(a, o);
    }
    return a;
}

static json_t *faults_json(const testdata_scenario *s)
{
    json_t *o = json_object();
    if (s->faults && s->clip.present) {
        json_t *c = json_object();
        sets(c, "channel", s->sensors[s->clip.sensor].name);
        setn(c, "t_s", s->clip.t_s);
        setn(c, "level", s->clip.level);
        sets(c, "unit", s->sensors[s->clip.sensor].unit);
        sets(c, "model", "samples with t >= t_s are clamped to [-level, level]; level = "
                         "max |clean reading| before t_s + |bias| + |drift| (t_s - "
                         "t_start) + 6 noise_sd, above every sample before t_s");
        json_object_set_new(o, "clip", c);
    } else {
        json_object_set_new(o, "clip", json_null());
    }
    json_t *d = json_array();
    for (size_t i = 0; s->faults && i < s->n_dropouts; i++) {
        json_t *x = json_object();
        sets(x, "channel", s->sensors[s->dropouts[i].sensor].name);
        setn(x, "t_start_s", s->dropouts[i].t_start_s);
        setn(x, "t_end_s", s->dropouts[i].t_end_s);
        json_array_append_new(d, x);
    }
    json_object_set_new(o, "dropouts", d);
    return o;
}

shimmy_status testdata_truth_write(const testdata_scenario *scn_in, const char *recording,
                                   const char *path, char *err, size_t errlen)
{
    testdata_scenario s = *scn_in;
    shimmy_status st = testdata_scenario_check(&s, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    json_t *root = json_object();
    sets(root, "format", "shimmy-truth-1");
    sets(root, "generator", "shimmy simulate");
    sets(root, "scenario", s.name);
    json_object_set_new(root, "seed", json_integer((json_int_t)s.seed));
    sets(root, "description", s.description);
    sets(root, "expected_verdict", s.expected_verdict);
    sets(root, "recording", recording);
    setn(root, "sample_rate_hz", s.rate_hz);
    setn(root, "t_start_s", s.t_start_s);
    setn(root, "t_end_s", s.t_end_s);
    json_object_set_new(
        root, "n_samples",
        json_integer((json_int_t)llround((s.t_end_s - s.t_start_s) * s.rate_hz) + 1));
    sets(root, "time_channel", "time");
    sets(root, "acceleration_model",
         "linear small-angle rigid body: reading = n . (a + alpha x r), a = (x_axle'' + "
         "V', y_axle'' + y_aircraft'', 0), alpha = (phi'', 0, psi''); no centripetal "
         "term, no gravity; divided by si_per_unit, then + bias + drift (t - t_start) + "
         "noise, then faults");
    json_t *gear = json_object();
    setn(gear, "loaded_radius_m", s.loaded_radius_m);
    setn(gear, "rolling_radius_m", s.rolling_radius_m);
    json_object_set_new(root, "gear", gear);
    json_t *tyre = json_object();
    setn(tyre, "a_m", s.a_m);
    setn(tyre, "sigma_m", s.sigma_m);
    setn(tyre, "t_p_m", s.tp_m);
    setn(tyre, "sigma_over_a", s.sigma_m / s.a_m);
    setn(tyre, "t_p_over_a", s.tp_m / s.a_m);
    if (s.tyre_r0_m > 0.0) { /* tyre load */
        setn(tyre, "unloaded_radius_m", s.tyre_r0_m);
        setn(tyre, "vertical_stiffness_npm", s.tyre_cz_npm);
        json_object_set_new(tyre, "wheels_per_strut", json_integer(s.wheels_per_strut));
    }
    json_object_set_new(root, "tyre", tyre);
    json_object_set_new(root, "event", event_json(&s));
    operating_json(&s, root);
    json_object_set_new(root, "sensors", sensors_json(&s));
    json_object_set_new(root, "noise", json_boolean(s.noise));
    json_object_set_new(root, "faults", faults_json(&s));
    json_t *var = json_array();
    for (size_t i = 0; i < s.n_varied; i++) {
        json_t *o = json_object();
        sets(o, "name", s.varied[i].name);
        setn(o, "value", s.varied[i].value);
        setn(o, "lo", s.varied[i].lo);
        setn(o, "hi", s.varied[i].hi);
        json_array_append_new(var, o);
    }
    json_object_set_new(root, "varied", var);

    shimmy_afile af;
    st = shimmy_afile_open(&af, path, err, errlen);
    if (st == SHIMMY_OK) {
        if (json_dumpf(root, af.fp, JSON_INDENT(1) | JSON_REAL_PRECISION(17)) != 0 ||
            fputc('\n', af.fp) == EOF) {
            shimmy_afile_abort(&af);
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot write the truth file",
                             path);
        } else {
            st = shimmy_afile_commit(&af, err, errlen);
        }
    }
    json_decref(root);
    return st;
}
