/*
 * motion.c - the axle-motion pipeline (identify/motion.h): layout,
 * per-sample solve, segments, double integration with AR edge padding,
 * validity flags, ground speed and strut deflection.
 */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "identify/motion_internal.h"

static void *work_take(ident_motion_scratch *s, int slot, size_t bytes);

#define ROW(key, unit, type, field, lo, hi, flags, help)                                  \
    {key, unit, SHIMMY_P_##type, offsetof(ident_motion_params, field), lo, hi, flags, 0, help}

/* The scalar settings (defaults: ident_motion_params_init). */
const shimmy_param ident_motion_params_table[] = {
    ROW("highpass_hz", "Hz", DOUBLE, highpass_hz, 0, INFINITY,
        SHIMMY_P_LO_OPEN | SHIMMY_P_OPTION,
        "high-pass corner of the double integration (below half the sample rate)"),
    ROW("highpass_order", "", INT, highpass_order, 1, DSP_BUTTER_MAX_ORDER, 0,
        "order of the Butterworth high-pass"),
    ROW("unreliable_s", "s", DOUBLE, unreliable_s, 0, INFINITY, 0,
        "marked unreliable at each end of every integrated segment"),
    ROW("max_bridge_s", "s", DOUBLE, max_bridge_s, 0, INFINITY, 0,
        "longest interior gap bridged by cubic interpolation"),
    ROW("min_segment_s", "s", DOUBLE, min_segment_s, 0, INFINITY, SHIMMY_P_LO_OPEN,
        "shortest valid stretch that is integrated"),
    ROW("ar_order_s", "s", DOUBLE, ar_order_s, 0, INFINITY, SHIMMY_P_LO_OPEN,
        "AR padding order as a time span (below ar_fit_s)"),
    ROW("ar_fit_s", "s", DOUBLE, ar_fit_s, 0, INFINITY, SHIMMY_P_LO_OPEN,
        "samples fitted by the AR padding at each end"),
    ROW("ar_extend_s", "s", DOUBLE, ar_extend_s, 0, INFINITY, SHIMMY_P_LO_OPEN,
        "AR extension at each end"),
    ROW("ar_taper_s", "s", DOUBLE, ar_taper_s, 0, INFINITY, 0,
        "tapered outer part of the extension (at most ar_extend_s)"),
    ROW("plateau_fraction", "", DOUBLE, plateau_fraction, 0, 1, 0,
        "plateau check: beyond this fraction of the largest deviation (0: off)"),
    ROW("piece_s", "s", DOUBLE, piece_s, 0, INFINITY, 0,
        "a longer segment is integrated in pieces of this length with overlap "
        "(0: whole segments)"),
};
const size_t ident_motion_params_table_n =
    sizeof ident_motion_params_table / sizeof ident_motion_params_table[0];

void ident_motion_params_init(ident_motion_params *p)
{
    memset(p, 0, sizeof *p);
    p->highpass_hz = IDENT_MOTION_HIGHPASS_DEFAULT;
    p->highpass_order = 4;
    p->unreliable_s = IDENT_MOTION_UNRELIABLE_DEFAULT;
    p->max_bridge_s = 0.002;
    p->min_segment_s = 1.0;
    p->ar_order_s = 0.25;
    p->ar_fit_s = 1.0;
    p->ar_extend_s = 1.0;
    p->ar_taper_s = 0.5;
    p->plateau_fraction = 0.5;
    p->piece_s = 120.0;
    ident_layout_params_init(&p->layout);
    ingest_clip_params_init(&p->clip);
    p->threads = 0;
    p->scratch = NULL;
}

void ident_motion_init(ident_motion *m)
{
    memset(m, 0, sizeof *m);
    m->settings.condition = m->settings.condition_worst = NAN;
    m->settings.loaded_radius_m = m->settings.highpass_hz = NAN;
}

void ident_motion_release(ident_motion *m)
{
    if (m == NULL)
        return;
    if (m->block != NULL) { /* computed: the per-sample arrays in one block */
        if (!m->block_lent)
            free(m->block);
    } else {
        free(m->t_s);
        free(m->y_axle_m);
        free(m->y_c_m);
        free(m->psi_rad);
        free(m->phi_rad);
        free(m->v_mps);
        free(m->valid);
        free(m->psi_acc_rad_s2);
    }
    if (!m->borrowed) { /* else the reuse's first motion's */
        free(m->strut_m);
        free(m->strut_pa); /* tyre load */
        for (size_t k = 0; k < IDENT_MOTION_MAX_WHEELS; k++)
            free(m->wheel_hz[k]);
    }
    for (size_t i = 0; i < m->n_notes; i++)
        free(m->notes[i]);
    free(m->notes);
    ident_motion_init(m);
}

void mo_note(ident_motion *m, const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    char **nn = realloc(m->notes, (m->n_notes + 1) * sizeof *nn);
    if (nn == NULL) {
        m->notes_lost = 1;
        return;
    }
    m->notes = nn;
    if ((nn[m->n_notes] = shimmy_strdup(buf)) != NULL)
        m->n_notes++;
    else
        m->notes_lost = 1;
}

static shimmy_status check_params(const ident_motion_params *p, char *err, size_t errlen)
{
    shimmy_status st = shimmy_param_check(ident_motion_params_table,
                                          ident_motion_params_table_n, p, "motion", err, errlen);
    if (st != SHIMMY_OK)
        return st;
    if (!(p->ar_fit_s > p->ar_order_s) || !(p->ar_taper_s <= p->ar_extend_s))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "motion: AR padding: 0 < order span < fit span, extension > 0, "
                           "0 <= taper <= extension");
    return SHIMMY_OK;
}

/* Displacement/angle channels when they observe lateral and yaw, else the
 * accelerometers (identify/motion.h step 1). */
static shimmy_status choose_layout(const ingest_gear *gear, const ident_motion_params *p,
                                   ident_layout *L, ident_motion *m, char *err,
                                   size_t errlen)
{
    int any_acc = 0, any_disp = 0;
    for (size_t i = 0; i < gear->n_channels; i++) {
        ingest_role r = gear->channels[i].role;
        any_acc |= r == INGEST_ROLE_ACCELERATION;
        any_disp |= r == INGEST_ROLE_DISPLACEMENT || r == INGEST_ROLE_ANGLE;
    }
    const char *path = gear->path ? gear->path : "gear";
    if (!any_acc && !any_disp)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: no acceleration, displacement or angle channels: the "
                           "lateral motion and yaw of the axle cannot be found",
                           path);
    shimmy_status st = SHIMMY_ERR_INVALID;
    if (any_disp) {
        st = ident_layout_from_gear(gear, IDENT_LAYOUT_DISPLACEMENT, &p->layout, L, err,
                                    errlen);
        if (st == SHIMMY_OK) {
            if (any_acc)
                mo_note(m, "displacement and angle channels observe the motion: used as "
                           "they are; the accelerometers are not used");
            return SHIMMY_OK;
        }
        if (!any_acc)
            return st;
        mo_note(m, "the displacement and angle channels alone do not observe lateral "
                   "translation and yaw: accelerometers used");
    }
    return ident_layout_from_gear(gear, IDENT_LAYOUT_ACCELERATION, &p->layout, L, err,
                                  errlen);
}

/* AR padding order in samples at rate fs (at least 2). */
static size_t ar_order(const ident_motion_params *p, double fs)
{
    double o = floor(p->ar_order_s * fs + 0.5);
    return o < 2 ? 2 : (size_t)o;
}

/* One contiguous stretch shared by the components in `mask`. */
typedef struct useg {
    size_t start, len;
    unsigned mask;
} useg;

size_t ident_motion_overlap_n(const ident_motion_params *p, double fs)
{
    /* the slowest pole of the Butterworth high-pass of order N at fc decays
     * as exp(-2 pi fc sin(pi / (2 N)) t); ln(1e12) of it */
    double sigma = 2.0 * M_PI * p->highpass_hz * sin(M_PI / (2.0 * p->highpass_order));
    return (size_t)ceil(log(1e12) / sigma * fs);
}

/*
 * Step 6 of a long segment in pieces (bounded working memory): the
 * segment's linear trend is taken over the whole segment (as whole), then
 * each piece [c0, c1) is integrated over [c0 - overlap, c1 + overlap] (cut
 * at the segment's ends) with the AR padding at both ends of that span and
 * only [c0, c1) kept. At the segment's own ends the input is that of the
 * whole segment, so the padding is the same; at a cut inside the segment
 * the high-pass transient has decayed to 1e-12 over the overlap. A piece's
 * output is written after the next piece has read its input (the overlap
 * reaches back into the previous piece, and comp is overwritten in place).
 */
static shimmy_status integrate_pieces(double *comp[MO_NCOMP], const useg *u, size_t piece,
                                      size_t overlap, dsp_arpad *pad, size_t ext,
                                      const dsp_dblint_params *dp, double fs,
                                      size_t threads, int *fallbacks, char *err,
                                      size_t errlen)
{
    const size_t len = u->len;
    size_t nch = 0;
    int chan[MO_NCOMP];
    for (int c = 0; c < MO_NCOMP; c++)
        if ((u->mask >> c) & 1u)
            chan[nch++] = c;
    /* the whole segment's line, as dsp_detrend_apply computes it */
    double mean[MO_NCOMP], slope[MO_NCOMP], tc = 0.5 * (double)(len - 1);
    for (size_t q = 0; q < nch; q++) {
        const double *x = comp[chan[q]] + u->start;
        double m = 0, stt = 0, sty = 0;
        for (size_t i = 0; i < len; i++)
            m += x[i];
        m /= (double)len;
        for (size_t i = 0; i < len; i++) {
            double t = (double)i - tc;
            stt += t * t;
            sty += t * (x[i] - m);
        }
        mean[q] = m;
        slope[q] = sty / stt;
    }
    size_t span_max = piece + 2 * overlap, Nmax = span_max + 2 * ext;
    double *buf = malloc(2 * nch * Nmax * sizeof *buf);
    double *seg = malloc(nch * span_max * sizeof *seg);
    double *prev = malloc(nch * piece * sizeof *prev);
    shimmy_status st = SHIMMY_OK;
    if (buf == NULL || seg == NULL || prev == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    size_t prev_c0 = 0, prev_n = 0;
    for (size_t c0 = 0; c0 < len && st == SHIMMY_OK; c0 += piece) {
        size_t c1 = c0 + piece < len ? c0 + piece : len;
        size_t e0 = c0 > overlap ? c0 - overlap : 0;
        size_t e1 = c1 + overlap < len ? c1 + overlap : len;
        size_t ne = e1 - e0, N = ne + 2 * ext;
        const double *segs[MO_NCOMP];
        double *padded[MO_NCOMP];
        for (size_t q = 0; q < nch; q++) {
            const double *x = comp[chan[q]] + u->start;
            double *sq = seg + q * span_max;
            for (size_t i = e0; i < e1; i++)
                sq[i - e0] = x[i] - (mean[q] + slope[q] * ((double)i - tc));
            segs[q] = sq;
            padded[q] = buf + q * N;
        }
        *fallbacks += dsp_arpad_execute_multi(pad, segs, ne, nch, padded);
        /* the previous piece's output, now that its input is no longer read */
        for (size_t q = 0; q < nch; q++)
            memcpy(comp[chan[q]] + u->start + prev_c0, prev + q * piece,
                   prev_n * sizeof *prev);
        dsp_dblint *h = NULL;
        st = dsp_dblint_create(dp, fs, N, nch, threads, &h, err, errlen);
        if (st == SHIMMY_OK) {
            double *disp = buf + nch * N;
            dsp_dblint_execute(h, buf, NULL, disp);
            for (size_t q = 0; q < nch; q++)
                memcpy(prev + q * piece, disp + q * N + ext + (c0 - e0),
                       (c1 - c0) * sizeof *prev);
            prev_c0 = c0;
            prev_n = c1 - c0;
        }
        dsp_dblint_destroy(h);
    }
    for (size_t q = 0; q < nch && st == SHIMMY_OK; q++)
        memcpy(comp[chan[q]] + u->start + prev_c0, prev + q * piece, prev_n * sizeof *prev);
    free(buf);
    free(seg);
    free(prev);
    return st;
}

/* Double integration of every segment (identify/motion.h step 6). comp[c] holds
 * accelerations on the segments on entry, displacements on return. */
static shimmy_status integrate(double *comp[MO_NCOMP], const dsp_gaps g[MO_NCOMP],
                               const int used[MO_NCOMP], double fs,
                               const ident_motion_params *p, ident_motion *m, char *err,
                               size_t errlen)
{
    size_t nu = 0, cap = 0;
    for (int c = 0; c < MO_NCOMP; c++)
        cap += used[c] ? g[c].nseg : 0;
    useg *u = malloc((cap ? cap : 1) * sizeof *u);
    if (u == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    for (int c = 0; c < MO_NCOMP; c++) {
        if (!used[c])
            continue;
        for (size_t s = 0; s < g[c].nseg; s++) {
            size_t k = 0;
            while (k < nu && !(u[k].start == g[c].seg[s].start && u[k].len == g[c].seg[s].len))
                k++;
            if (k == nu)
                u[nu++] = (useg){g[c].seg[s].start, g[c].seg[s].len, 0};
            u[k].mask |= 1u << c;
        }
    }
    dsp_arpad_params ap = {
        .order = ar_order(p, fs),
        .fit_n = (size_t)llround(p->ar_fit_s * fs),
        .ext_n = (size_t)llround(p->ar_extend_s * fs),
        .taper_n = (size_t)llround(p->ar_taper_s * fs),
    };
    if (ap.ext_n < 1)
        ap.ext_n = 1;
    if (ap.taper_n > ap.ext_n)
        ap.taper_n = ap.ext_n;
    dsp_arpad *pad = NULL;
    shimmy_status st = dsp_arpad_create(&ap, &pad, err, errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "motion at %.9g Hz", fs);
        free(u);
        return st;
    }
    dsp_dblint_params dp;
    dsp_dblint_params_default(&dp, p->highpass_hz);
    dp.detrend = DSP_DETREND_NONE; /* detrended before the padding */
    dp.highpass_order = p->highpass_order;
    dp.taper_s = 0.0;              /* the padding ends at 0 already */
    dp.settle_periods = 0.0;
    size_t L = ap.ext_n;
    int fallbacks = 0;
    size_t piece = p->piece_s > 0 ? (size_t)llround(p->piece_s * fs) : 0;
    size_t overlap = ident_motion_overlap_n(p, fs), n_pieced = 0;
    for (size_t k = 0; k < nu && st == SHIMMY_OK; k++) {
        if (piece > 0 && u[k].len > piece + 2 * overlap) {
            st = integrate_pieces(comp, &u[k], piece, overlap, pad, L, &dp, fs, p->threads,
                                  &fallbacks, err, errlen);
            n_pieced++;
            continue;
        }
        size_t nch = 0, N = u[k].len + 2 * L;
        for (int c = 0; c < MO_NCOMP; c++)
            nch += (u[k].mask >> c) & 1u;
        /* padded input, output and the detrended segments in one block
         * (huge pages when large, as the motion's arrays) */
        double *buf = work_take(p->scratch, 1, (2 * nch * N + nch * u[k].len) * sizeof *buf);
        if (buf == NULL) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            break;
        }
        double *seg = buf + 2 * nch * N;
        const double *segs[MO_NCOMP];
        double *padded[MO_NCOMP];
        size_t q = 0;
        for (int c = 0; c < MO_NCOMP; c++) {
            if (!((u[k].mask >> c) & 1u))
                continue;
            double *sq = seg + q * u[k].len;
            memcpy(sq, comp[c] + u[k].start, u[k].len * sizeof *sq);
            dsp_detrend_apply(sq, u[k].len, DSP_DETREND_LINEAR);
            segs[q] = sq;
            padded[q] = buf + q * N;
            q++;
        }
        /* the components' ends padded together (the same as one by one) */
        fallbacks += dsp_arpad_execute_multi(pad, segs, u[k].len, nch, padded);
        dsp_dblint *h = NULL;
        st = dsp_dblint_create(&dp, fs, N, nch, p->threads, &h, err, errlen);
        if (st == SHIMMY_OK) {
            double *disp = buf + nch * N;
            dsp_dblint_execute(h, buf, NULL, disp);
            q = 0;
            for (int c = 0; c < MO_NCOMP; c++) {
                if (!((u[k].mask >> c) & 1u))
                    continue;
                memcpy(comp[c] + u[k].start, disp + q * N + L, u[k].len * sizeof *disp);
                q++;
            }
        }
        dsp_dblint_destroy(h);
        if (p->scratch == NULL)
            free(buf);
    }
    if (n_pieced > 0)
        mo_note(m, "%zu segment(s) longer than %g s integrated in pieces of %g s with an "
                   "overlap of %.3g s (piece_s; the high-pass transient of a cut decays to "
                   "1e-12 over it)",
                n_pieced, p->piece_s + 2.0 * (double)overlap / fs, p->piece_s,
                (double)overlap / fs);
    if (fallbacks > 0)
        mo_note(m, "%d segment end(s): the AR prediction was not finite and zeros were used "
                   "(edges there are less accurate than the unreliable margin assumes)",
                fallbacks);
    dsp_arpad_destroy(pad);
    free(u);
    return st;
}

/* Notes the invalid stretches of one validity bit (first few). */
static void note_invalid(ident_motion *m, unsigned bit, const char *what)
{
    size_t runs = 0, total = 0;
    char list[400] = "";
    size_t used = 0;
    for (size_t i = 0; i < m->n;) {
        if (m->valid[i] & bit) {
            i++;
            continue;
        }
        size_t j = i;
        while (j < m->n && !(m->valid[j] & bit))
            j++;
        if (runs < 4 && used < sizeof list)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%.6g-%.6g s",
                                     runs ? ", " : "", m->t_s[i], m->t_s[j - 1]);
        runs++;
        total += j - i;
        i = j;
    }
    if (runs > 0)
        mo_note(m, "%s invalid on %zu stretch%s, %zu samples: %s%s", what, runs,
                runs == 1 ? "" : "es", total, list, runs > 4 ? ", ..." : "");
}

static const ingest_channel *gear_channel_data(const ingest_recording *rec,
                                               const ingest_gear_channel *gc, char *err,
                                               size_t errlen, shimmy_status *st)
{
    const ingest_channel *ch = ingest_find_channel(rec, gc->name);
    *st = SHIMMY_OK;
    if (ch == NULL)
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND,
                          "channel '%s' of the gear file is not in the recording", gc->name);
    else if (!ch->converted)
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                          "channel '%s' is not converted to SI (apply the gear file first)",
                          gc->name);
    return *st == SHIMMY_OK ? ch : NULL;
}

/* Ground speed and strut deflection (identify/motion.h step 8). */
/* *named: set to 1 when the error names the gear file (its own fault). */
static shimmy_status operating(const ingest_recording *rec, const ingest_gear *gear,
                               ident_motion *m, double t0, double fs, int *named, char *err,
                               size_t errlen)
{
    shimmy_status st = SHIMMY_OK;
    const ingest_channel *gs = NULL, *strut = NULL, *press = NULL;
    size_t nwheel = 0;
    for (size_t i = 0; i < gear->n_channels; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        if (gc->role == INGEST_ROLE_GROUND_SPEED && gs == NULL)
            gs = gear_channel_data(rec, gc, err, errlen, &st);
        else if (gc->role == INGEST_ROLE_STRUT_DEFLECTION && strut == NULL)
            strut = gear_channel_data(rec, gc, err, errlen, &st);
        else if (gc->role == INGEST_ROLE_STRUT_PRESSURE && press == NULL)
            press = gear_channel_data(rec, gc, err, errlen, &st); /* tyre load */
        else if (gc->role == INGEST_ROLE_WHEEL_SPEED)
            nwheel++;
        if (st != SHIMMY_OK)
            return st;
    }
    size_t n = m->n;
    char *sp = m->settings.speed;
    /* Wheel rotation frequencies (rev/s), also the speed's fallback. */
    size_t used_w = 0;
    for (size_t c = 0; c < gear->n_channels && m->n_wheels < IDENT_MOTION_MAX_WHEELS; c++) {
        const ingest_gear_channel *gc = &gear->channels[c];
        if (gc->role != INGEST_ROLE_WHEEL_SPEED)
            continue;
        const ingest_channel *ch = gear_channel_data(rec, gc, err, errlen, &st);
        if (ch == NULL)
            return st;
        double *w = malloc(n * sizeof *w);
        if (w == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        mo_interp_channel(rec, ch, t0, fs, n, w);
        for (size_t i = 0; i < n; i++)
            w[i] /= 2.0 * M_PI;
        m->wheel_hz[m->n_wheels++] = w;
        if (used_w < IDENT_MOTION_TEXT)
            used_w += (size_t)snprintf(m->settings.wheels + used_w, IDENT_MOTION_TEXT - used_w,
                                       "%s%s", used_w ? ", " : "", ch->name);
    }
    if (nwheel > IDENT_MOTION_MAX_WHEELS)
        mo_note(m, "%zu wheel_speed channels: the first %d are used", nwheel,
                IDENT_MOTION_MAX_WHEELS);
    if (gs != NULL) {
        mo_interp_channel(rec, gs, t0, fs, n, m->v_mps);
        snprintf(sp, IDENT_MOTION_TEXT, "ground_speed channel %s, linear interpolation",
                 gs->name);
    } else if (m->n_wheels > 0) {
        double re = gear->rolling_radius_m;
        if (!(re > 0.0) && (*named = 1))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: [gear] rolling_radius is needed: the ground speed comes "
                               "from wheel speed x R_e (no ground_speed channel)",
                               gear->path ? gear->path : "gear");
        for (size_t i = 0; i < n; i++) {
            m->v_mps[i] = NAN;
            for (size_t k = 0; k < m->n_wheels; k++) {
                double v = m->wheel_hz[k][i] * 2.0 * M_PI * re;
                if (isfinite(v) && !(v <= m->v_mps[i]))
                    m->v_mps[i] = v;
            }
        }
        snprintf(sp, IDENT_MOTION_TEXT,
                 "max(%.300s) x rolling_radius %.6g m: the faster wheel (a wheel not spun up "
                 "or skidding under-reads)",
                 m->settings.wheels, re);
    } else {
        for (size_t i = 0; i < n; i++)
            m->v_mps[i] = NAN;
        snprintf(sp, IDENT_MOTION_TEXT, "none (no ground_speed or wheel_speed channel)");
        mo_note(m, "no ground_speed or wheel_speed channel: v_mps is NaN, the wavelength "
                   "cannot be found");
    }
    if (m->n_wheels == 0)
        snprintf(m->settings.wheels, IDENT_MOTION_TEXT, "none");
    if (strut != NULL) {
        m->strut_m = malloc(n * sizeof *m->strut_m);
        if (m->strut_m == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        mo_interp_channel(rec, strut, t0, fs, n, m->strut_m);
        snprintf(m->settings.strut, IDENT_MOTION_TEXT,
                 "strut_deflection channel %s, linear interpolation", strut->name);
    } else
        snprintf(m->settings.strut, IDENT_MOTION_TEXT, "none");
    /* tyre load: the strut pressure, for a from the strut load (not
     * written to motion files) */
    if (press != NULL) {
        m->strut_pa = malloc(n * sizeof *m->strut_pa);
        if (m->strut_pa == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        mo_interp_channel(rec, press, t0, fs, n, m->strut_pa);
    }
    return SHIMMY_OK;
}

static void describe_sensors(const ident_layout *L, const ingest_gear *gear, char *buf,
                             size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t s = 0; s < L->n_sensors && used < len; s++)
        used += (size_t)snprintf(buf + used, len - used, "%s%s", s ? ", " : "",
                                 gear->channels[L->gear_channel[s]].name);
}

void ident_motion_scratch_init(ident_motion_scratch *s) { memset(s, 0, sizeof *s); }

void ident_motion_scratch_release(ident_motion_scratch *s)
{
    if (s == NULL)
        return;
    free(s->p[0]);
    free(s->p[1]);
    ident_motion_scratch_init(s);
}

/* bytes of working memory: from the scratch's slot when there is one (grown
 * when too small: its contents are not kept), else allocated (the caller
 * frees it); NULL when out of memory. */
static void *work_take(ident_motion_scratch *s, int slot, size_t bytes)
{
    if (s == NULL)
        return shimmy_alloc_large(bytes);
    if (s->bytes[slot] < bytes) {
        free(s->p[slot]);
        s->bytes[slot] = 0;
        s->p[slot] = shimmy_alloc_large(bytes);
        if (s->p[slot] == NULL)
            return NULL;
        s->bytes[slot] = bytes;
    }
    return s->p[slot];
}

void ident_motion_reuse_init(ident_motion_reuse *r) { memset(r, 0, sizeof *r); }

void ident_motion_reuse_release(ident_motion_reuse *r)
{
    if (r == NULL)
        return;
    free(r->gear_channel);
    if (r->input != NULL)
        mo_input_release(r->input);
    free(r->input);
    ident_motion_reuse_init(r);
}

/* The same recording and layout sensors as the reuse's first call. */
static int reuse_matches(const ident_motion_reuse *r, const ingest_recording *rec,
                         const ident_layout *L)
{
    return r != NULL && r->filled && r->rec == rec && r->n_sensors == L->n_sensors &&
           (L->n_sensors == 0 ||
            memcmp(r->gear_channel, L->gear_channel, L->n_sensors * sizeof *L->gear_channel) ==
                0);
}

/* src's notes [a, b) appended to m, in order. */
static void replay_notes(ident_motion *m, const ident_motion *src, const size_t ab[2])
{
    for (size_t i = ab[0]; i < ab[1] && i < src->n_notes; i++)
        mo_note(m, "%s", src->notes[i]);
}

/* Step 3's settings and notes as src's (the readings taken from the reuse). */
static void input_from(ident_motion *m, const ident_motion_reuse *r)
{
    const ident_motion_settings *ss = &r->src->settings;
    ident_motion_settings *set = &m->settings;
    memcpy(set->time_base, ss->time_base, sizeof set->time_base);
    set->time_origin = ss->time_origin;
    set->time_origin_s = ss->time_origin_s;
    memcpy(set->resampling, ss->resampling, sizeof set->resampling);
    replay_notes(m, r->src, r->build_notes);
}

/* Step 8 as src has it: the operating data do not depend on the layout
 * sensors (m->v_mps allocated, n samples as src's). */
static shimmy_status operating_from(ident_motion *m, const ident_motion_reuse *r, char *err,
                                    size_t errlen)
{
    const ident_motion *src = r->src;
    size_t n = m->n;
    memcpy(m->v_mps, src->v_mps, n * sizeof *m->v_mps);
    for (size_t k = 0; k < src->n_wheels; k++) {
        m->wheel_hz[k] = malloc(n * sizeof *m->wheel_hz[k]);
        if (m->wheel_hz[k] == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        memcpy(m->wheel_hz[k], src->wheel_hz[k], n * sizeof *m->wheel_hz[k]);
        m->n_wheels = k + 1;
    }
    double **dst[2] = {&m->strut_m, &m->strut_pa};
    const double *from[2] = {src->strut_m, src->strut_pa};
    for (int k = 0; k < 2; k++) {
        if (from[k] == NULL)
            continue;
        *dst[k] = malloc(n * sizeof **dst[k]);
        if (*dst[k] == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        memcpy(*dst[k], from[k], n * sizeof **dst[k]);
    }
    memcpy(m->settings.speed, src->settings.speed, sizeof m->settings.speed);
    memcpy(m->settings.wheels, src->settings.wheels, sizeof m->settings.wheels);
    memcpy(m->settings.strut, src->settings.strut, sizeof m->settings.strut);
    replay_notes(m, src, r->operating_notes);
    return SHIMMY_OK;
}

/* Step 8 borrowed from src (a lean reuse: m->borrowed, t_s and v_mps
 * already src's): the same arrays, not copies. */
static void operating_borrow(ident_motion *m, const ident_motion_reuse *r)
{
    const ident_motion *src = r->src;
    for (size_t k = 0; k < src->n_wheels; k++)
        m->wheel_hz[k] = src->wheel_hz[k];
    m->n_wheels = src->n_wheels;
    m->strut_m = src->strut_m;
    m->strut_pa = src->strut_pa;
    memcpy(m->settings.speed, src->settings.speed, sizeof m->settings.speed);
    memcpy(m->settings.wheels, src->settings.wheels, sizeof m->settings.wheels);
    memcpy(m->settings.strut, src->settings.strut, sizeof m->settings.strut);
    replay_notes(m, src, r->operating_notes);
}

shimmy_status ident_motion_compute(const ingest_recording *rec, const ingest_gear *gear,
                                   const ident_motion_params *p, ident_motion *out,
                                   char *err, size_t errlen)
{
    return ident_motion_compute_reuse(rec, gear, p, NULL, out, err, errlen);
}

shimmy_status ident_motion_compute_reuse(const ingest_recording *rec,
                                         const ingest_gear *gear,
                                         const ident_motion_params *p,
                                         ident_motion_reuse *r, ident_motion *out,
                                         char *err, size_t errlen)
{
    ident_motion_release(out);
    ident_motion_params def;
    if (p == NULL) {
        ident_motion_params_init(&def);
        p = &def;
    }
    shimmy_status st = check_params(p, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    ident_motion *m = out;
    ident_motion_settings *set = &m->settings;
    ident_layout L;
    ident_layout_init(&L);
    mo_input in;
    mo_input_init(&in);
    double *comp[MO_NCOMP] = {NULL, NULL, NULL};
    unsigned char *rel[MO_NCOMP] = {NULL, NULL, NULL};
    dsp_gaps g[MO_NCOMP];
    for (int c = 0; c < MO_NCOMP; c++)
        dsp_gaps_init(&g[c]);

    int named = 0; /* 1: the message names its file (the gear file) */
    int reuse = 0, fill = 0; /* ident_motion_reuse: take from it, fill it */
    st = choose_layout(gear, p, &L, m, err, errlen);
    if (st != SHIMMY_OK) {
        named = 1; /* ident_layout_from_gear names the gear file */
        goto done;
    }
    int integrated = L.kind == IDENT_LAYOUT_ACCELERATION;
    int roll = L.is_solved[IDENT_ROLL];
    int used[MO_NCOMP] = {1, 1, roll};
    snprintf(set->source, sizeof set->source, "%s", rec->source_path ? rec->source_path : "");
    snprintf(set->layout_kind, sizeof set->layout_kind, "%s",
             integrated ? "acceleration" : "displacement");
    ident_layout_describe(&L, set->layout, sizeof set->layout);
    describe_sensors(&L, gear, set->sensors, sizeof set->sensors);
    set->condition = L.condition;
    set->roll_observable = roll;
    set->integrated = integrated;
    set->highpass_hz = integrated ? p->highpass_hz : NAN;
    set->highpass_order = integrated ? p->highpass_order : 0;
    set->unreliable_s = integrated ? p->unreliable_s : 0.0;
    set->max_bridge_s = p->max_bridge_s;
    set->min_segment_s = p->min_segment_s;
    if (integrated)
        snprintf(set->padding, sizeof set->padding,
                 "linear detrend, then AR prediction (Burg, order %.6g s x rate, fitted "
                 "on %.6g s) over %.6g s at each end, its outer %.6g s cosine-tapered to 0",
                 p->ar_order_s, p->ar_fit_s, p->ar_extend_s, p->ar_taper_s);
    else
        snprintf(set->padding, sizeof set->padding, "none (not integrated)");
    if (roll) {
        set->loaded_radius_m = gear->loaded_radius_m;
        if (!(gear->loaded_radius_m > 0.0)) {
            named = 1;
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "%s: [gear] loaded_radius is needed: roll is observable and "
                             "y_c = y_axle + R phi",
                             gear->path ? gear->path : "gear");
            goto done;
        }
    } else
        mo_note(m, "roll is not observable with this layout (%s): phi is not measured and "
                   "y_c = y_axle, as in thesis section 6.1",
                set->layout);
    if (!integrated)
        mo_note(m, "displacement and angle channels: taken as they are (no integration, no "
                   "high-pass; --highpass does not apply)");

    /* the readings on the common grid: from the reuse, or built (and kept
     * by the reuse's first call) */
    reuse = reuse_matches(r, rec, &L);
    fill = r != NULL && !r->filled;
    const mo_input *inp = &in;
    size_t note0 = m->n_notes;
    if (reuse && r->input != NULL) {
        inp = r->input;
        input_from(m, r);
    } else {
        st = mo_input_build(rec, gear, &L, p, &in, m, err, errlen);
        if (st != SHIMMY_OK)
            goto done;
    }
    if (fill) {
        r->rec = rec;
        r->n_sensors = L.n_sensors;
        r->build_notes[0] = note0;
        r->build_notes[1] = m->n_notes;
        r->gear_channel = malloc((L.n_sensors ? L.n_sensors : 1) * sizeof *r->gear_channel);
        if (r->gear_channel == NULL) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            goto done;
        }
        memcpy(r->gear_channel, L.gear_channel, L.n_sensors * sizeof *L.gear_channel);
        /* kept unless large (then every re-run builds them again); the
         * holder failing is out of memory like any other allocation (not a
         * silent fallback: the fault injection counts on every failure
         * being reported) */
        if (in.n * in.ns * (sizeof *in.x + 1) <= IDENT_MOTION_REUSE_MAX_BYTES) {
            r->input = malloc(sizeof in);
            if (r->input == NULL) {
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
                goto done;
            }
            memcpy(r->input, &in, sizeof in);
            mo_input_init(&in);
            inp = r->input;
        }
    }
    size_t n = inp->n;
    double fs = inp->fs;
    if (integrated && !(p->highpass_hz < fs / 2)) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                         "motion: high-pass %g Hz must be below half the rate (%g Hz)",
                         p->highpass_hz, fs / 2);
        goto done;
    }
    m->n = n;
    m->rate_hz = fs;
    /* A lean reuse's re-run borrows what is the first motion's bit for bit:
     * its time axis (t0 + i / fs from the same t0 and rate) and step 8's
     * operating data; and keeps no psi_acc_rad_s2 (the report's, not the
     * verdict's). */
    int lean = reuse && r->lean;
    int borrow = lean && r->src->n == n && r->src->rate_hz == fs &&
                 r->src->t_s[0] == inp->t0 + 0.0 / fs;
    int keep_acc = integrated && !lean;
    /* Every per-sample array of the result in one block (on huge pages when
     * large: shimmy_alloc_large): on this machine class a first-touched 4 KiB
     * page costs microseconds in the kernel, and a motion's dozen fresh
     * arrays were a large part of each (re-)run's time. The components are
     * solved, bridged and integrated in place in y_axle, psi and phi. */
    size_t nd = 4 + (borrow ? 0 : 2) + (keep_acc ? 1 : 0);
    double *blk = work_take(p->scratch, 0, nd * n * sizeof *blk + n);
    m->block = blk;
    m->block_lent = p->scratch != NULL;
    int oom = blk == NULL;
    if (!oom) {
        m->y_axle_m = blk;
        m->y_c_m = blk + n;
        m->psi_rad = blk + 2 * n;
        m->phi_rad = blk + 3 * n;
        blk += 4 * n;
        if (borrow) {
            /* never written through: a borrowed array is only read */
            m->t_s = (double *)r->src->t_s;
            m->v_mps = (double *)r->src->v_mps;
            m->borrowed = 1;
        } else {
            m->t_s = blk;
            m->v_mps = blk + n;
            blk += 2 * n;
        }
        if (keep_acc) {
            m->psi_acc_rad_s2 = blk;
            blk += n;
        }
        m->valid = (unsigned char *)blk;
        memset(m->valid, 0, n);
        comp[MO_LAT] = m->y_axle_m;
        comp[MO_YAW] = m->psi_rad;
        comp[MO_ROLL] = roll ? m->phi_rad : NULL; /* not solved: phi NaN */
    }
    for (int c = 0; c < MO_NCOMP && !oom; c++) {
        if (!used[c])
            continue;
        rel[c] = calloc(n, 1);
        oom |= rel[c] == NULL;
    }
    if (oom) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        goto done;
    }
    if (!borrow)
        for (size_t i = 0; i < n; i++)
            m->t_s[i] = inp->t0 + (double)i / fs;

    mo_kin_stats ks;
    st = mo_kin_solve(&L, inp, p->layout.max_condition, comp, &ks, err, errlen);
    /* the sensors' readings are not needed any more (unless the reuse keeps
     * them): the working memory of what follows is the components' */
    double t0_in = inp->t0;
    mo_input_release(&in);
    if (st != SHIMMY_OK)
        goto done;
    set->n_patterns = ks.n_patterns;
    set->condition_worst = ks.condition_worst;

    /* Segments (step 5). */
    size_t max_bridge = (size_t)floor(p->max_bridge_s * fs + 1e-9);
    size_t min_len = (size_t)ceil(p->min_segment_s * fs - 1e-9);
    size_t urel = integrated ? (size_t)llround(p->unreliable_s * fs) : 0;
    for (int c = 0; c < MO_NCOMP && st == SHIMMY_OK; c++) {
        if (!used[c])
            continue;
        unsigned char *was_bad = rel[c]; /* scratch until the reliable marks */
        for (size_t i = 0; i < n; i++)
            was_bad[i] = !isfinite(comp[c][i]);
        st = dsp_gaps_process(comp[c], NULL, n, max_bridge, DSP_INTERP_CUBIC, min_len,
                              comp[c], &g[c], err, errlen);
        if (st != SHIMMY_OK)
            break;
        unsigned bit = c == MO_LAT ? IDENT_MOTION_LATERAL
                       : c == MO_YAW ? IDENT_MOTION_YAW
                                     : IDENT_MOTION_ROLL;
        for (size_t s = 0; s < g[c].nseg; s++)
            for (size_t i = g[c].seg[s].start; i < g[c].seg[s].start + g[c].seg[s].len;
                 i++) {
                m->valid[i] |= (unsigned char)bit;
                if (was_bad[i])
                    m->valid[i] |= IDENT_MOTION_BRIDGED;
            }
        for (size_t i = 0; i < n; i++)
            if (!(m->valid[i] & bit))
                comp[c][i] = NAN;
        set->n_segments[c] = g[c].nseg;
        set->n_bridged_runs += g[c].n_bridged_runs;
        set->n_bridged_samples += g[c].n_bridged_samples;
        memset(rel[c], 0, n);
        for (size_t s = 0; s < g[c].nseg; s++) {
            const dsp_segment *sg = &g[c].seg[s];
            if (sg->len <= 2 * urel)
                continue;
            memset(rel[c] + sg->start + urel, 1, sg->len - 2 * urel);
        }
    }
    if (st != SHIMMY_OK)
        goto done;
    {
        size_t both = 0;
        for (size_t i = 0; i < n; i++)
            both += (m->valid[i] & (IDENT_MOTION_LATERAL | IDENT_MOTION_YAW)) ==
                    (IDENT_MOTION_LATERAL | IDENT_MOTION_YAW);
        if (both == 0 && n < min_len)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "motion: the record is too short: %g s (%zu samples at %g Hz); "
                             "the double integration needs a valid stretch of at least %g s",
                             (double)n / fs, n, fs, p->min_segment_s);
        else if (both == 0)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                             "motion: no valid stretch of at least %g s where both lateral "
                             "translation and yaw are observed (%zu samples at %g Hz)",
                             p->min_segment_s, n, fs);
        if (both == 0)
            goto done;
    }
    if (integrated) {
        /* Kept for the report's spectrogram: the solved yaw acceleration is
         * what the sensors measured, before the high-pass and the edges. */
        if (keep_acc)
            memcpy(m->psi_acc_rad_s2, comp[MO_YAW], n * sizeof *m->psi_acc_rad_s2);
        st = integrate(comp, g, used, fs, p, m, err, errlen);
        if (st != SHIMMY_OK)
            goto done;
    }

    /* Assemble (step 7): y_axle, psi and phi are the components already. */
    double R = roll ? gear->loaded_radius_m : 0.0;
    for (size_t i = 0; i < n; i++) {
        unsigned char v = m->valid[i];
        if (!roll)
            m->phi_rad[i] = NAN;
        int contact = (v & IDENT_MOTION_LATERAL) && (!roll || (v & IDENT_MOTION_ROLL));
        if (contact) {
            m->valid[i] |= IDENT_MOTION_CONTACT;
            m->y_c_m[i] = m->y_axle_m[i] + (roll ? R * m->phi_rad[i] : 0.0);
        } else
            m->y_c_m[i] = NAN;
        if (contact && (v & IDENT_MOTION_YAW) && rel[MO_LAT][i] && rel[MO_YAW][i] &&
            (!roll || rel[MO_ROLL][i]))
            m->valid[i] |= IDENT_MOTION_RELIABLE;
    }
    note_invalid(m, IDENT_MOTION_LATERAL, "lateral (y_axle)");
    note_invalid(m, IDENT_MOTION_YAW, "yaw (psi)");
    if (roll)
        note_invalid(m, IDENT_MOTION_ROLL, "roll (phi)");
    for (int c = 0; c < MO_NCOMP; c++) { /* done with: before the operating data */
        free(rel[c]);
        rel[c] = NULL;
    }
    note0 = m->n_notes;
    if (borrow)
        operating_borrow(m, r);
    else if (reuse && r->src->n == n && r->src->rate_hz == fs && r->src->t_s[0] == m->t_s[0])
        st = operating_from(m, r, err, errlen);
    else
        st = operating(rec, gear, m, t0_in, fs, &named, err, errlen);
    if (fill && st == SHIMMY_OK) {
        r->operating_notes[0] = note0;
        r->operating_notes[1] = m->n_notes;
        r->src = out;
        r->filled = 1;
    }

done:
    if (st == SHIMMY_OK && out->notes_lost)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (fill && st != SHIMMY_OK)
        ident_motion_reuse_release(r);
    /* Who names the file: the gear file's faults say so themselves (layout,
     * radii); every other fault found here is in the recording's data. */
    if (st != SHIMMY_OK && !named && rec->source_path != NULL && rec->source_path[0])
        shimmy_err_prefix(err, errlen, "%s", rec->source_path);
    for (int c = 0; c < MO_NCOMP; c++) {
        free(rel[c]); /* comp[c] are the result's arrays */
        dsp_gaps_release(&g[c]);
    }
    mo_input_release(&in);
    ident_layout_release(&L);
    if (st != SHIMMY_OK)
        ident_motion_release(out);
    return st;
}

void ident_motion_char_input(const ident_motion *m, unsigned char *reason,
                             struct ident_char_input *in)
{
    memset(in, 0, sizeof *in);
    in->n = m->n;
    in->t0_s = m->n > 0 ? m->t_s[0] : 0.0;
    in->rate_hz = m->rate_hz;
    in->y_c = m->y_c_m;
    in->psi = m->psi_rad;
    in->v = m->v_mps;
    in->reason = reason;
    in->n_wheels = m->n_wheels < IDENT_CHAR_MAX_WHEELS ? m->n_wheels : IDENT_CHAR_MAX_WHEELS;
    for (size_t k = 0; k < in->n_wheels; k++)
        in->wheel_hz[k] = m->wheel_hz[k];
    for (size_t i = 0; i < m->n; i++) {
        unsigned v = m->valid[i], r = 0;
        if (!(v & IDENT_MOTION_CONTACT))
            r |= IDENT_CHAR_LATERAL_INVALID;
        if (!(v & IDENT_MOTION_YAW))
            r |= IDENT_CHAR_YAW_INVALID;
        if (r == 0 && !(v & IDENT_MOTION_RELIABLE))
            r |= IDENT_CHAR_UNRELIABLE;
        if (!isfinite(m->v_mps[i]))
            r |= IDENT_CHAR_NO_SPEED;
        reason[i] = (unsigned char)r;
    }
}
