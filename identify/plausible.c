/* plausible.c - does the gear file fit the recording? Sensor positions,
 * longitudinal accelerometers against the ground speed's deceleration,
 * wheel speed x rolling radius against the ground speed, the least-squares
 * residual of a redundant layout, and the roll bound (identify.h, section
 * "plausibility"). */
#include <complex.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/numeric.h"
#include "identify/identify.h"

void ident_plaus_params_init(ident_plaus_params *p)
{
    p->position_warn_m = 3.0;
    p->position_error_m = 20.0;
    p->bin_s = 0.5;
    p->v_min_mps = 5.0;
    p->decel_min_mps2 = 0.3;
    p->gain_tol = 0.5;
    p->wheel_tol = 0.1;
    p->residual_tol = 0.25;
    p->roll_ratio = 0.5;
    p->axis_sensitivity = 1;
    p->axis_reuse = 1;
    p->threads = 0;
}

void ident_plaus_init(ident_plaus *pl)
{
    memset(pl, 0, sizeof *pl);
    pl->roll.computed = 0;
}

const char *ident_plaus_level_name(ident_plaus_level level)
{
    switch (level) {
    case IDENT_PLAUS_NOTE:
        return "note";
    case IDENT_PLAUS_WARNING:
        return "warning";
    case IDENT_PLAUS_ERROR:
        return "error";
    }
    return "note";
}

int ident_plaus_worst(const ident_plaus *pl)
{
    int w = -1;
    for (size_t i = 0; i < pl->n; i++)
        if ((int)pl->items[i].level > w)
            w = (int)pl->items[i].level;
    return w;
}

static void add(ident_plaus *out, ident_plaus_level level, const char *check,
                const char *channel, const char *fmt, ...) SHIMMY_PRINTF(5, 6);
static void add(ident_plaus *out, ident_plaus_level level, const char *check,
                const char *channel, const char *fmt, ...)
{
    if (out->n >= IDENT_PLAUS_MAX)
        return;
    ident_plaus_item *it = &out->items[out->n++];
    it->level = level;
    snprintf(it->check, sizeof it->check, "%s", check);
    snprintf(it->channel, sizeof it->channel, "%s", channel ? channel : "");
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(it->text, sizeof it->text, fmt, ap);
    va_end(ap);
}

/* ------------------------------------------------------------ positions -- */

void ident_plaus_gear(const ingest_gear *gear, const ident_plaus_params *p, ident_plaus *out)
{
    ident_plaus_params defaults;
    if (p == NULL) {
        ident_plaus_params_init(&defaults);
        p = &defaults;
    }
    const char *path = gear->path ? gear->path : "gear file";
    for (size_t i = 0; i < gear->n_channels; i++) {
        const ingest_gear_channel *c = &gear->channels[i];
        if (!c->has_position)
            continue;
        const double *r = c->position_m;
        double d = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        if (!(d > p->position_warn_m))
            continue;
        int err = d > p->position_error_m;
        add(out, err ? IDENT_PLAUS_ERROR : IDENT_PLAUS_WARNING, "position", c->name,
            "%s:%u: [channel %s] position (%.4g, %.4g, %.4g) m is %.4g m from the axle "
            "centre (%s %.3g m): looks like mm; in metres it would be (%.4g, %.4g, %.4g) m",
            path, c->line, c->name, r[0], r[1], r[2], d,
            err ? "no landing gear is larger than" : "more than", 
            err ? p->position_error_m : p->position_warn_m, r[0] / 1000.0, r[1] / 1000.0,
            r[2] / 1000.0);
    }
}

/* -------------------------------------------------------- recording ---- */

static double sample_time(const ingest_recording *rec, const ingest_channel *c, size_t i)
{
    const ingest_timebase *tb = &rec->timebases[c->timebase];
    if (tb->t_s != NULL)
        return tb->t_s[i];
    return tb->t0_s + (double)i / tb->rate_hz;
}

static int has_time(const ingest_recording *rec, const ingest_channel *c)
{
    const ingest_timebase *tb = &rec->timebases[c->timebase];
    return tb->n > 1 && (tb->t_s != NULL || tb->rate_hz > 0.0);
}

/* Means of the finite, unflagged samples of c over nb bins of width bin
 * from t0 into mean[] (NAN for a bin with fewer than a quarter of the
 * samples the fullest bin has). */
static void bin_means(const ingest_recording *rec, const ingest_channel *c, double t0,
                      double bin, size_t nb, double *mean, size_t *count)
{
    for (size_t k = 0; k < nb; k++) {
        mean[k] = 0.0;
        count[k] = 0;
    }
    const ingest_timebase *tb = &rec->timebases[c->timebase];
    for (size_t i = 0; i < tb->n; i++) {
        double v = c->samples[i];
        if (!isfinite(v) || (c->flags && c->flags[i]))
            continue;
        double k = floor((sample_time(rec, c, i) - t0) / bin);
        if (k < 0 || k >= (double)nb)
            continue;
        mean[(size_t)k] += v;
        count[(size_t)k]++;
    }
    size_t most = 0;
    for (size_t k = 0; k < nb; k++)
        if (count[k] > most)
            most = count[k];
    for (size_t k = 0; k < nb; k++)
        mean[k] = count[k] > 0 && 4 * count[k] >= most ? mean[k] / (double)count[k] : NAN;
}

/* Median of the finite values of x[0..n) (reorders a copy in buf). */
static double median_of(const double *x, size_t n, double *buf)
{
    size_t c = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i]))
            buf[c++] = x[i];
    return shimmy_median(buf, c);
}

static const ingest_gear_channel *first_of(const ingest_gear *gear, ingest_role role)
{
    for (size_t i = 0; i < gear->n_channels; i++)
        if (gear->channels[i].role == role)
            return &gear->channels[i];
    return NULL;
}

static void check_longitudinal(const ingest_recording *rec, const ingest_gear *gear,
                               const ident_plaus_params *p, const ingest_channel *gs,
                               double t0, size_t nb, const double *v, double *buf,
                               size_t *cnt, ident_plaus *out)
{
    double *dv = buf, *am = buf + nb, *tmp = buf + 2 * nb;
    for (size_t k = 0; k < nb; k++)
        dv[k] = k > 0 && k + 1 < nb && v[k] > p->v_min_mps && v[k - 1] > p->v_min_mps &&
                        v[k + 1] > p->v_min_mps
                    ? (v[k + 1] - v[k - 1]) / (2.0 * p->bin_s)
                    : NAN;
    (void)tmp;
    for (size_t i = 0; i < gear->n_channels; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        if (gc->role != INGEST_ROLE_ACCELERATION || !gc->has_axis || fabs(gc->axis[0]) < 0.7)
            continue;
        const ingest_channel *c = ingest_find_channel(rec, gc->name);
        if (c == NULL || !c->converted || !has_time(rec, c))
            continue;
        bin_means(rec, c, t0, p->bin_s, nb, am, cnt);
        double sap = 0, spp = 0, sa = 0, sp = 0, tlo = NAN, thi = NAN;
        size_t m = 0;
        for (size_t k = 0; k < nb; k++) {
            if (!isfinite(dv[k]) || !isfinite(am[k]))
                continue;
            double pr = gc->axis[0] * dv[k];
            sap += am[k] * pr;
            spp += pr * pr;
            sa += am[k];
            sp += pr;
            if (m == 0)
                tlo = t0 + (double)k * p->bin_s;
            thi = t0 + (double)(k + 1) * p->bin_s;
            m++;
        }
        if (m < 3 || sqrt(spp / (double)m) < p->decel_min_mps2) {
            add(out, IDENT_PLAUS_NOTE, "longitudinal", gc->name,
                "%s: not checked against the ground speed %s: %s", gc->name, gs->name,
                m < 3 ? "fewer than 3 bins with both above the speed threshold"
                      : "the ground speed hardly changes (no deceleration to compare)");
            continue;
        }
        double k = sap / spp;
        char axis[48];
        snprintf(axis, sizeof axis, "%.3g %.3g %.3g", gc->axis[0], gc->axis[1], gc->axis[2]);
        if (k < 0.0)
            add(out, IDENT_PLAUS_WARNING, "longitudinal", gc->name,
                "%s:%u: [channel %s] reads %+.2f m/s\u00b2 on average over %.1f-%.1f s "
                "while the ground speed %s gives %+.2f m/s\u00b2 along its axis (%s): gain "
                "%.2f, the wrong sign: its x axis looks reversed",
                gear->path ? gear->path : "gear file", gc->line, gc->name, sa / (double)m,
                tlo, thi, gs->name, sp / (double)m, axis, k);
        else if (fabs(k - 1.0) > p->gain_tol)
            add(out, IDENT_PLAUS_WARNING, "longitudinal", gc->name,
                "%s:%u: [channel %s] reads %+.2f m/s\u00b2 on average over %.1f-%.1f s "
                "while the ground speed %s gives %+.2f m/s\u00b2 along its axis: gain %.2f "
                "(expected 1 within %.2g): check its unit and scale",
                gear->path ? gear->path : "gear file", gc->line, gc->name, sa / (double)m,
                tlo, thi, gs->name, sp / (double)m, k, p->gain_tol);
        else
            add(out, IDENT_PLAUS_NOTE, "longitudinal", gc->name,
                "%s agrees with the deceleration from %s: gain %.2f over %.1f-%.1f s "
                "(%+.2f against %+.2f m/s\u00b2)", gc->name, gs->name, k, tlo, thi,
                sa / (double)m, sp / (double)m);
    }
}

static void check_wheels(const ingest_recording *rec, const ingest_gear *gear,
                         const ident_plaus_params *p, const ingest_channel *gs, double t0,
                         size_t nb, const double *v, double *buf, size_t *cnt,
                         ident_plaus *out)
{
    double *w = buf, *ratio = buf + nb, *tmp = buf + 2 * nb;
    for (size_t i = 0; i < gear->n_channels; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        if (gc->role != INGEST_ROLE_WHEEL_SPEED)
            continue;
        if (!(gear->rolling_radius_m > 0.0)) {
            add(out, IDENT_PLAUS_NOTE, "wheel_speed", gc->name,
                "%s: not checked against the ground speed: no [gear] rolling_radius",
                gc->name);
            continue;
        }
        const ingest_channel *c = ingest_find_channel(rec, gc->name);
        if (c == NULL || !c->converted || !has_time(rec, c))
            continue;
        bin_means(rec, c, t0, p->bin_s, nb, w, cnt);
        for (size_t k = 0; k < nb; k++) {
            double r = isfinite(w[k]) && v[k] > p->v_min_mps
                           ? w[k] * gear->rolling_radius_m / v[k] : NAN;
            ratio[k] = isfinite(r) && fabs(r) > 0.05 ? fabs(r) : NAN;
        }
        double m0 = median_of(ratio, nb, tmp);
        if (!isfinite(m0)) {
            add(out, IDENT_PLAUS_WARNING, "wheel_speed", gc->name,
                "%s: the wheel never turns faster than 5 %% of the ground speed %s while "
                "V > %.3g m/s: check the channel and its unit", gc->name, gs->name,
                p->v_min_mps);
            continue;
        }
        size_t k0 = nb;
        for (size_t k = 0; k < nb; k++)
            if (isfinite(ratio[k]) && ratio[k] >= 0.9 * m0) {
                k0 = k + 2; /* the bin after the one of the spin-up */
                break;
            }
        for (size_t k = 0; k < nb && k < k0; k++)
            ratio[k] = NAN;
        double med = median_of(ratio, nb, tmp);
        if (!isfinite(med))
            continue;
        double t_spin = t0 + (double)(k0 - 2) * p->bin_s;
        if (fabs(med - 1.0) > p->wheel_tol)
            add(out, IDENT_PLAUS_WARNING, "wheel_speed", gc->name,
                "%s:%u: [channel %s] x rolling_radius %.4g m = %.3f x the ground speed %s "
                "(median after the spin-up at %.1f s; expected 1 within %.2g): check "
                "rolling_radius and the wheel-speed unit",
                gear->path ? gear->path : "gear file", gc->line, gc->name,
                gear->rolling_radius_m, med, gs->name, t_spin, p->wheel_tol);
        else
            add(out, IDENT_PLAUS_NOTE, "wheel_speed", gc->name,
                "%s x rolling_radius = %.3f x the ground speed %s after the spin-up at "
                "%.1f s", gc->name, med, gs->name, t_spin);
    }
}

/* Centred moving mean over h samples removed from x (n values) in place. */
static void highpass_mean(double *x, size_t n, size_t h, double *tmp)
{
    double s = 0.0;
    size_t half = h / 2;
    for (size_t i = 0; i < n; i++)
        tmp[i] = x[i];
    /* running window [i - half, i + half] clipped to the record */
    size_t lo = 0, hi = 0;
    for (size_t i = 0; i < n; i++) {
        size_t want_hi = i + half + 1 < n ? i + half + 1 : n;
        size_t want_lo = i > half ? i - half : 0;
        while (hi < want_hi)
            s += tmp[hi++];
        while (lo < want_lo)
            s -= tmp[lo++];
        x[i] = tmp[i] - s / (double)(hi - lo);
    }
}

/* SHIMMY_ERR_NOMEM when out of memory; a layout that cannot be built is
 * not checked (SHIMMY_OK). */
static shimmy_status check_residual(const ingest_recording *rec, const ingest_gear *gear,
                                    const ident_plaus_params *p, ident_plaus *out)
{
    (void)p;
    ident_layout L;
    ident_layout_init(&L);
    char err[256];
    shimmy_status lst =
        ident_layout_from_gear(gear, IDENT_LAYOUT_ACCELERATION, NULL, &L, err, sizeof err);
    if (lst != SHIMMY_OK) {
        ident_layout_release(&L);
        return lst == SHIMMY_ERR_NOMEM ? lst : SHIMMY_OK;
    }
    size_t ns = L.n_sensors, nu = L.n_solved;
    if (ns <= nu) {
        add(out, IDENT_PLAUS_NOTE, "residual", "",
            "no redundancy in the accelerometer layout (%zu sensors for %zu unknowns): a "
            "reversed or misplaced accelerometer leaves no residual; see the axis "
            "sensitivity", ns, nu);
        ident_layout_release(&L);
        return SHIMMY_OK;
    }
    const ingest_channel **ch = calloc(ns, sizeof *ch);
    if (ch == NULL) {
        ident_layout_release(&L);
        return SHIMMY_ERR_NOMEM;
    }
    size_t n = 0;
    int ok = 1;
    for (size_t i = 0; ok && i < ns; i++) {
        ch[i] = ingest_find_channel(rec, gear->channels[L.gear_channel[i]].name);
        ok = ch[i] != NULL && ch[i]->converted;
        if (ok) {
            size_t m = rec->timebases[ch[i]->timebase].n;
            ok = i == 0 ? (n = m) > 16 : (m == n && ch[i]->timebase == ch[0]->timebase);
        }
    }
    if (!ok) {
        add(out, IDENT_PLAUS_NOTE, "residual", "",
            "residual not checked: the accelerometers are not on one time base");
        free(ch);
        ident_layout_release(&L);
        return SHIMMY_OK;
    }
    const ingest_timebase *tb = &rec->timebases[ch[0]->timebase];
    double rate = tb->rate_hz > 0 ? tb->rate_hz : 1.0;
    size_t h = (size_t)(0.25 * rate) | 1u;
    double *y = malloc(ns * n * sizeof *y), *tmp = malloc(n * sizeof *tmp);
    double *hsum = calloc(ns, sizeof *hsum), *rs = calloc(ns, sizeof *rs),
           *ys = calloc(ns, sizeof *ys);
    shimmy_status status = SHIMMY_OK;
    if (y == NULL || tmp == NULL || hsum == NULL || rs == NULL || ys == NULL) {
        status = SHIMMY_ERR_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < ns; i++) {
        for (size_t t = 0; t < n; t++) {
            double v = ch[i]->samples[t];
            y[i * n + t] = isfinite(v) ? v : 0.0;
        }
        highpass_mean(y + i * n, n, h, tmp);
    }
    /* hat matrix diagonal h_ii = sum_k D[i, solved k] S[k, i] */
    for (size_t i = 0; i < ns; i++)
        for (size_t k = 0; k < nu; k++)
            hsum[i] += L.design[i * IDENT_N_UNKNOWNS + (size_t)L.solved[k]] * L.solve[k * ns + i];
    size_t used = 0;
    double u[IDENT_N_UNKNOWNS];
    for (size_t t = 0; t < n; t++) {
        int good = 1;
        for (size_t i = 0; i < ns && good; i++)
            good = isfinite(ch[i]->samples[t]) && !(ch[i]->flags && ch[i]->flags[t]);
        if (!good)
            continue;
        for (size_t k = 0; k < nu; k++) {
            u[k] = 0.0;
            for (size_t i = 0; i < ns; i++)
                u[k] += L.solve[k * ns + i] * y[i * n + t];
        }
        for (size_t i = 0; i < ns; i++) {
            double fit = 0.0;
            for (size_t k = 0; k < nu; k++)
                fit += L.design[i * IDENT_N_UNKNOWNS + (size_t)L.solved[k]] * u[k];
            double r = y[i * n + t] - fit;
            rs[i] += r * r;
            ys[i] += y[i * n + t] * y[i * n + t];
        }
        used++;
    }
    if (used < 16)
        goto done;
    size_t best = 0, second = ns;
    double st[64];
    size_t nst = ns < 64 ? ns : 64;
    char list[IDENT_PLAUS_TEXT / 2];
    size_t len = 0;
    list[0] = '\0';
    double worst_rel = 0.0;
    for (size_t i = 0; i < nst; i++) {
        double rel = ys[i] > 0 ? sqrt(rs[i] / ys[i]) : 0.0;
        double lev = 1.0 - hsum[i];
        st[i] = lev > 1e-9 ? sqrt(rs[i] / (double)used / lev) : 0.0;
        if (rel > worst_rel)
            worst_rel = rel;
        if (len < sizeof list)
            len += (size_t)snprintf(list + len, sizeof list - len, "%s%s %.0f %%",
                                    i ? ", " : "", ch[i]->name, 100.0 * rel);
    }
    for (size_t i = 1; i < nst; i++)
        if (st[i] > st[best])
            best = i;
    for (size_t i = 0; i < nst; i++)
        if (i != best && (second == ns || st[i] > st[second]))
            second = i;
    size_t dof = ns - nu;
    if (worst_rel <= p->residual_tol) {
        add(out, IDENT_PLAUS_NOTE, "residual", "",
            "the redundant accelerometer layout is consistent: least-squares residual "
            "relative to each reading (above 2 Hz): %s", list);
    } else if (dof >= 2 && second < ns && st[best] > 2.0 * st[second]) {
        add(out, IDENT_PLAUS_WARNING, "residual", ch[best]->name,
            "%s does not fit the other accelerometers: least-squares residual relative to "
            "each reading (above 2 Hz): %s; its standardised residual is %.1f x the next: "
            "check its position and axis", ch[best]->name, list,
            st[second] > 0 ? st[best] / st[second] : INFINITY);
    } else {
        add(out, IDENT_PLAUS_WARNING, "residual", "",
            "the redundant accelerometers disagree: least-squares residual relative to "
            "each reading (above 2 Hz): %s; one of them is reversed or misplaced%s", list,
            dof < 2 ? " (with one redundant sensor the residual cannot tell which)" : "");
    }
done:
    free(y);
    free(tmp);
    free(hsum);
    free(rs);
    free(ys);
    free(ch);
    ident_layout_release(&L);
    return status;
}

shimmy_status ident_plaus_recording(const ingest_recording *rec, const ingest_gear *gear,
                           const ident_plaus_params *p, ident_plaus *out)
{
    ident_plaus_params defaults;
    if (p == NULL) {
        ident_plaus_params_init(&defaults);
        p = &defaults;
    }
    if (check_residual(rec, gear, p, out) != SHIMMY_OK)
        return SHIMMY_ERR_NOMEM;
    const ingest_gear_channel *gsc = first_of(gear, INGEST_ROLE_GROUND_SPEED);
    const ingest_channel *gs = gsc ? ingest_find_channel(rec, gsc->name) : NULL;
    if (gs == NULL || !gs->converted || !has_time(rec, gs)) {
        if (first_of(gear, INGEST_ROLE_WHEEL_SPEED) != NULL)
            add(out, IDENT_PLAUS_NOTE, "wheel_speed", "",
                "no ground_speed channel: the wheel speeds and the longitudinal "
                "accelerometers are not checked against it");
        return SHIMMY_OK;
    }
    const ingest_timebase *tb = &rec->timebases[gs->timebase];
    double t0 = sample_time(rec, gs, 0), t1 = sample_time(rec, gs, tb->n - 1);
    if (!(t1 > t0) || !(p->bin_s > 0))
        return SHIMMY_OK;
    size_t nb = (size_t)floor((t1 - t0) / p->bin_s) + 1;
    double *v = malloc(4 * nb * sizeof *v);
    size_t *cnt = malloc(nb * sizeof *cnt);
    if (v == NULL || cnt == NULL) {
        free(v);
        free(cnt);
        return SHIMMY_ERR_NOMEM;
    }
    bin_means(rec, gs, t0, p->bin_s, nb, v, cnt);
    check_longitudinal(rec, gear, p, gs, t0, nb, v, v + nb, cnt, out);
    check_wheels(rec, gear, p, gs, t0, nb, v, v + nb, cnt, out);
    free(v);
    free(cnt);
    return SHIMMY_OK;
}

/* ------------------------------------------------------------ roll bound -- */

static double wrap360(double d)
{
    d = fmod(d, 360.0);
    return d < 0 ? d + 360.0 : d;
}

/* 1 when the point (x, y) (m) is on the unstable side of circle c. */
static int unstable_side(const model_tyre_circle *c, double x, double y)
{
    double d = hypot(x - c->xc, y - c->yc);
    int in = d < c->r;
    return c->inside_is_unstable ? in : !in;
}

shimmy_status ident_plaus_roll_bound(const ident_analysis *a, const ingest_gear *gear,
                                     const ident_plaus_params *p, ident_plaus *out)
{
    ident_plaus_params defaults;
    if (p == NULL) {
        ident_plaus_params_init(&defaults);
        p = &defaults;
    }
    ident_plaus_roll *rb = &out->roll;
    memset(rb, 0, sizeof *rb);
    if (a->motion.settings.roll_observable || a->result.n_events == 0)
        return SHIMMY_OK;
    /* the decisive event: the first whose verdict is the recording's */
    size_t e = 0;
    for (size_t i = 0; i < a->result.n_events; i++)
        if (a->result.events[i].verdict == a->result.verdict) {
            e = i;
            break;
        }
    const ident_char_event *ev = &a->result.events[e];
    if (!isfinite(ev->eta_m.median) || !isfinite(ev->xi_deg.median))
        return SHIMMY_OK;
    ident_layout L;
    ident_layout_init(&L);
    char err[256];
    ident_layout_kind kind =
        a->motion.settings.integrated ? IDENT_LAYOUT_ACCELERATION : IDENT_LAYOUT_DISPLACEMENT;
    shimmy_status lst = ident_layout_from_gear(gear, kind, NULL, &L, err, sizeof err);
    if (lst != SHIMMY_OK) {
        ident_layout_release(&L);
        return lst == SHIMMY_ERR_NOMEM ? lst : SHIMMY_OK;
    }
    double cy = 0.0, cpsi = 0.0;
    for (size_t k = 0; k < L.n_solved; k++) {
        double s = 0.0;
        for (size_t i = 0; i < L.n_sensors; i++)
            s += L.solve[k * L.n_sensors + i] * L.design[i * IDENT_N_UNKNOWNS + IDENT_ROLL];
        if (L.solved[k] == IDENT_Y)
            cy = s;
        else if (L.solved[k] == IDENT_YAW)
            cpsi = s;
    }
    ident_layout_release(&L);
    double R = gear->loaded_radius_m > 0 ? gear->loaded_radius_m : 0.0;
    rb->computed = 1;
    rb->event = e;
    rb->ratio = p->roll_ratio;
    rb->c_y_m = cy;
    rb->c_psi = cpsi;
    rb->k_m = R - cy;
    double eta = ev->eta_m.median, xi = ev->xi_deg.median * SHIMMY_RAD_PER_DEG;
    double complex z = eta * cexp(I * xi);
    double complex g = z * cpsi + rb->k_m;
    rb->radius_m = p->roll_ratio * cabs(g);
    rb->eta_min_m = fmax(0.0, eta - rb->radius_m);
    rb->eta_max_m = eta + rb->radius_m;
    double half = rb->radius_m < eta ? asin(rb->radius_m / eta) * SHIMMY_DEG_PER_RAD : 180.0;
    rb->xi_min_deg = ev->xi_deg.median - half;
    rb->xi_max_deg = ev->xi_deg.median + half;
    rb->inside_fraction = NAN;
    rb->ratio_to_cross = NAN;
    const model_tyre_assessment *as = &ev->assess[a->params.reference];
    if (as->circle.kind == MODEL_TYRE_CIRCLE && cabs(g) > 0) {
        int base = unstable_side(&as->circle, creal(z), cimag(z));
        size_t same = 0, n_ph = 360;
        for (size_t k = 0; k < n_ph; k++) {
            double th = 2.0 * M_PI * (double)k / (double)n_ph;
            double complex zt = z + rb->radius_m * cexp(I * th);
            same += unstable_side(&as->circle, creal(zt), cimag(zt));
        }
        rb->inside_fraction = (double)same / (double)n_ph;
        double d = fabs(hypot(creal(z) - as->circle.xc, cimag(z) - as->circle.yc) -
                        as->circle.r);
        rb->ratio_to_cross = d / cabs(g);
        (void)base;
    }
    char more[200] = "";
    if (isfinite(rb->inside_fraction)) {
        int inside = ev->assess[a->params.reference].inside;
        double keep = inside ? rb->inside_fraction : 1.0 - rb->inside_fraction;
        const char *title = model_tyre_model_title(a->params.reference);
        const char *cut = title ? strstr(title, " (") : NULL;
        snprintf(more, sizeof more,
                 "; the point stays %s the %.*s circle for %.0f %% of the roll phases at that "
                 "amplitude, and a roll of %.2f x the yaw amplitude at the worst phase "
                 "would reach it", inside ? "inside" : "outside",
                 cut ? (int)(cut - title) : (int)strlen(title), title, 100.0 * keep,
                 rb->ratio_to_cross);
    }
    char xis[96], psis[64] = "";
    if (half >= 180.0)
        snprintf(xis, sizeof xis, "xi could take any value");
    else
        snprintf(xis, sizeof xis, "xi between %.0f and %.0f deg", wrap360(rb->xi_min_deg),
                 wrap360(rb->xi_max_deg));
    if (fabs(cpsi) > 1e-6)
        snprintf(psis, sizeof psis, ", psi %.3g rad per rad", cpsi);
    add(out, IDENT_PLAUS_NOTE, "roll", "",
        "roll is not observable and assumed zero; a roll amplitude up to %.2g x the yaw "
        "amplitude (any phase) would put event %zu's eta between %.3f and %.3f m and %s "
        "(the layout reads y_c %.3f m per rad of roll too low%s)%s",
        p->roll_ratio, e + 1, rb->eta_min_m, rb->eta_max_m, xis, rb->k_m, psis, more);
    return SHIMMY_OK;
}

/* ------------------------------------------------------------------ JSON -- */

static json_t *num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

json_t *ident_plaus_json(const ident_plaus *pl)
{
    int bad = 0;
    json_t *root = json_object();
    json_t *checks = json_array();
    json_t *axes = json_array();
    if (root == NULL || checks == NULL || axes == NULL) {
        json_decref(root);
        json_decref(checks);
        json_decref(axes);
        return NULL;
    }
    for (size_t i = 0; i < pl->n; i++) {
        const ident_plaus_item *it = &pl->items[i];
        bad |= json_array_append_new(checks, json_pack("{s:s, s:s, s:s, s:s}", "level",
                                                       ident_plaus_level_name(it->level),
                                                       "check", it->check, "channel",
                                                       it->channel, "text", it->text));
    }
    for (size_t i = 0; i < pl->n_axis; i++) {
        const ident_plaus_axis *ax = &pl->axis[i];
        json_t *o = json_object();
        bad |= json_object_set_new(o, "channel", json_string(ax->channel));
        bad |= json_object_set_new(
            o, "verdict", ax->ok ? json_string(ident_verdict_name(ax->verdict)) : json_null());
        bad |= json_object_set_new(o, "eta_m", num(ax->eta_m));
        bad |= json_object_set_new(o, "xi_deg", num(ax->xi_deg));
        bad |= json_object_set_new(o, "changed", json_boolean(ax->changed));
        bad |= json_array_append_new(axes, o);
    }
    bad |= json_object_set_new(root, "checks", checks);
    bad |= json_object_set_new(root, "axis_sensitivity", axes);
    const ident_plaus_axis *mx = &pl->mirror_y;
    if (mx->ok) {
        json_t *o = json_object();
        bad |= json_object_set_new(o, "verdict", json_string(ident_verdict_name(mx->verdict)));
        bad |= json_object_set_new(o, "eta_m", num(mx->eta_m));
        bad |= json_object_set_new(o, "xi_deg", num(mx->xi_deg));
        bad |= json_object_set_new(o, "changed", json_boolean(mx->changed));
        bad |= json_object_set_new(root, "y_mirrored", o);
    } else {
        bad |= json_object_set_new(root, "y_mirrored", json_null());
    }
    const ident_plaus_roll *rb = &pl->roll;
    if (rb->computed) {
        json_t *o = json_object();
        bad |= json_object_set_new(o, "event", json_integer((json_int_t)rb->event + 1));
        bad |= json_object_set_new(o, "roll_per_yaw", num(rb->ratio));
        bad |= json_object_set_new(o, "c_y_m", num(rb->c_y_m));
        bad |= json_object_set_new(o, "c_psi", num(rb->c_psi));
        bad |= json_object_set_new(o, "y_c_error_m_per_rad", num(rb->k_m));
        bad |= json_object_set_new(o, "eta_min_m", num(rb->eta_min_m));
        bad |= json_object_set_new(o, "eta_max_m", num(rb->eta_max_m));
        bad |= json_object_set_new(o, "xi_min_deg", num(rb->xi_min_deg));
        bad |= json_object_set_new(o, "xi_max_deg", num(rb->xi_max_deg));
        bad |= json_object_set_new(o, "unstable_fraction", num(rb->inside_fraction));
        bad |= json_object_set_new(o, "roll_per_yaw_to_cross", num(rb->ratio_to_cross));
        bad |= json_object_set_new(root, "roll_bound", o);
    } else {
        bad |= json_object_set_new(root, "roll_bound", json_null());
    }
    if (bad) {
        json_decref(root);
        return NULL;
    }
    return root;
}
