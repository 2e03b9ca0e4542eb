/* figures_measured.c - the investigation report's figures of what was
 * measured: operating conditions (thesis figure 6.5), wheel speeds with
 * spin-up (6.6), raw accelerations with clipped, missing and time-gap
 * stretches shaded (6.7-6.8), and the spectrogram of the yaw acceleration
 * with the wheel-rotation frequency and its second harmonic. */
#include "report/analysis_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"

#define TWO_PI 6.28318530717958647692
#define NOMEM(err, errlen) shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "report: out of memory")

/* Markers of the landing: touchdown, lift-offs and later contacts. */
static size_t landing_markers(const report_analysis *in, ra_arena *a, report_vmarker *mk,
                              size_t cap)
{
    const ident_landing *L = in->landing;
    size_t n = 0;
    if (L == NULL)
        return 0;
    if (isfinite(L->t_touchdown_s) && n < cap)
        mk[n++] = (report_vmarker){L->t_touchdown_s, "touchdown"};
    for (size_t k = 0; k < L->n_contacts && n + 2 <= cap; k++) {
        if (k > 0 && isfinite(L->t_contact_s[k]))
            mk[n++] = (report_vmarker){L->t_contact_s[k], ra_printf(a, "contact %zu", k + 1)};
        if (isfinite(L->t_liftoff_s[k]))
            mk[n++] = (report_vmarker){L->t_liftoff_s[k], "lift-off"};
    }
    return n;
}

static int any_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i]))
            return 1;
    return 0;
}

shimmy_status ra_fig_operating(const report_analysis *in, const report_analysis_params *p,
                               ra_figs *fs, char *err, size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ident_motion *m = &in->an->motion;
    const ident_landing *L = in->landing;
    double x0 = m->t_s[0], x1 = m->t_s[m->n - 1];

    /* 6.5: ground speed and strut deflection. */
    if (any_finite(m->v_mps, m->n)) {
        report_curve *c = ra_alloc(a, 2 * sizeof *c);
        report_panel *pn = ra_alloc(a, sizeof *pn);
        report_timeseries *ts = ra_alloc(a, sizeof *ts);
        report_vmarker *mk = ra_alloc(a, 2 * IDENT_LANDING_MAX_CONTACTS * sizeof *mk);
        ra_series v, s;
        double *mm = m->strut_m ? ra_doubles(a, m->n) : NULL;
        if (!c || !pn || !ts || !mk || (m->strut_m && !mm) ||
            ra_reduce_mean(a, m->t_s, m->v_mps, m->n, x0, x1, p->plot_columns, &v))
            return NOMEM(err, errlen);
        size_t nc = 0;
        c[nc++] = ra_curve("ground speed", v.x, v.y, v.n, REPORT_DRAW_LINE, 0);
        const char *right = NULL;
        if (mm != NULL && any_finite(m->strut_m, m->n)) {
            for (size_t i = 0; i < m->n; i++)
                mm[i] = 1e3 * m->strut_m[i];
            if (ra_reduce_mean(a, m->t_s, mm, m->n, x0, x1, p->plot_columns, &s))
                return NOMEM(err, errlen);
            c[nc] = ra_curve("strut deflection", s.x, s.y, s.n, REPORT_DRAW_LINE, 1);
            c[nc++].right_axis = 1;
            right = "strut deflection (mm)";
        }
        *pn = ra_panel("ground speed (m/s)", c, nc);
        pn->ylabel_right = right;
        *ts = ra_series_fig("Operating conditions", pn, 1);
        ts->markers = mk;
        ts->nmarkers = landing_markers(in, a, mk, 2 * IDENT_LANDING_MAX_CONTACTS);
        report_figure f = report_figure_timeseries(ts);
        f.height_mm = 90.0;
        const char *cap;
        if (L != NULL && isfinite(L->t_touchdown_s))
            cap = ra_printf(a,
                            "Operating conditions (thesis figure 6.5): ground speed (%s) and "
                            "strut deflection (%s). Touchdown at %.3f s (by the %s); %zu "
                            "contact%s with the runway%s.",
                            m->settings.speed, m->settings.strut, L->t_touchdown_s,
                            L->touchdown_by, L->n_contacts, L->n_contacts == 1 ? "" : "s",
                            L->n_contacts > 1 ? " (the aircraft bounced)" : "");
        else
            cap = ra_printf(a,
                            "Operating conditions (thesis figure 6.5): ground speed (%s) and "
                            "strut deflection (%s). %s",
                            m->settings.speed, m->settings.strut,
                            L != NULL && L->on_ground_at_start
                                ? "The recording starts on the ground: no touchdown in it."
                                : "No touchdown found.");
        if (ra_add(fs, "operating", RA_SEC_MEASURED, f, cap))
            return NOMEM(err, errlen);
    }

    /* 6.6: wheel speeds, with V / R_e and the spin-up times. */
    size_t nw = m->n_wheels;
    if (nw == 0)
        return SHIMMY_OK;
    double re = in->gear->rolling_radius_m;
    report_curve *c = ra_alloc(a, (nw + 1) * sizeof *c);
    report_panel *pn = ra_alloc(a, sizeof *pn);
    report_timeseries *ts = ra_alloc(a, sizeof *ts);
    size_t cap_mk = 2 * IDENT_LANDING_MAX_CONTACTS + IDENT_MOTION_MAX_WHEELS;
    report_vmarker *mk = ra_alloc(a, cap_mk * sizeof *mk);
    double *w = ra_doubles(a, m->n);
    if (!c || !pn || !ts || !mk || !w)
        return NOMEM(err, errlen);
    size_t nc = 0;
    if (re > 0.0 && any_finite(m->v_mps, m->n)) {
        for (size_t i = 0; i < m->n; i++)
            w[i] = m->v_mps[i] / re;
        ra_series s;
        if (ra_reduce_mean(a, m->t_s, w, m->n, x0, x1, p->plot_columns, &s))
            return NOMEM(err, errlen);
        c[nc++] = ra_curve("V / R_e (free rolling)", s.x, s.y, s.n, REPORT_DRAW_LINE, 4);
    }
    size_t nwc = 0;
    for (size_t k = 0; k < nw; k++) {
        if (!any_finite(m->wheel_hz[k], m->n))
            continue;
        for (size_t i = 0; i < m->n; i++)
            w[i] = TWO_PI * m->wheel_hz[k][i];
        ra_series s;
        if (ra_reduce_mean(a, m->t_s, w, m->n, x0, x1, p->plot_columns, &s))
            return NOMEM(err, errlen);
        c[nc++] = ra_curve(ra_wheel_name(a, m, k), s.x, s.y, s.n, REPORT_DRAW_LINE, (int)k);
        nwc++;
    }
    if (nwc == 0)
        return SHIMMY_OK;
    *pn = ra_panel("wheel speed (rad/s)", c, nc);
    *ts = ra_series_fig("Wheel speeds", pn, 1);
    size_t nm = 0;
    if (L != NULL && isfinite(L->t_touchdown_s))
        mk[nm++] = (report_vmarker){L->t_touchdown_s, "touchdown"};
    char spun[512] = "";
    size_t len = 0;
    for (size_t k = 0; L != NULL && k < L->n_wheels && k < nw; k++) {
        const char *name = ra_wheel_name(a, m, k);
        if (isfinite(L->t_spinup_s[k])) {
            mk[nm++] = (report_vmarker){L->t_spinup_s[k], ra_printf(a, "spin-up %s", name)};
            len += (size_t)snprintf(spun + len, len < sizeof spun ? sizeof spun - len : 0,
                                    "%s%s at %.3f s", len ? ", " : "", name, L->t_spinup_s[k]);
        } else
            len += (size_t)snprintf(spun + len, len < sizeof spun ? sizeof spun - len : 0,
                                    "%s%s not in the recording", len ? ", " : "", name);
        if (len >= sizeof spun)
            len = sizeof spun - 1;
    }
    ts->markers = mk;
    ts->nmarkers = nm;
    report_figure f = report_figure_timeseries(ts);
    f.height_mm = 90.0;
    ident_landing_params lp;
    ident_landing_params_init(&lp);
    if (in->landing_params != NULL)
        lp = *in->landing_params;
    const char *cap = ra_printf(
        a,
        "Wheel speeds (thesis figure 6.6) with the free-rolling speed V / R_e (R_e = %.3g m). "
        "Spin-up (%.0f %% of V / R_e): %s.%s",
        re, 100.0 * lp.spinup_fraction, L != NULL && spun[0] ? spun : "not determined",
        strncmp(m->settings.speed, "wheel", 5) == 0
            ? " The ground speed is the fastest wheel's, so that wheel's spin-up is not "
              "observable."
            : "");
    if (ra_add(fs, "wheel_speeds", RA_SEC_MEASURED, f, cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}

/* Runs of samples with any of `bits` in flags, as shades (merged when closer
 * than `merge` s). Returns the count (<= cap). */
static size_t flag_shades(const ingest_recording *rec, const ingest_channel *ch,
                          unsigned bits, double merge, int style, const char *label,
                          report_shade *sh, size_t cap)
{
    if (ch->flags == NULL)
        return 0;
    const ingest_timebase *tb = &rec->timebases[ch->timebase];
    double half = tb->rate_hz > 0.0 ? 0.5 / tb->rate_hz : 0.0;
    size_t n = 0;
    for (size_t i = 0; i < tb->n;) {
        if (!(ch->flags[i] & bits)) {
            i++;
            continue;
        }
        size_t j = i;
        while (j < tb->n && (ch->flags[j] & bits))
            j++;
        double a = ingest_channel_time(rec, ch, i) - half;
        double b = ingest_channel_time(rec, ch, j - 1) + half;
        if (n > 0 && a - sh[n - 1].x1 < merge)
            sh[n - 1].x1 = b;
        else if (n < cap)
            sh[n++] = (report_shade){a, b, style, label};
        else
            sh[n - 1].x1 = b;
        i = j;
    }
    return n;
}

/* Time gaps of explicit time bases (intervals > gap_factor x median). */
static size_t gap_shades(const report_analysis *in, const ingest_channel *ch, report_shade *sh,
                         size_t cap)
{
    const ingest_timebase *tb = &in->rec->timebases[ch->timebase];
    const ingest_time_result *tr = &in->time[ch->timebase];
    ingest_time_params tp;
    ingest_time_params_init(&tp);
    if (in->time_params != NULL)
        tp = *in->time_params;
    size_t n = 0;
    if (tb->t_s == NULL || tr->n_gaps == 0 || !(tr->median_dt_s > 0.0))
        return 0;
    for (size_t i = 1; i < tb->n && n < cap; i++)
        if (tb->t_s[i] - tb->t_s[i - 1] > tp.gap_factor * tr->median_dt_s)
            sh[n++] = (report_shade){tb->t_s[i - 1], tb->t_s[i], 2, "time gap"};
    return n;
}

#define MAX_SHADES 120

shimmy_status ra_fig_accelerations(const report_analysis *in,
                                   const report_analysis_params *p, ra_figs *fs, char *err,
                                   size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ingest_recording *rec = in->rec;
    size_t idx[64], na = 0;
    for (size_t c = 0; c < rec->n_channels && na < 64; c++) {
        const ingest_gear_channel *g = ingest_gear_find(in->gear, rec->channels[c].name);
        if (g != NULL && g->role == INGEST_ROLE_ACCELERATION)
            idx[na++] = c;
    }
    if (na == 0)
        return SHIMMY_OK;
    /* At most 3 panels a figure, spread evenly (4 channels: 2 + 2). */
    size_t nfig = (na + 2) / 3;
    size_t done = 0;
    for (size_t fi = 0; fi < nfig; fi++) {
        size_t np = (na - done) / (nfig - fi);
        report_panel *pn = ra_alloc(a, np * sizeof *pn);
        report_curve *cv = ra_alloc(a, np * sizeof *cv);
        report_timeseries *ts = ra_alloc(a, sizeof *ts);
        if (!pn || !cv || !ts)
            return NOMEM(err, errlen);
        char names[400] = "";
        size_t len = 0, nclip = 0, nmiss = 0, ngap = 0;
        double bin = 0.0;
        for (size_t k = 0; k < np; k++) {
            const ingest_channel *ch = &rec->channels[idx[done + k]];
            const ingest_timebase *tb = &rec->timebases[ch->timebase];
            double *t = ra_doubles(a, tb->n);
            report_shade *sh = ra_alloc(a, MAX_SHADES * sizeof *sh);
            if (!t || !sh)
                return NOMEM(err, errlen);
            for (size_t i = 0; i < tb->n; i++)
                t[i] = ingest_channel_time(rec, ch, i);
            ra_series s;
            if (ra_reduce(a, t, ch->samples, tb->n, t[0], t[tb->n - 1], p->plot_columns, &s))
                return NOMEM(err, errlen);
            cv[k] = ra_curve(NULL, s.x, s.y, s.n, REPORT_DRAW_LINE, 0);
            double merge = (t[tb->n - 1] - t[0]) / (double)p->plot_columns;
            if (tb->n > 2 * p->plot_columns)
                bin = fmax(bin, merge);
            size_t ns = flag_shades(rec, ch, INGEST_FLAG_CLIPPED, merge, 0, "clipped", sh,
                                    MAX_SHADES / 3);
            nclip += ns;
            size_t nm = flag_shades(rec, ch, INGEST_FLAG_MISSING, merge, 1, "missing (NaN)",
                                    sh + ns, MAX_SHADES / 3);
            nmiss += nm;
            size_t ng = gap_shades(in, ch, sh + ns + nm, MAX_SHADES / 3);
            ngap += ng;
            pn[k] = ra_panel(ra_printf(a, "%s (%s)", ch->name, ra_unit_text(a, ch->unit)),
                             &cv[k], 1);
            pn[k].shades = sh;
            pn[k].nshades = ns + nm + ng;
            len += (size_t)snprintf(names + len, len < sizeof names ? sizeof names - len : 0,
                                    "%s%s", k ? ", " : "", ch->name);
            if (len >= sizeof names)
                len = sizeof names - 1;
        }
        *ts = ra_series_fig(nfig > 1 ? ra_printf(a, "Raw accelerations (%zu of %zu)", fi + 1,
                                                 nfig)
                                     : "Raw accelerations",
                            pn, np);
        report_figure f = report_figure_timeseries(ts);
        f.height_mm = 30.0 + 38.0 * (double)np;
        const char *cap = ra_printf(
            a,
            "Raw accelerations %s as recorded (converted to SI), thesis figures 6.7-6.8. %s%s%s"
            "%s",
            names, nclip ? "Grey: samples stuck at the channel's extreme (clipped). " : "",
            nmiss ? "Hatched: missing samples (NaN). " : "",
            ngap ? "Cross-hatched: gaps in the time base. " : "",
            bin > 0.0 ? ra_printf(a, "Drawn as the minimum and maximum per %.2g ms.", 1e3 * bin)
                      : "");
        if (ra_add(fs, "accelerations", RA_SEC_MEASURED, f, cap))
            return NOMEM(err, errlen);
        done += np;
    }
    return SHIMMY_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

shimmy_status ra_fig_spectrogram(const report_analysis *in, const report_analysis_params *p,
                                 ra_figs *fs, char *err, size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ident_motion *m = &in->an->motion;
    const ident_char_params *cp = &in->an->params;
    size_t n = m->n;
    double fs_hz = m->rate_hz;
    size_t nper = dsp_fftsize_good((size_t)ceil(p->spec_segment_s * fs_hz));
    if (nper < 16 || nper > n)
        return SHIMMY_OK; /* too short a record for a spectrogram */
    size_t hop = (size_t)llround((1.0 - p->spec_overlap) * (double)nper);
    hop = hop < 1 ? 1 : hop > nper ? nper : hop;
    size_t nover = nper - hop;

    /* The yaw acceleration: as solved from the accelerometers, else psi
     * differentiated twice (central differences). */
    double *x = ra_doubles(a, n);
    unsigned char *bad = ra_alloc(a, n);
    if (!x || !bad)
        return NOMEM(err, errlen);
    int solved = m->psi_acc_rad_s2 != NULL;
    for (size_t i = 0; i < n; i++) {
        double v = NAN;
        if (solved)
            v = m->psi_acc_rad_s2[i];
        else if (i > 0 && i + 1 < n)
            v = (m->psi_rad[i + 1] - 2.0 * m->psi_rad[i] + m->psi_rad[i - 1]) * fs_hz * fs_hz;
        bad[i] = !isfinite(v);
        x[i] = bad[i] ? 0.0 : v;
    }
    dsp_stft *h = NULL;
    shimmy_status st = dsp_stft_create(n, nper, nover, fs_hz, NULL, &h, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    size_t nf = dsp_stft_nfreq(h), nt = dsp_stft_nseg(h);
    double *f = ra_doubles(a, nf), *tt = ra_doubles(a, nt), *sxx = ra_doubles(a, nf * nt);
    if (!f || !tt || !sxx) {
        dsp_stft_destroy(h);
        return NOMEM(err, errlen);
    }
    dsp_stft_freqs(h, f);
    dsp_stft_times(h, tt);
    dsp_stft_execute(h, x, sxx);
    dsp_stft_destroy(h);
    double flo = cp->fit.band_lo_hz, fhi = cp->fit.band_hi_hz, df = f[1] - f[0];
    size_t j0 = 0, j1 = nf;
    while (j0 + 1 < nf && f[j0 + 1] < flo)
        j0++;
    while (j1 > j0 + 2 && f[j1 - 2] > fhi)
        j1--;
    size_t nb = j1 - j0;
    double *z = ra_doubles(a, nt * nb), *w1 = ra_doubles(a, nt), *w2 = ra_doubles(a, nt);
    if (!z || !w1 || !w2)
        return NOMEM(err, errlen);
    double t0 = m->t_s[0];
    for (size_t k = 0; k < nt; k++) {
        size_t i0 = k * hop, invalid = 0;
        for (size_t i = i0; i < i0 + nper; i++)
            invalid += bad[i];
        for (size_t j = 0; j < nb; j++) {
            double v = sxx[(j0 + j) * nt + k];
            z[k * nb + j] = invalid == 0 && v > 0.0 ? 10.0 * log10(v) : NAN;
        }
        /* wheel rotation over the segment: the faster wheel, when turning */
        double sum = 0.0;
        size_t cnt = 0;
        for (size_t i = i0; i < i0 + nper && m->n_wheels > 0; i++) {
            double fw = NAN;
            for (size_t q = 0; q < m->n_wheels; q++)
                if (isfinite(m->wheel_hz[q][i]) && !(m->wheel_hz[q][i] <= fw))
                    fw = m->wheel_hz[q][i];
            if (isfinite(fw)) {
                sum += fw;
                cnt++;
            }
        }
        double fw = cnt ? sum / (double)cnt : NAN;
        w1[k] = fw >= cp->wheel_min_hz ? fw : NAN;
        w2[k] = 2.0 * w1[k];
        tt[k] += t0;
    }
    /* the measured frequency of the windows with an oscillation */
    const ident_char_result *r = &in->an->result;
    double *pt = ra_doubles(a, r->n_windows + 1), *pf = ra_doubles(a, r->n_windows + 1);
    report_curve *lines = ra_alloc(a, 3 * sizeof *lines);
    report_spectrogram *sp = ra_alloc(a, sizeof *sp);
    if (!pt || !pf || !lines || !sp)
        return NOMEM(err, errlen);
    size_t npw = 0;
    for (size_t i = 0; i < r->n_windows; i++)
        if (r->windows[i].present && r->windows[i].fit_ok) {
            pt[npw] = r->windows[i].t_mid_s;
            pf[npw++] = r->windows[i].f_hz;
        }
    size_t nl = 0;
    if (any_finite(w1, nt)) {
        lines[nl++] = ra_curve("wheel rotation", tt, w1, nt, REPORT_DRAW_LINE, 1);
        lines[nl++] = ra_curve("2 × wheel rotation", tt, w2, nt, REPORT_DRAW_LINE, 2);
    }
    if (npw > 0)
        lines[nl++] = ra_curve("fitted f (windows with oscillation)", pt, pf, npw,
                               REPORT_DRAW_POINTS, 3);
    memset(sp, 0, sizeof *sp);
    sp->title = "Yaw acceleration spectrogram";
    sp->zlabel = "PSD (dB re 1 (rad/s²)²/Hz)";
    sp->z = z;
    sp->nt = nt;
    sp->nf = nb;
    sp->t0 = tt[0];
    sp->dt = (double)hop / fs_hz;
    sp->f0 = f[j0];
    sp->df = df;
    sp->fmin = flo;
    sp->fmax = fhi;
    /* colours from the noise floor (5th percentile) to the maximum */
    double *sorted = ra_doubles(a, nt * nb);
    if (sorted == NULL)
        return NOMEM(err, errlen);
    size_t nz = 0;
    for (size_t i = 0; i < nt * nb; i++)
        if (isfinite(z[i]))
            sorted[nz++] = z[i];
    sp->zmin = sp->zmax = NAN;
    if (nz > 0) {
        qsort(sorted, nz, sizeof *sorted, cmp_double);
        double top = sorted[nz - 1], floor5 = sorted[(size_t)(0.05 * (double)(nz - 1))];
        sp->zmax = top;
        sp->zmin = fmax(floor5, top - p->spec_range_db);
        if (!(top - sp->zmin >= 20.0))
            sp->zmin = top - 20.0;
    }
    sp->z_span = p->spec_range_db;
    sp->cmap = REPORT_CMAP_VIRIDIS;
    sp->lines = lines;
    sp->nlines = nl;
    report_figure fig = report_figure_spectrogram(sp);
    const char *cap = ra_printf(
        a,
        "Spectrogram of the yaw acceleration %s in the shimmy band %g-%g Hz (Hann segments "
        "of %.3g s, %.0f %% overlap, %.2g Hz resolution; colours from the noise floor, the "
        "5th percentile, to the maximum; segments with invalid samples are blank), with the rotation frequency of the faster wheel and its second harmonic: "
        "shimmy does not follow them, a forced oscillation does.",
        solved ? "as solved from the accelerometers (before integration)"
               : "(yaw angle differentiated twice)",
        flo, fhi, (double)nper / fs_hz, 100.0 * (double)nover / (double)nper, df);
    if (ra_add(fs, "spectrogram", RA_SEC_MEASURED, fig, cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}
