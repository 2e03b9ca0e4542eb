/* scenarios.c - the table of scenarios: each a documented parameter set
 * (testdata/README.md) with the parameters a seed varies and their ranges.
 * Seed 0 is the nominal set; another seed draws each varied parameter
 * uniformly in its range (xoshiro256** stream of the seed), and places the
 * random runway bumps. */
#include "common/numeric.h"
#include "testdata/testdata.h"
#include "testdata/td_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>


/* ------------------------------------------------------------- helpers -- */

typedef struct builder {
    testdata_scenario *scn;
    td_rng vary;  /* draws the varied parameters */
    td_rng bumps; /* places the runway bumps (also for seed 0) */
} builder;

/* The nominal value for seed 0, else uniform in [lo, hi]; recorded. */
static double vary(builder *b, const char *name, double nominal, double lo, double hi)
{
    testdata_scenario *s = b->scn;
    double v = s->seed == 0 ? nominal : td_rng_range(&b->vary, lo, hi);
    if (s->n_varied < TESTDATA_MAX_VARIED) {
        testdata_varied *p = &s->varied[s->n_varied++];
        snprintf(p->name, sizeof p->name, "%s", name);
        p->value = v;
        p->lo = lo;
        p->hi = hi;
    }
    return v;
}

static double si_per_unit(const char *unit)
{
    static const struct {
        const char *unit;
        double si;
    } table[] = {{"g", TESTDATA_G0}, {"m/s^2", 1.0},  {"rad/s", 1.0},
                 {"rpm", 2.0 * M_PI / 60.0}, {"m/s", 1.0}, {"kt", 1852.0 / 3600.0},
                 {"mm", 1e-3},        {"bar", 1e5}};
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(unit, table[i].unit) == 0)
            return table[i].si;
    return NAN;
}

static testdata_sensor *add_sensor(testdata_scenario *s, const char *name,
                                   testdata_quantity q, const char *unit, double noise_sd,
                                   double bias, double drift)
{
    if (s->n_sensors >= TESTDATA_MAX_SENSORS)
        return NULL;
    testdata_sensor *k = &s->sensors[s->n_sensors++];
    memset(k, 0, sizeof *k);
    snprintf(k->name, sizeof k->name, "%s", name);
    snprintf(k->unit, sizeof k->unit, "%s", unit);
    k->quantity = q;
    k->si_per_unit = si_per_unit(unit);
    k->noise_sd = noise_sd;
    k->bias = bias;
    k->drift_per_s = drift;
    return k;
}

static void add_accel(testdata_scenario *s, const char *name, double x, double y, double z,
                      double nx, double ny, double nz, const char *unit, double noise_sd,
                      double bias, double drift)
{
    testdata_sensor *k =
        add_sensor(s, name, TESTDATA_Q_ACCELERATION, unit, noise_sd, bias, drift);
    if (k == NULL)
        return;
    k->position_m[0] = x;
    k->position_m[1] = y;
    k->position_m[2] = z;
    k->axis[0] = nx;
    k->axis[1] = ny;
    k->axis[2] = nz;
}

static void add_wheel(testdata_scenario *s, const char *name, int wheel, const char *unit,
                      double noise_sd)
{
    testdata_sensor *k = add_sensor(s, name, TESTDATA_Q_WHEEL_SPEED, unit, noise_sd, 0, 0);
    if (k != NULL)
        k->wheel = wheel;
}

/* Index of sensor `name` (it exists: the table is static). */
static size_t sensor_index(const testdata_scenario *s, const char *name)
{
    for (size_t i = 0; i < s->n_sensors; i++)
        if (strcmp(s->sensors[i].name, name) == 0)
            return i;
    return 0;
}

static void add_dropout(testdata_scenario *s, const char *sensor, double t0, double t1)
{
    if (s->n_dropouts >= TESTDATA_MAX_DROPOUTS)
        return;
    s->dropouts[s->n_dropouts++] =
        (testdata_dropout){.sensor = sensor_index(s, sensor), .t_start_s = t0, .t_end_s = t1};
}

/* A fore-aft transient of the gear: a damped oscillation of amplitude amp
 * (m) at f_hz starting at t0 (spin-up spring-back, runway bump). */
static void add_fore_aft(testdata_scenario *s, double t0, double amp, double f_hz,
                         double decay_per_s, double length_s)
{
    if (s->n_waves >= TESTDATA_MAX_WAVES)
        return;
    double t_in = t0 + 0.25 / f_hz; /* a quarter period onset */
    s->fore_aft[s->n_waves++] = (testdata_wave){
        .amp = amp,
        .growth_per_s = -decay_per_s,
        .t_ref_s = t_in,
        .win = {t0, t_in, t_in, t0 + length_s},
        .f0_hz = f_hz,
        .tau_f_s = 1.0,
    };
}

static void add_bump(testdata_scenario *s, double t0, double duration, double height)
{
    testdata_strut *st = &s->strut;
    if (st->n_bumps >= TESTDATA_MAX_BUMPS)
        return;
    st->bumps[st->n_bumps++] =
        (testdata_bump){.t0_s = t0, .duration_s = duration, .height_m = height};
}

/* Runway unevenness: on the ground between t_from and t_to, about every
 * `interval` s, a strut bump of 1-4 mm (scaled) and a small fore-aft
 * transient (0.2-0.8 mm at 9-12 Hz). */
static void add_runway_bumps(builder *b, double t_from, double t_to, double interval,
                             double scale)
{
    testdata_scenario *s = b->scn;
    for (double t = t_from + td_rng_range(&b->bumps, 0.2, 1.0) * interval; t < t_to;
         t += td_rng_range(&b->bumps, 0.6, 1.4) * interval) {
        double dur = td_rng_range(&b->bumps, 0.12, 0.20);
        double h = scale * td_rng_range(&b->bumps, 1e-3, 4e-3);
        double amp = scale * td_rng_range(&b->bumps, 0.2e-3, 0.8e-3);
        double f = td_rng_range(&b->bumps, 9.0, 12.0);
        if (!testdata_on_ground(s, t) || !testdata_on_ground(s, t + dur))
            continue;
        add_bump(s, t, dur, h);
        add_fore_aft(s, t, amp, f, 12.0, 0.6);
    }
}

/* The lateral motion of the aircraft itself, below 2 Hz. */
static void add_aircraft_lateral(builder *b)
{
    static const double f[] = {0.35, 0.9, 1.7}, amp[] = {0.020, 0.006, 0.002};
    testdata_scenario *s = b->scn;
    s->n_sines = 0;
    for (size_t i = 0; i < 3; i++)
        s->lateral[s->n_sines++] = (testdata_sine){
            .amp = amp[i], .f_hz = f[i],
            .phase_rad = td_rng_range(&b->bumps, 0.0, 2.0 * M_PI)};
}

/* Defaults shared by every scenario (overridden below). */
static void base(testdata_scenario *s)
{
    s->rate_hz = 1024.0;
    s->loaded_radius_m = 0.52;
    s->rolling_radius_m = 0.55;
    s->a_m = 0.085;
    s->sigma_m = 3.0 * s->a_m;
    s->tp_m = 0.5 * s->a_m;
    s->noise = 1;
    s->faults = 1;
    s->wheels = (testdata_wheels){
        .first_fraction = {1.0, 1.0}, .spinup_s = {0.10, 0.14}, .air_tau_s = 15.0};
    s->speed.tau_b_s = 0.4;
    /* Eq. 5.1 constants: a 150 mm piston, gas column 0.45 m long, 30 bar
     * (absolute) precharge, open strut (n = 1.1, rapid compression). */
    s->strut.p0_pa = 30e5;
    s->strut.pb_pa = 101325.0;
    s->strut.a0_m2 = M_PI * 0.075 * 0.075;
    s->strut.v0_m3 = 0.45 * s->strut.a0_m2;
    s->strut.n_poly = 1.1;
    s->strut.settle_s = 0.8;
    s->strut.tau_f_s = 1.0;
    s->strut.dump_s = 1.0;
}

/* The channels every scenario records besides the accelerometers. */
static void add_operating(testdata_scenario *s, const char *wheel_unit,
                          const char *speed_unit)
{
    double wn = strcmp(wheel_unit, "rpm") == 0 ? 3.0 : 0.3;
    double vn = strcmp(speed_unit, "kt") == 0 ? 0.1 : 0.05;
    add_wheel(s, "WS_IB", 0, wheel_unit, wn);
    add_wheel(s, "WS_OB", 1, wheel_unit, wn);
    add_sensor(s, "GS", TESTDATA_Q_GROUND_SPEED, speed_unit, vn, 0, 0);
    add_sensor(s, "STRUT_DEFL", TESTDATA_Q_STRUT_DEFLECTION, "mm", 0.2, 0, 0);
    add_sensor(s, "STRUT_P", TESTDATA_Q_STRUT_PRESSURE, "bar", 0.05, 0, 0);
}

/* Spring-back of the gear on the drag of wheel spin-up at each contact. */
static void add_spring_back(testdata_scenario *s, double t, double amp)
{
    add_fore_aft(s, t, amp, 7.5, 5.0, 1.2);
}

/* A landing without bounce at t_td, strut compressing to ext after a bump. */
static void simple_landing(builder *b, double t_td, double ext, double bump)
{
    testdata_scenario *s = b->scn;
    s->landing = (testdata_landing){.t_td1_s = t_td, .bounce = 0};
    add_bump(s, t_td, 0.4, bump);
    s->strut.ext_m = ext;
    add_spring_back(s, t_td, 4e-3);
}

/* ----------------------------------------------------------- scenarios -- */

/* Section 6.1, flight 228 rec. 23. */
static void make_flight228(builder *b)
{
    testdata_scenario *s = b->scn;
    s->description = "section 6.1 (flight 228, rec. 23): bounce, asymmetric spin-up, "
                     "shimmy from t = 16 s, lateral channel clipped after t = 18 s";
    s->expected_verdict = "shimmy";
    s->t_start_s = 10.0;
    s->t_end_s = 25.0;
    s->landing = (testdata_landing){
        .t_td1_s = 12.6, .bounce = 1, .t_lo1_s = 12.85, .t_td2_s = 14.8};
    s->wheels.first_fraction[0] = 1.0;  /* inboard spins up completely */
    s->wheels.first_fraction[1] = 0.35; /* outboard reaches 35 % (figure 6.6) */
    s->wheels.spinup_s[0] = s->wheels.spinup_s[1] = 0.10;
    /* Tyre load: a 44 in (R0 = 0.56 m) main-gear tyre, twin wheels. Over
     * 16.0-17.6 s the strut pressure (eq. 5.1, 8-28 mm deflection, about
     * 30.4 bar gauge) gives F_z = 26.8 kN per tyre; c_z = 1.93 MN/m makes
     * delta = 13.9 mm and a = 85 mm by eq. 4.85, the value of section 6.1. */
    s->tyre_r0_m = 0.56;
    s->tyre_cz_npm = 1.93e6;
    s->wheels_per_strut = 2;
    s->speed.v_td_mps = vary(b, "v_td_mps", 60.0, 57.0, 63.0);
    s->speed.d1_mps2 = 0.7;
    s->speed.d2_mps2 = 2.6;
    s->speed.t_b_s = 22.0; /* lift dumpers and thrust reversers */

    testdata_event *e = &s->event;
    e->present = 1;
    /* Draws in a fixed order (initialiser expressions are unsequenced). */
    double g = vary(b, "growth_per_s", log(7.0) / 1.6, log(5.0) / 1.6, log(9.0) / 1.6);
    double amp = vary(b, "yaw_amp_rad", 0.8 * SHIMMY_RAD_PER_DEG, 0.6 * SHIMMY_RAD_PER_DEG, 1.0 * SHIMMY_RAD_PER_DEG);
    double f_mid = vary(b, "f_mid_hz", 12.85, 12.7, 13.0);
    double df = vary(b, "df_hz", -1.3, -1.5, -1.1);
    e->yaw = (testdata_wave){
        .amp = amp,
        .growth_per_s = g,
        .t_ref_s = 16.0,
        /* Grows a further 2.4-fold after the interior, then decays smoothly. */
        .win = {15.4, 16.0, 17.6, 20.1},
        .f0_hz = f_mid,
        .f1_hz_per_s = 0.0,
        .df_hz = df,
        .t_f_s = 16.8,
        .tau_f_s = 0.35,
    };
    e->eta_m = vary(b, "eta_m", 0.45, 0.40, 0.50);
    e->xi_deg = vary(b, "xi_deg", 220.0, 212.0, 232.0);

    /* Strut: bumpy first contact, bounce, second contact and settling almost
     * fully extended, a 20 mm drift tied to the frequency drift (same tanh),
     * lift dumpers at 22 s. */
    add_bump(s, 12.6, 0.25, 0.045);
    add_bump(s, 14.8, 0.45, 0.075);
    add_bump(s, 15.25, 0.35, 0.012);
    s->strut.ext_m = 0.008;
    s->strut.settle_s = 0.6;
    s->strut.rise_m = 0.020;
    s->strut.t_f_s = e->yaw.t_f_s;
    s->strut.tau_f_s = e->yaw.tau_f_s;
    s->strut.dump_m = 0.13;
    s->strut.t_dump_s = 22.0;
    s->strut.dump_s = 2.5;
    add_spring_back(s, 12.6, 6e-3);
    add_spring_back(s, 14.8, 8e-3);
    add_runway_bumps(b, 15.5, 25.0, 1.5, 1.0);
    add_aircraft_lateral(b);

    /* Figure 6.4 layout, right-hand gear: inboard wheel at +y. */
    add_accel(s, "ACC_JD_X", 0.20, 0.0, 0.35, 1, 0, 0, "g", 0.05, 0.03, 0.001);
    add_accel(s, "ACC_JD_Y", 0.20, 0.0, 0.35, 0, -1, 0, "g", 0.05, -0.02, -0.001);
    add_accel(s, "ACC_WI_X", 0.0, 0.38, 0.0, 1, 0, 0, "g", 0.05, 0.01, 0.0005);
    add_accel(s, "ACC_WO_X", 0.0, -0.38, 0.0, 1, 0, 0, "g", 0.05, -0.015, 0.0005);
    add_operating(s, "rad/s", "m/s");

    s->clip = (testdata_clip){
        .present = 1, .sensor = sensor_index(s, "ACC_JD_Y"), .t_s = 18.0};
    add_dropout(s, "GS", 11.20, 11.25);
    add_dropout(s, "STRUT_P", 21.00, 21.08);
}

/* The generic shimmy layout: jacking dome in g, wheels in m/s^2 with the
 * outboard sensor mounted backwards. */
static void generic_layout(testdata_scenario *s, int roll)
{
    add_accel(s, "ACC_JD_X", 0.20, 0.0, 0.35, 1, 0, 0, "g", 0.03, 0.02, 0.0005);
    add_accel(s, "ACC_JD_Y", 0.20, 0.0, 0.35, 0, -1, 0, "g", 0.03, -0.01, 0.0005);
    add_accel(s, "ACC_WI_X", 0.0, 0.38, 0.0, 1, 0, 0, "m/s^2", 0.3, 0.1, 0.005);
    add_accel(s, "ACC_WO_X", 0.0, -0.38, 0.0, -1, 0, 0, "m/s^2", 0.3, -0.1, 0.005);
    if (roll)
        add_accel(s, "ACC_UP_Y", 0.10, 0.0, 1.10, 0, 1, 0, "m/s^2", 0.3, 0.05, 0.002);
    add_operating(s, "rpm", "kt");
}

static void growing_event(builder *b)
{
    testdata_scenario *s = b->scn;
    testdata_event *e = &s->event;
    e->present = 1;
    double amp = vary(b, "yaw_amp_rad", 0.3 * SHIMMY_RAD_PER_DEG, 0.2 * SHIMMY_RAD_PER_DEG, 0.4 * SHIMMY_RAD_PER_DEG);
    double g = vary(b, "growth_per_s", 0.8, 0.6, 1.0);
    double f0 = vary(b, "f0_hz", 11.0, 10.0, 12.0);
    e->yaw = (testdata_wave){
        .amp = amp,
        .growth_per_s = g,
        .t_ref_s = 5.0,
        .win = {4.4, 5.0, 7.5, 9.0},
        .f0_hz = f0,
        .f1_hz_per_s = -0.15,
        .tau_f_s = 1.0,
        .phase0_rad = 0.0,
    };
    e->eta_m = vary(b, "eta_m", 0.42, 0.36, 0.48);
    e->xi_deg = vary(b, "xi_deg", 225.0, 210.0, 240.0);
}

static void make_shimmy(builder *b)
{
    testdata_scenario *s = b->scn;
    s->description = "growing lateral-yaw oscillation inside the straight-tangent W = 0 "
                     "circle (sigma = 3a, t_p = 0.5a)";
    s->expected_verdict = "shimmy";
    s->t_start_s = 0.0;
    s->t_end_s = 12.0;
    double v_td = vary(b, "v_td_mps", 70.0, 65.0, 75.0);
    s->speed = (testdata_speed_law){.v_td_mps = v_td,
                                    .d1_mps2 = 1.2, .d2_mps2 = 1.2, .t_b_s = 100.0,
                                    .tau_b_s = 0.4};
    simple_landing(b, 2.0, 0.05, 0.06);
    growing_event(b);
    add_runway_bumps(b, 2.6, 12.0, 1.5, 1.0);
    add_aircraft_lateral(b);
    generic_layout(s, 0);
    add_dropout(s, "ACC_JD_X", 3.00, 3.05);
}

static void make_roll(builder *b)
{
    make_shimmy(b);
    testdata_scenario *s = b->scn;
    s->description = "like shimmy, with roll of the axle and a second lateral "
                     "accelerometer higher up (roll observable)";
    s->event.roll_ratio = vary(b, "roll_ratio", 0.35, 0.25, 0.45);
    s->event.roll_phase_deg = vary(b, "roll_phase_deg", 110.0, 80.0, 140.0);
    s->n_sensors = 0;
    generic_layout(s, 1);
}

static void make_damped(builder *b)
{
    testdata_scenario *s = b->scn;
    s->description = "a decaying lateral-yaw transient after a runway bump (stable gear, "
                     "outside the W = 0 circle)";
    s->expected_verdict = "damped";
    s->t_start_s = 0.0;
    s->t_end_s = 10.0;
    double v_td = vary(b, "v_td_mps", 65.0, 60.0, 70.0);
    s->speed = (testdata_speed_law){.v_td_mps = v_td,
                                    .d1_mps2 = 1.0, .d2_mps2 = 1.0, .t_b_s = 100.0,
                                    .tau_b_s = 0.4};
    simple_landing(b, 2.0, 0.05, 0.06);
    add_bump(s, 3.45, 0.15, 0.010); /* the disturbance */
    testdata_event *e = &s->event;
    e->present = 1;
    double amp = vary(b, "yaw_amp_rad", 1.5 * SHIMMY_RAD_PER_DEG, 1.0 * SHIMMY_RAD_PER_DEG, 2.0 * SHIMMY_RAD_PER_DEG);
    double g = vary(b, "growth_per_s", -3.0, -4.0, -2.0);
    double f0 = vary(b, "f0_hz", 14.0, 13.0, 15.0);
    e->yaw = (testdata_wave){
        .amp = amp,
        .growth_per_s = g,
        .t_ref_s = 3.58,
        .win = {3.5, 3.58, 5.0, 5.8},
        .f0_hz = f0,
        .tau_f_s = 1.0,
    };
    e->eta_m = vary(b, "eta_m", 0.25, 0.20, 0.30);
    e->xi_deg = vary(b, "xi_deg", 60.0, 40.0, 80.0);
    add_runway_bumps(b, 5.8, 10.0, 1.5, 1.0);
    add_aircraft_lateral(b);
    generic_layout(s, 0);
}

static void make_forced(builder *b)
{
    testdata_scenario *s = b->scn;
    s->description = "steady oscillation at the wheel-rotation frequency V / (2 pi R_e) "
                     "(wheel unbalance) while braking";
    s->expected_verdict = "forced";
    s->t_start_s = 0.0;
    s->t_end_s = 11.0;
    double d = vary(b, "d_mps2", 2.0, 1.5, 2.5);
    double v_td = vary(b, "v_td_mps", 65.0, 60.0, 70.0);
    s->speed = (testdata_speed_law){.v_td_mps = v_td,
                                    .d1_mps2 = d, .d2_mps2 = d, .t_b_s = 100.0,
                                    .tau_b_s = 0.4};
    simple_landing(b, 2.0, 0.05, 0.06);
    testdata_event *e = &s->event;
    e->present = 1;
    e->wheel_locked = 1;
    double t_ref = 3.6, re = s->rolling_radius_m;
    /* Constant deceleration: V is linear in t, so f = V / (2 pi R_e) is the
     * linear law f0 + f1 (t - t_ref) exactly. */
    double v_ref = s->speed.v_td_mps - d * (t_ref - s->landing.t_td1_s);
    double amp = vary(b, "yaw_amp_rad", 0.25 * SHIMMY_RAD_PER_DEG, 0.15 * SHIMMY_RAD_PER_DEG, 0.35 * SHIMMY_RAD_PER_DEG);
    e->yaw = (testdata_wave){
        .amp = amp,
        .growth_per_s = 0.0,
        .t_ref_s = t_ref,
        .win = {3.0, t_ref, 9.6, 10.4},
        .f0_hz = v_ref / (2.0 * M_PI * re),
        .f1_hz_per_s = -d / (2.0 * M_PI * re),
        .tau_f_s = 1.0,
    };
    e->eta_m = vary(b, "eta_m", 0.15, 0.10, 0.20);
    e->xi_deg = vary(b, "xi_deg", 30.0, 0.0, 60.0);
    add_runway_bumps(b, 2.6, 11.0, 1.5, 1.0);
    add_aircraft_lateral(b);
    generic_layout(s, 0);
}

static void make_quiet(builder *b)
{
    testdata_scenario *s = b->scn;
    s->description = "a landing with runway bumps and noise, no oscillation";
    s->expected_verdict = "none";
    s->t_start_s = 0.0;
    s->t_end_s = 10.0;
    double v_td = vary(b, "v_td_mps", 65.0, 60.0, 70.0);
    s->speed = (testdata_speed_law){.v_td_mps = v_td,
                                    .d1_mps2 = 1.5, .d2_mps2 = 1.5, .t_b_s = 100.0,
                                    .tau_b_s = 0.4};
    simple_landing(b, 2.0, 0.05, 0.06);
    add_runway_bumps(b, 2.6, 10.0, vary(b, "bump_interval_s", 0.8, 0.5, 1.2), 2.0);
    add_aircraft_lateral(b);
    generic_layout(s, 0);
    add_dropout(s, "ACC_WI_X", 6.00, 6.02);
}

static const struct {
    const char *name;
    void (*make)(builder *);
    const char *summary;
} scenarios[] = {
    {"flight228", make_flight228, "section 6.1 event: shimmy after a bounced landing"},
    {"shimmy", make_shimmy, "growing oscillation inside the W = 0 circle"},
    {"damped", make_damped, "decaying lateral-yaw transient after a disturbance"},
    {"forced", make_forced, "oscillation locked to the wheel rotation (unbalance)"},
    {"quiet", make_quiet, "bumps and noise, no oscillation"},
    {"roll", make_roll, "like shimmy, with axle roll and a second lateral sensor"},
};
#define N_SCENARIOS (sizeof scenarios / sizeof scenarios[0])

const char *const *testdata_scenario_names(void)
{
    static const char *names[N_SCENARIOS + 1];
    for (size_t i = 0; i < N_SCENARIOS; i++)
        names[i] = scenarios[i].name;
    names[N_SCENARIOS] = NULL;
    return names;
}

const char *testdata_scenario_summary(const char *name)
{
    for (size_t i = 0; i < N_SCENARIOS; i++)
        if (strcmp(name, scenarios[i].name) == 0)
            return scenarios[i].summary;
    return NULL;
}

double testdata_scenario_varied(const testdata_scenario *scn, const char *name)
{
    for (size_t i = 0; i < scn->n_varied; i++)
        if (strcmp(scn->varied[i].name, name) == 0)
            return scn->varied[i].value;
    return NAN;
}

static int window_ok(const testdata_window *w)
{
    return isfinite(w->t_start_s) && isfinite(w->t_end_s) && w->t_start_s < w->t_in_s &&
           w->t_in_s <= w->t_out_s && w->t_out_s < w->t_end_s;
}

static int wave_ok(const testdata_wave *w)
{
    return window_ok(&w->win) && w->amp >= 0.0 && isfinite(w->growth_per_s) &&
           w->tau_f_s > 0.0 && isfinite(w->f0_hz);
}

shimmy_status testdata_scenario_check(testdata_scenario *s, char *err, size_t errlen)
{
    if (!(s->rate_hz > 0.0) || !isfinite(s->rate_hz))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "scenario %s: sample rate %g Hz must be positive", s->name,
                           s->rate_hz);
    if (!(s->t_end_s > s->t_start_s) || (s->t_end_s - s->t_start_s) * s->rate_hz > 1e8)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "scenario %s: span %g..%g s at %g Hz is empty or too long",
                           s->name, s->t_start_s, s->t_end_s, s->rate_hz);
    if (s->event.present && !wave_ok(&s->event.yaw))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "scenario %s: event window or frequency law is not valid "
                           "(need start < interior start <= interior end < end, tau_f > 0)",
                           s->name);
    for (size_t i = 0; i < s->n_waves; i++)
        if (!wave_ok(&s->fore_aft[i]))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "scenario %s: fore-aft transient %zu is not valid", s->name,
                               i);
    const testdata_landing *l = &s->landing;
    if (l->bounce && !(l->t_td1_s < l->t_lo1_s && l->t_lo1_s < l->t_td2_s))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "scenario %s: bounce times must be ordered", s->name);
    if (!(s->speed.tau_b_s > 0.0) || !(s->rolling_radius_m > 0.0) ||
        !(s->wheels.spinup_s[0] > 0.0) || !(s->wheels.spinup_s[1] > 0.0) ||
        !(s->wheels.air_tau_s > 0.0) || !(s->strut.settle_s > 0.0) ||
        !(s->strut.tau_f_s > 0.0) || !(s->strut.dump_s > 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "scenario %s: a time constant or radius is not positive",
                           s->name);
    if (s->n_sensors == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "scenario %s: no sensors",
                           s->name);
    for (size_t k = 0; k < s->n_sensors; k++) {
        const testdata_sensor *c = &s->sensors[k];
        if (!(c->si_per_unit > 0.0))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "scenario %s: sensor %s: unit '%s' is not known", s->name,
                               c->name, c->unit);
        if (c->quantity == TESTDATA_Q_ACCELERATION) {
            double n2 = c->axis[0] * c->axis[0] + c->axis[1] * c->axis[1] +
                        c->axis[2] * c->axis[2];
            if (fabs(n2 - 1.0) > 1e-12)
                return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                   "scenario %s: sensor %s: axis is not a unit vector",
                                   s->name, c->name);
        }
    }
    if (s->clip.present) {
        if (s->clip.sensor >= s->n_sensors || !(s->clip.t_s > s->t_start_s))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "scenario %s: clipping fault is not valid", s->name);
        s->clip.level = td_clip_level(s);
    }
    for (size_t d = 0; d < s->n_dropouts; d++)
        if (s->dropouts[d].sensor >= s->n_sensors)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "scenario %s: dropout %zu names no sensor", s->name, d);
    return SHIMMY_OK;
}

shimmy_status testdata_scenario_make(const char *name, uint64_t seed,
                                     testdata_scenario *scn, char *err, size_t errlen)
{
    for (size_t i = 0; i < N_SCENARIOS; i++) {
        if (strcmp(name, scenarios[i].name) != 0)
            continue;
        memset(scn, 0, sizeof *scn);
        snprintf(scn->name, sizeof scn->name, "%s", name);
        scn->seed = seed;
        base(scn);
        builder b = {.scn = scn};
        td_rng_seed_label(&b.vary, seed, name);
        char label[TESTDATA_NAME_MAX + 8];
        snprintf(label, sizeof label, "%s/bumps", name);
        td_rng_seed_label(&b.bumps, seed, label);
        scenarios[i].make(&b);
        return testdata_scenario_check(scn, err, errlen);
    }
    char list[256] = "";
    size_t used = 0;
    for (size_t i = 0; i < N_SCENARIOS && used < sizeof list; i++) {
        int k = snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "",
                         scenarios[i].name);
        if (k < 0)
            break;
        used += (size_t)k;
    }
    return shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND,
                       "unknown scenario '%s' (known: %s)", name, list);
}
