/* segmented.c - the identification of a long recording in segments
 * (identify/segmented.h: the method, what is approximated, memory). */
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "dsp/dsp.h"
#include "identify/char_internal.h"
#include "identify/segmented.h"
#include "ingest/survey.h"

/* ------------------------------------------------------------ parameters -- */

void ident_segment_params_init(ident_segment_params *p)
{
    p->segment_s = NAN;
    p->quiet_boundaries = 1;
}

const shimmy_param ident_segment_params_table[] = {
    {"segment_s", "s", SHIMMY_P_DOUBLE, offsetof(ident_segment_params, segment_s), 0,
     604800, SHIMMY_P_NAN_OK | SHIMMY_P_OPTION, 0,
     "core length of a segment of a long record (0: the whole record at once; at least "
     "10 s otherwise; not given: automatic)"},
};
const size_t ident_segment_params_table_n =
    sizeof ident_segment_params_table / sizeof ident_segment_params_table[0];

#define SEGMENT_MIN_S 10.0

static shimmy_status segment_params_check(const ident_segment_params *sp, char *err,
                                          size_t errlen)
{
    shimmy_status st = shimmy_param_check(ident_segment_params_table,
                                          ident_segment_params_table_n, sp, "segments", err,
                                          errlen);
    if (st == SHIMMY_OK && sp->segment_s > 0 && sp->segment_s < SEGMENT_MIN_S)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                         "segments: segment_s = %g s: must be 0 (the whole record) or at "
                         "least %g s (each segment is loaded with a pad at both sides)",
                         sp->segment_s, SEGMENT_MIN_S);
    return st;
}

double ident_segment_pad_s(const ident_analysis_params *p, double fs)
{
    double overlap = (double)ident_motion_overlap_n(&p->motion, fs) / fs;
    double window = p->chr.window_s > 0 ? p->chr.window_s
                                        : p->chr.window_cycles / p->chr.fit.band_lo_hz;
    return overlap + p->motion.unreliable_s + window;
}

void ident_segment_info_init(ident_segment_info *i)
{
    memset(i, 0, sizeof *i);
    i->f_dom_hz = NAN;
    i->span_s[0] = i->span_s[1] = NAN;
}

/* ------------------------------------------------------------------ plan -- */

typedef struct seg_plan {
    double lo, hi;      /* the span analysed (s) */
    double from, to;    /* the range given (NAN: open) */
    double S, pad;
    size_t n;           /* segments */
    double *b;          /* n + 1 core boundaries (owned): b[0] = lo, b[n] = inf;
                           lo + k S until moved to a quiet second */
} seg_plan;

static void core_of(const seg_plan *pl, size_t k, double *c0, double *c1)
{
    *c0 = pl->b[k];
    *c1 = pl->b[k + 1];
}

/* The range segment k loads, given a load start (NAN: core start - pad). */
static void load_of(const seg_plan *pl, size_t k, double start, double *a, double *b)
{
    double c0, c1;
    core_of(pl, k, &c0, &c1);
    *a = k == 0 ? pl->from : isnan(start) ? c0 - pl->pad : start;
    *b = k + 1 == pl->n ? pl->to : c1 + pl->pad;
    if (k > 0 && !(*a >= pl->lo - pl->pad))
        *a = c0 - pl->pad;
    /* never outside the range given (a pad longer than a core) */
    if (k > 0 && !isnan(pl->from) && *a < pl->from)
        *a = pl->from;
    if (k + 1 < pl->n && !isnan(pl->to) && *b > pl->to)
        *b = pl->to;
}

/* --------------------------------------------------- dominant frequency -- */

/* Pass 1 accumulators: the Welch periodograms of psi and y_c over the
 * cores, on the record's frame grid, and each signal's sum of squares. */
typedef struct fdom_acc {
    size_t nseg, step, nf;
    double *psd[2];   /* sum over frames of the periodogram, per signal */
    double ss[2];     /* sum of squares about the segment's mean */
    size_t used;      /* usable samples (the same for both signals) */
    double *tmp, *x;  /* nf; the frames' samples (grown) */
    size_t x_cap;
} fdom_acc;

static int usable_at(const ident_char_input *in, size_t i)
{
    return (in->reason == NULL || in->reason[i] == 0) && isfinite(in->y_c[i]) &&
           isfinite(in->psi[i]);
}

/* Adds the core [i0, i1) of a segment's motion; g0: index of the segment's
 * first sample on the record's grid (frames start at multiples of step). */
static shimmy_status fdom_add(fdom_acc *A, const ident_char_input *in, long g0, size_t i0,
                              size_t i1, char *err, size_t errlen)
{
    if (i1 > in->n)
        i1 = in->n;
    if (i1 <= i0)
        return SHIMMY_OK;
    /* frames whose start lies in the core and that fit into the motion */
    long gs = g0 + (long)i0;
    long first = gs <= 0 ? 0 : (gs + (long)A->step - 1) / (long)A->step;
    size_t fs = (size_t)(first * (long)A->step - g0);
    size_t nfr = 0;
    while (fs + nfr * A->step < i1 && fs + nfr * A->step + A->nseg <= in->n)
        nfr++;
    for (int k = 0; k < 2; k++) {
        const double *s = k ? in->y_c : in->psi;
        double mean = 0;
        size_t used = 0;
        for (size_t i = i0; i < i1; i++)
            if (usable_at(in, i)) {
                mean += s[i];
                used++;
            }
        if (used == 0)
            return SHIMMY_OK;
        mean /= (double)used;
        for (size_t i = i0; i < i1; i++)
            if (usable_at(in, i))
                A->ss[k] += (s[i] - mean) * (s[i] - mean);
        if (k == 0)
            A->used += used;
        if (nfr == 0)
            continue;
        size_t len = (nfr - 1) * A->step + A->nseg;
        if (len > A->x_cap) {
            double *nx = realloc(A->x, len * sizeof *nx);
            if (nx == NULL)
                return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            A->x = nx;
            A->x_cap = len;
        }
        for (size_t i = 0; i < len; i++)
            A->x[i] = usable_at(in, fs + i) ? s[fs + i] - mean : 0.0;
        dsp_welch *w = NULL;
        shimmy_status st = dsp_welch_create(len, A->nseg, A->nseg - A->step, in->rate_hz,
                                            NULL, &w, err, errlen);
        if (st != SHIMMY_OK)
            return st;
        dsp_welch_execute(w, A->x, A->tmp);
        dsp_welch_destroy(w);
        for (size_t j = 0; j < A->nf; j++)
            A->psd[k][j] += A->tmp[j] * (double)nfr;
    }
    return SHIMMY_OK;
}

/* The peak in the band, as ident_char_analyse's dominant_frequency: each
 * signal normalised by its RMS over the record, parabolic interpolation of
 * the log power; the band's geometric middle when nothing is usable. */
static double fdom_peak(const fdom_acc *A, const ident_char_params *p, double rate)
{
    const double lo = p->fit.band_lo_hz, hi = p->fit.band_hi_hz;
    double f = sqrt(lo * hi);
    if (A->used == 0 || A->nf < 3)
        return f;
    double *sum = A->tmp;
    for (size_t j = 0; j < A->nf; j++) {
        sum[j] = 0;
        for (int k = 0; k < 2; k++)
            if (A->ss[k] > 0)
                sum[j] += A->psd[k][j] / (A->ss[k] / (double)A->used);
    }
    double df = rate / (double)A->nseg;
    size_t jlo = (size_t)ceil(lo / df), jhi = (size_t)floor(hi / df);
    if (jlo < 1)
        jlo = 1;
    if (jhi + 1 >= A->nf)
        jhi = A->nf - 2;
    if (jlo > jhi)
        return f;
    size_t best = jlo;
    for (size_t j = jlo; j <= jhi; j++)
        if (sum[j] > sum[best])
            best = j;
    double delta = 0;
    if (sum[best - 1] > 0 && sum[best] > 0 && sum[best + 1] > 0) {
        double lm = log(sum[best - 1]), l0 = log(sum[best]), lp = log(sum[best + 1]);
        double den = lm - 2 * l0 + lp;
        if (den < 0)
            delta = fmax(-0.5, fmin(0.5, 0.5 * (lm - lp) / den));
    }
    if (sum[best] > 0)
        f = fmin(hi, fmax(lo, ((double)best + delta) * df));
    return f;
}

static void fdom_release(fdom_acc *A)
{
    free(A->psd[0]);
    free(A->psd[1]);
    free(A->tmp);
    free(A->x);
    memset(A, 0, sizeof *A);
}

/* ------------------------------------------------------------- progress -- */

static void progress(const char *pass, size_t done, size_t n)
{
    char what[96];
    snprintf(what, sizeof what, "identify: %s, %zu of %zu segments done", pass, done, n);
    shimmy_progress(what, (double)done / (double)n);
}

/* ---------------------------------------------------------------- merge -- */

/* A window's peaks, for the events' (event_peaks of char_analyse.c on the
 * window's samples). */
typedef struct win_peak {
    double psi, t_psi, y, t_y;
} win_peak;

#define MAX_MOTION_NOTES 32

typedef struct seg_state {
    const seg_plan *pl;
    const ident_analysis_params *p;
    ident_analysis *out;
    ident_segment_info *info;
    /* the window grid, from the first segment analysed */
    int have_grid;
    double g_t0, rate;
    size_t wn, hn;
    long next_K;          /* the next window index to keep */
    long K_end;           /* windows of the record: K < K_end */
    /* windows */
    ident_char_window *w;
    win_peak *pk;
    size_t nw, cap;
    /* segments failed before the grid was known: their cores */
    size_t n_pending;
    size_t *pending;
    /* plausibility: per merged item, the segments that had it */
    size_t plaus_count[IDENT_PLAUS_MAX];
    size_t plaus_seg[IDENT_PLAUS_MAX];
    size_t n_analysed;
    /* axis re-runs */
    ident_plaus_axis axis[IDENT_PLAUS_MAX];
    size_t n_axis;
    ident_plaus_axis mirror;
    int have_mirror;
    /* strut-load a: the segments' medians */
    double *a_med;
    size_t n_a;
    /* the first error of a segment */
    shimmy_status first_st;
    char first_err[SHIMMY_ERRLEN];
} seg_state;

static shimmy_status grow(seg_state *S, size_t more, char *err, size_t errlen)
{
    if (S->nw + more <= S->cap)
        return SHIMMY_OK;
    size_t cap = S->cap ? S->cap : 1024;
    while (cap < S->nw + more)
        cap *= 2;
    ident_char_window *w = realloc(S->w, cap * sizeof *w);
    if (w == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    S->w = w;
    win_peak *pk = realloc(S->pk, cap * sizeof *pk);
    if (pk == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    S->pk = pk;
    S->cap = cap;
    return SHIMMY_OK;
}

/* The first window index whose start lies at or after t. */
static long K_at(const seg_state *S, double t)
{
    if (isinf(t))
        return t > 0 ? S->K_end : -S->K_end;
    return (long)ceil((t - S->g_t0) * S->rate / (double)S->hn - 1e-6);
}

/* Unusable rows for the grid's windows K0 <= K < K1 (those a segment did
 * not analyse). */
static shimmy_status placeholder_rows(seg_state *S, long K0, long K1, char *err,
                                      size_t errlen)
{
    long Kmin = K_at(S, S->pl->lo - 0.5 / S->rate);
    if (K0 < Kmin)
        K0 = Kmin;
    if (K0 < S->next_K)
        K0 = S->next_K;
    if (K1 > S->K_end)
        K1 = S->K_end;
    if (K1 <= K0)
        return SHIMMY_OK;
    shimmy_status st = grow(S, (size_t)(K1 - K0), err, errlen);
    if (st != SHIMMY_OK)
        return st;
    for (long K = K0; K < K1; K++) {
        ident_char_window *w = &S->w[S->nw];
        memset(w, 0, sizeof *w);
        double *d[] = {&w->f_hz, &w->v_mps, &w->lambda_m, &w->lambda_over_a, &w->amp_y_m,
                       &w->amp_psi_rad, &w->eta_m, &w->eta_over_a, &w->xi_deg,
                       &w->growth_per_s, &w->damping_ratio, &w->f_se_hz, &w->eta_se_m,
                       &w->xi_se_deg, &w->growth_se_per_s, &w->amp_psi_se_rad, &w->r2_y,
                       &w->r2_psi, &w->r2, &w->f0_hz, &w->a_m, &w->rms_psi_rad};
        for (size_t i = 0; i < sizeof d / sizeof d[0]; i++)
            *d[i] = NAN;
        for (int m = 0; m < MODEL_TYRE_N_MODELS; m++)
            w->w_over_a[m] = NAN;
        for (int q = 0; q < IDENT_CHAR_MAX_WHEELS; q++)
            w->wheel_hz[q] = NAN;
        w->locked_wheel = -1;
        w->event = -1;
        w->i0 = K >= 0 ? (size_t)K * S->hn : 0;
        w->n = S->wn;
        w->t_start_s = S->g_t0 + (double)K * (double)S->hn / S->rate;
        w->t_end_s = w->t_start_s + (double)(S->wn - 1) / S->rate;
        w->t_mid_s = 0.5 * (w->t_start_s + w->t_end_s);
        w->reasons = IDENT_CHAR_LATERAL_INVALID | IDENT_CHAR_YAW_INVALID |
                     IDENT_CHAR_NONFINITE;
        S->pk[S->nw] = (win_peak){NAN, NAN, NAN, NAN};
        S->nw++;
    }
    S->next_K = K1;
    return SHIMMY_OK;
}

/* ... for the windows of segment k's core. */
static shimmy_status placeholders(seg_state *S, size_t k, char *err, size_t errlen)
{
    double c0, c1;
    core_of(S->pl, k, &c0, &c1);
    return placeholder_rows(S, K_at(S, c0), K_at(S, c1), err, errlen);
}

/* The largest |psi| and |y_c| over a window's samples, with the masks of
 * event_peaks (char_analyse.c). */
static win_peak window_peak(const ident_char_input *in, size_t i0, size_t n)
{
    win_peak pk = {NAN, NAN, NAN, NAN};
    for (size_t i = i0; i < i0 + n && i < in->n; i++) {
        int yaw_ok = in->reason == NULL || !(in->reason[i] & IDENT_CHAR_YAW_INVALID);
        int lat_ok = in->reason == NULL ||
                     !(in->reason[i] & (IDENT_CHAR_LATERAL_INVALID | IDENT_CHAR_UNRELIABLE));
        double t = in->t0_s + (double)i / in->rate_hz;
        if (yaw_ok && isfinite(in->psi[i]) && !(fabs(in->psi[i]) <= pk.psi)) {
            pk.psi = fabs(in->psi[i]);
            pk.t_psi = t;
        }
        if (lat_ok && isfinite(in->y_c[i]) && !(fabs(in->y_c[i]) <= pk.y)) {
            pk.y = fabs(in->y_c[i]);
            pk.t_y = t;
        }
    }
    return pk;
}

/* 1 when a and b are the same sentence up to their numbers (the strut-load
 * a of each segment: the first segment's is kept). */
static int same_words(const char *a, const char *b)
{
    for (;;) {
        while (*a != '\0' && (strchr("0123456789.", *a) != NULL))
            a++;
        while (*b != '\0' && (strchr("0123456789.", *b) != NULL))
            b++;
        if (*a != *b)
            return 0;
        if (*a == '\0')
            return 1;
        a++;
        b++;
    }
}

/* Sentences are kept once (the same up to their numbers: the first). */
static void add_analysis_note(ident_analysis *a, const char *text)
{
    for (size_t i = 0; i < a->n_notes; i++)
        if (same_words(a->notes[i], text))
            return;
    if (a->n_notes < IDENT_ANALYSIS_MAX_NOTES)
        snprintf(a->notes[a->n_notes++], sizeof a->notes[0], "%s", text);
}

static shimmy_status add_motion_note(ident_motion *m, const char *text, char *err,
                                     size_t errlen)
{
    for (size_t i = 0; i < m->n_notes; i++)
        if (strcmp(m->notes[i], text) == 0)
            return SHIMMY_OK;
    if (m->n_notes >= MAX_MOTION_NOTES)
        return SHIMMY_OK;
    char **nn = realloc(m->notes, (m->n_notes + 1) * sizeof *nn);
    if (nn == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    m->notes = nn;
    if ((nn[m->n_notes] = shimmy_strdup(text)) == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    m->n_notes++;
    return SHIMMY_OK;
}

/* The plausibility items of segment k (not the roll bound and the axis
 * sentences: they are made for the record). */
static void merge_plaus(seg_state *S, const ident_plaus *pl, size_t k)
{
    ident_plaus *out = &S->out->plaus;
    for (size_t i = 0; i < pl->n; i++) {
        const ident_plaus_item *it = &pl->items[i];
        if (strcmp(it->check, "roll") == 0 || strcmp(it->check, "axis") == 0 ||
            strcmp(it->check, "frame") == 0)
            continue;
        size_t j = 0;
        while (j < out->n && !(strcmp(out->items[j].check, it->check) == 0 &&
                               strcmp(out->items[j].channel, it->channel) == 0))
            j++;
        if (j == out->n) {
            if (out->n >= IDENT_PLAUS_MAX)
                continue;
            out->items[out->n++] = *it;
            S->plaus_count[j] = 1;
            S->plaus_seg[j] = k;
            continue;
        }
        S->plaus_count[j]++;
        if (it->level > out->items[j].level) {
            out->items[j] = *it;
            S->plaus_seg[j] = k;
        }
    }
    /* axis re-runs: the first of shimmy > other > forced > damped > none */
    for (size_t i = 0; i < pl->n_axis && i < IDENT_PLAUS_MAX; i++) {
        const ident_plaus_axis *ax = &pl->axis[i];
        ident_plaus_axis *m = &S->axis[i];
        if (i >= S->n_axis) {
            *m = *ax;
            S->n_axis = i + 1;
            continue;
        }
        if (!ax->ok)
            m->ok = 0;
        else if (m->ok && ax->verdict > m->verdict) {
            m->verdict = ax->verdict;
            m->eta_m = ax->eta_m;
            m->xi_deg = ax->xi_deg;
        }
    }
    if (!S->have_mirror) {
        S->mirror = pl->mirror_y;
        S->have_mirror = 1;
    } else if (!pl->mirror_y.ok) {
        S->mirror.ok = 0;
    } else if (S->mirror.ok && pl->mirror_y.verdict > S->mirror.verdict) {
        S->mirror.verdict = pl->mirror_y.verdict;
        S->mirror.eta_m = pl->mirror_y.eta_m;
        S->mirror.xi_deg = pl->mirror_y.xi_deg;
    }
}

/* Sums of the segments' motion counts; the worst condition. */
static void merge_motion_settings(ident_motion_settings *m, const ident_motion_settings *s)
{
    for (int c = 0; c < 3; c++)
        m->n_segments[c] += s->n_segments[c];
    m->n_bridged_runs += s->n_bridged_runs;
    m->n_bridged_samples += s->n_bridged_samples;
    if (s->condition_worst > m->condition_worst)
        m->condition_worst = s->condition_worst;
    if (s->n_patterns > m->n_patterns)
        m->n_patterns = s->n_patterns;
}

/* A hook run on every analysed segment (while its motion exists), with the
 * core's samples [i0, i1) of seg->motion. */
typedef shimmy_status (*seg_hook)(void *ctx, const ident_analysis *seg, size_t i0,
                                  size_t i1, size_t k, char *err, size_t errlen);

/* Keeps what segment k's analysis gives for its core. */
static shimmy_status take_segment(seg_state *S, const ident_analysis *seg, size_t k,
                                  seg_hook hook, void *ctx, char *err, size_t errlen)
{
    const ident_char_result *r = &seg->result;
    const ident_motion *m = &seg->motion;
    ident_analysis *out = S->out;
    shimmy_status st;
    if (m->n == 0 || r->n_windows == 0)
        return SHIMMY_OK;
    if (!S->have_grid) {
        S->have_grid = 1;
        S->g_t0 = m->t_s[0];
        S->rate = m->rate_hz;
        S->wn = r->window_n;
        S->hn = r->hop_n;
        double t_end = isfinite(S->pl->hi) ? S->pl->hi : m->t_s[m->n - 1];
        double n_total = floor((t_end - S->g_t0) * S->rate + 1e-6) + 1;
        S->K_end = n_total >= (double)S->wn
                       ? (long)floor((n_total - (double)S->wn) / (double)S->hn) + 1
                       : 0;
        S->next_K = K_at(S, S->pl->lo - 0.5 / S->rate);
        /* the settings of the first segment analysed */
        out->params = seg->params;
        out->result.f_dom_hz = r->f_dom_hz;
        out->result.window_s = r->window_s;
        out->result.hop_s = r->hop_s;
        out->result.window_n = r->window_n;
        out->result.hop_n = r->hop_n;
        out->result.n_wheels = r->n_wheels;
        out->motion.settings = m->settings;
        out->motion.rate_hz = m->rate_hz;
        snprintf(out->a_source, sizeof out->a_source, "%s", seg->a_source);
        for (size_t i = 0; i < S->n_pending; i++)
            if ((st = placeholders(S, S->pending[i], err, errlen)) != SHIMMY_OK)
                return st;
        S->n_pending = 0;
    } else {
        merge_motion_settings(&out->motion.settings, &m->settings);
        if (fabs(m->rate_hz - S->rate) > 1e-9 * S->rate || r->window_n != S->wn ||
            r->hop_n != S->hn)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "segment %zu: its motion rate (%g Hz) or windows (%zu, hop %zu "
                               "samples) differ from the first segment's (%g Hz, %zu, %zu)",
                               k + 1, m->rate_hz, r->window_n, r->hop_n, S->rate, S->wn,
                               S->hn);
    }
    double off = (m->t_s[0] - S->g_t0) * S->rate;
    long ioff = lround(off);
    double grid = off / (double)S->hn;
    if (fabs(off - (double)ioff) > 1e-3 || fabs(grid - round(grid)) > 1e-6)
        S->info->n_misaligned++;
    double c0, c1;
    core_of(S->pl, k, &c0, &c1);
    long K1 = K_at(S, c1);
    if (K1 > S->K_end)
        K1 = S->K_end;
    /* reason codes of the motion, for the peaks */
    unsigned char *reason = malloc(m->n);
    if (reason == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    ident_char_input in;
    ident_motion_char_input(m, reason, &in);
    st = grow(S, r->n_windows, err, errlen);
    for (size_t q = 0; q < r->n_windows && st == SHIMMY_OK; q++) {
        const ident_char_window *w = &r->windows[q];
        long K = lround(((double)ioff + (double)w->i0) / (double)S->hn);
        if (K < S->next_K || K >= K1)
            continue;
        /* a window of a grid row the segment skipped (never, on one grid) */
        if (K > S->next_K && (st = placeholder_rows(S, S->next_K, K, err, errlen)) != SHIMMY_OK)
            break;
        ident_char_window *d = &S->w[S->nw];
        *d = *w;
        d->event = -1;
        d->i0 = (size_t)(ioff + (long)w->i0 >= 0 ? ioff + (long)w->i0 : 0);
        S->pk[S->nw] = window_peak(&in, w->i0, w->n);
        S->nw++;
        S->next_K = K + 1;
    }
    /* the hook on the core's samples */
    if (st == SHIMMY_OK && hook != NULL) {
        size_t i0 = c0 > m->t_s[0] ? (size_t)ceil((c0 - m->t_s[0]) * m->rate_hz - 1e-6) : 0;
        size_t i1 = isinf(c1) ? m->n : (size_t)ceil((c1 - m->t_s[0]) * m->rate_hz - 1e-6);
        if (i1 > m->n)
            i1 = m->n;
        if (i0 < i1)
            st = hook(ctx, seg, i0, i1, k, err, errlen);
    }
    free(reason);
    if (st != SHIMMY_OK)
        return st;
    /* plausibility, notes, the recording's events, a */
    merge_plaus(S, &seg->plaus, k);
    for (size_t i = 0; i < seg->n_notes; i++)
        add_analysis_note(out, seg->notes[i]);
    for (size_t i = 0; i < m->n_notes; i++)
        if ((st = add_motion_note(&out->motion, m->notes[i], err, errlen)) != SHIMMY_OK)
            return st;
    size_t keep = 0;
    for (size_t i = 0; i < seg->n_marks; i++)
        keep += seg->marks[i].t_s >= c0 && seg->marks[i].t_s < c1;
    if (keep > 0) {
        ident_mark *nm = realloc(out->marks, (out->n_marks + keep) * sizeof *nm);
        if (nm == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        out->marks = nm;
        for (size_t i = 0; i < seg->n_marks; i++)
            if (seg->marks[i].t_s >= c0 && seg->marks[i].t_s < c1)
                out->marks[out->n_marks++] = seg->marks[i];
    }
    if (strncmp(seg->a_source, "strut load", 10) == 0) {
        double *na = realloc(S->a_med, (S->n_a + 1) * sizeof *na);
        if (na == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        S->a_med = na;
        S->a_med[S->n_a++] = seg->params.tyre.a;
    }
    S->n_analysed++;
    return SHIMMY_OK;
}

/* ------------------------------------------------------------- finalise -- */

static void plaus_add(ident_plaus *pl, const char *check, const char *channel,
                      const char *fmt, ...) SHIMMY_PRINTF(4, 5);
static void plaus_add(ident_plaus *pl, const char *check, const char *channel,
                      const char *fmt, ...)
{
    if (pl->n >= IDENT_PLAUS_MAX)
        return;
    ident_plaus_item *it = &pl->items[pl->n++];
    it->level = IDENT_PLAUS_NOTE;
    snprintf(it->check, sizeof it->check, "%s", check);
    snprintf(it->channel, sizeof it->channel, "%s", channel);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(it->text, sizeof it->text, fmt, ap);
    va_end(ap);
}

/* The axis sentences of ident_plaus_axis_run for the record's verdict. */
static void axis_sentences(seg_state *S)
{
    ident_plaus *pl = &S->out->plaus;
    ident_verdict v = S->out->result.verdict;
    pl->n_axis = S->n_axis;
    size_t changed = 0;
    for (size_t i = 0; i < S->n_axis; i++) {
        ident_plaus_axis *ax = &pl->axis[i];
        *ax = S->axis[i];
        ax->changed = ax->ok && ax->verdict != v;
        if (!ax->changed)
            continue;
        ident_plaus_changed_item(pl, ax, ax->channel, v);
        changed++;
    }
    pl->mirror_y = S->mirror;
    ident_plaus_axis *mx = &pl->mirror_y;
    mx->changed = mx->ok && mx->verdict != v;
    if (mx->changed)
        ident_plaus_changed_item(pl, mx, NULL, v);
    if (changed == 0 && S->n_axis > 0)
        plaus_add(pl, "axis", "",
                  "the verdict (%s) does not depend on the sign of any single sensor's axis "
                  "(%zu re-runs, each with one axis reversed; each re-run's verdict over "
                  "the %zu segments is the first of shimmy > other > forced > damped > "
                  "none among them)",
                  ident_verdict_name(v), S->n_axis, S->n_analysed);
}

static int cmp_double(const void *x, const void *y)
{
    double u = *(const double *)x, v = *(const double *)y;
    return (u > v) - (u < v);
}

/* The recording's result from the merged windows (steps 4-7 of
 * identify/characteristics.h, as ident_char_analyse ends). */
static shimmy_status finalise(seg_state *S, const ingest_gear *gear, char *err,
                              size_t errlen)
{
    ident_analysis *out = S->out;
    ident_char_result *r = &out->result;
    const ident_char_params *p = &out->params;
    r->windows = S->w;
    r->n_windows = S->nw;
    S->w = NULL;
    S->nw = S->cap = 0;
    char_tally_windows(r, p);
    shimmy_status st = char_find_events(r, p, err, errlen);
    if (st == SHIMMY_OK)
        st = char_judge(r, p, r->n_wheels > 0, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    /* peaks and the decay rule (event_peaks of char_analyse.c) */
    for (size_t e = 0; e < r->n_events; e++) {
        ident_char_event *ev = &r->events[e];
        ev->peak_psi_rad = ev->t_peak_psi_s = ev->peak_y_c_m = ev->t_peak_y_c_s = NAN;
        for (size_t q = ev->first; q <= ev->last; q++) {
            const win_peak *pk = &S->pk[q];
            if (isfinite(pk->psi) && !(pk->psi <= ev->peak_psi_rad)) {
                ev->peak_psi_rad = pk->psi;
                ev->t_peak_psi_s = pk->t_psi;
            }
            if (isfinite(pk->y) && !(pk->y <= ev->peak_y_c_m)) {
                ev->peak_y_c_m = pk->y;
                ev->t_peak_y_c_s = pk->t_y;
            }
        }
        if (e > 0)
            char_mark_decay(r, p, e);
    }
    /* plausibility: where a finding came from */
    ident_plaus *pl = &out->plaus;
    for (size_t j = 0; j < pl->n && S->pl->n > 1; j++) {
        if (strcmp(pl->items[j].check, "position") == 0)
            continue; /* the gear file's: the same in every segment */
        if (pl->items[j].level == IDENT_PLAUS_NOTE && S->plaus_count[j] == S->n_analysed)
            continue; /* a note every segment has */
        double c0, c1;
        core_of(S->pl, S->plaus_seg[j], &c0, &c1);
        size_t len = strlen(pl->items[j].text);
        snprintf(pl->items[j].text + len, sizeof pl->items[j].text - len,
                 " (segment %zu of %zu, from %.1f s; in %zu of %zu segments)",
                 S->plaus_seg[j] + 1, S->pl->n, c0, S->plaus_count[j], S->n_analysed);
    }
    if (S->p->checks &&
        ident_plaus_roll_bound(out, gear, &S->p->plaus, pl) != SHIMMY_OK)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (S->p->checks && S->p->plaus.axis_sensitivity)
        axis_sentences(S);
    /* strut-load a: the median of the segments' medians */
    if (S->n_a > 0) {
        qsort(S->a_med, S->n_a, sizeof *S->a_med, cmp_double);
        out->params.tyre.a = S->n_a % 2 ? S->a_med[S->n_a / 2]
                                        : 0.5 * (S->a_med[S->n_a / 2 - 1] +
                                                 S->a_med[S->n_a / 2]);
    }
    char note[IDENT_MOTION_TEXT];
    snprintf(note, sizeof note,
             "processed in %zu segments of %g s (pad %.2f s at each side; %zu boundaries "
             "moved to a quiet second; dominant frequency %.3f Hz %s)%s",
             S->pl->n, S->pl->S, S->pl->pad, S->info->n_moved, r->f_dom_hz,
             S->info->f_dom_pass ? "from a first pass over the segments" : "as given",
             S->info->n_failed ? "; segments without a valid motion have their windows "
                                 "marked unusable"
                               : "");
    add_analysis_note(out, note);
    if (S->info->n_misaligned > 0) {
        snprintf(note, sizeof note,
                 "the motion of %zu segment(s) did not start on the window grid (channels "
                 "starting at different times): their windows are on a grid shifted by a "
                 "fraction of a hop", S->info->n_misaligned);
        add_analysis_note(out, note);
    }
    return SHIMMY_OK;
}

/* ------------------------------------------------------------------ run -- */

/* The analysis of one segment (pass 2): loads [a, b] and runs
 * ident_analysis_run. Returns the status; a data fault is kept as the
 * first error and reported as SHIMMY_ERR_NOT_FOUND (go on). */
static shimmy_status one_segment(seg_state *S, const char *input, const char *gear_path,
                                 double a, double b, const ident_analysis_params *sp,
                                 ident_analysis *seg, size_t k, seg_hook hook, void *ctx,
                                 char *err, size_t errlen)
{
    ingest_gear g;
    ingest_recording rec;
    ingest_gear_init(&g);
    ingest_recording_init(&rec);
    char e2[SHIMMY_ERRLEN];
    shimmy_status st = ingest_load_range(input, gear_path, a, b, &g, &rec, e2, sizeof e2);
    if (st == SHIMMY_OK)
        st = ident_analysis_run(&rec, &g, sp, seg, e2, sizeof e2);
    ingest_recording_release(&rec); /* the motion is all the merge needs */
    if (st == SHIMMY_OK)
        st = take_segment(S, seg, k, hook, ctx, err, errlen);
    else if (st == SHIMMY_ERR_NOMEM)
        shimmy_errf(err, errlen, st, "%s", e2);
    else {
        if (S->first_st == SHIMMY_OK) {
            S->first_st = st;
            snprintf(S->first_err, sizeof S->first_err, "%s", e2);
        }
        S->info->n_failed++;
        st = SHIMMY_ERR_NOT_FOUND;
    }
    ident_analysis_release(seg);
    ingest_gear_release(&g);
    return st;
}

/* The yaw's mean square per second of the record (pass 1), for placing
 * the boundaries where no oscillation is: usable samples only (a second
 * without any counts as quiet: nothing there to split). */
#define QUIET_BIN_S 1.0
typedef struct quiet_bins {
    size_t n;
    double *ss; /* sum of psi^2 per bin */
    size_t *count;
} quiet_bins;

static void quiet_add(quiet_bins *Q, const seg_plan *pl, const ident_char_input *in,
                      size_t i0, size_t i1)
{
    for (size_t i = i0; i < i1 && i < in->n; i++) {
        if (!usable_at(in, i))
            continue;
        double t = in->t0_s + (double)i / in->rate_hz;
        double j = floor((t - pl->lo) / QUIET_BIN_S);
        if (j < 0 || j >= (double)Q->n)
            continue;
        Q->ss[(size_t)j] += in->psi[i] * in->psi[i];
        Q->count[(size_t)j]++;
    }
}

static double quiet_rms(const quiet_bins *Q, size_t j)
{
    return Q->count[j] ? sqrt(Q->ss[j] / (double)Q->count[j]) : 0.0;
}

/*
 * Moves each boundary whose second is not quiet (yaw RMS at or above
 * thr_rad, where a window could hold an oscillation of the presence
 * amplitude) to the quietest second within S/4 of it (ties: the nearest),
 * inside the span; so the cores are 0.5 to 1.5 S long and an event is cut
 * only when it is longer than S/2. Returns the number moved.
 */
static size_t quiet_boundaries(seg_plan *pl, const quiet_bins *Q, double thr_rad)
{
    size_t moved = 0;
    for (size_t k = 1; k < pl->n; k++) {
        double B = pl->lo + (double)k * pl->S;
        size_t jB = (size_t)floor((B - pl->lo) / QUIET_BIN_S);
        if (jB >= Q->n || quiet_rms(Q, jB) < thr_rad)
            continue;
        double lo = fmax(B - pl->S / 4, pl->b[k - 1] + pl->S / 4);
        double hi = fmin(B + pl->S / 4, pl->hi - QUIET_BIN_S);
        long j0 = (long)ceil((lo - pl->lo) / QUIET_BIN_S);
        long j1 = (long)floor((hi - pl->lo) / QUIET_BIN_S);
        long best = -1;
        for (long j = j0; j <= j1; j++) {
            if (j < 0 || (size_t)j >= Q->n)
                continue;
            double r = quiet_rms(Q, (size_t)j);
            if (best < 0 || r < quiet_rms(Q, (size_t)best) ||
                (r == quiet_rms(Q, (size_t)best) &&
                 fabs((double)j - (double)jB) < fabs((double)best - (double)jB)))
                best = j;
        }
        if (best < 0 || !(quiet_rms(Q, (size_t)best) < quiet_rms(Q, jB)))
            continue;
        pl->b[k] = pl->lo + ((double)best + 0.5) * QUIET_BIN_S;
        moved++;
    }
    return moved;
}

/* Pass 1: the dominant frequency over the segments' cores, and the quiet
 * seconds (Q, NULL: not wanted). */
static shimmy_status pass_fdom(const seg_plan *pl, const char *input, const char *gear_path,
                               const ident_analysis_params *p, double *f_dom, quiet_bins *Q,
                               char *err, size_t errlen)
{
    fdom_acc A;
    memset(&A, 0, sizeof A);
    shimmy_status st = SHIMMY_OK;
    int have_grid = 0;
    double g_t0 = 0, rate = 0;
    for (size_t k = 0; k < pl->n && st == SHIMMY_OK; k++) {
        progress("dominant frequency", k, pl->n);
        double a, b, c0, c1;
        load_of(pl, k, NAN, &a, &b);
        core_of(pl, k, &c0, &c1);
        ingest_gear g;
        ingest_recording rec;
        ident_motion m;
        ingest_gear_init(&g);
        ingest_recording_init(&rec);
        ident_motion_init(&m);
        char e2[SHIMMY_ERRLEN];
        shimmy_status s1 = ingest_load_range(input, gear_path, a, b, &g, &rec, e2, sizeof e2);
        if (s1 == SHIMMY_OK)
            s1 = ident_motion_compute(&rec, &g, &p->motion, &m, e2, sizeof e2);
        ingest_recording_release(&rec);
        ingest_gear_release(&g);
        if (s1 == SHIMMY_ERR_NOMEM)
            st = shimmy_errf(err, errlen, s1, "%s", e2);
        if (s1 == SHIMMY_OK && m.n > 0) {
            if (!have_grid) {
                have_grid = 1;
                g_t0 = m.t_s[0];
                rate = m.rate_hz;
                A.nseg = (size_t)llround(p->chr.welch_segment_s * rate);
                A.step = A.nseg - A.nseg / 2; /* DSP_NOVERLAP_DEFAULT: nseg / 2 */
                A.nf = A.nseg / 2 + 1;
                A.psd[0] = calloc(A.nf, sizeof(double));
                A.psd[1] = calloc(A.nf, sizeof(double));
                A.tmp = calloc(A.nf, sizeof(double));
                if (A.psd[0] == NULL || A.psd[1] == NULL || A.tmp == NULL)
                    st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            }
            unsigned char *reason = malloc(m.n);
            if (st == SHIMMY_OK && reason == NULL)
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            if (st == SHIMMY_OK && A.nseg >= 8) {
                ident_char_input in;
                ident_motion_char_input(&m, reason, &in);
                long g0 = lround((m.t_s[0] - g_t0) * rate);
                size_t i0 = c0 > m.t_s[0] ? (size_t)ceil((c0 - m.t_s[0]) * rate - 1e-6) : 0;
                size_t i1 = isinf(c1) ? m.n : (size_t)ceil((c1 - m.t_s[0]) * rate - 1e-6);
                st = fdom_add(&A, &in, g0, i0, i1, err, errlen);
                if (Q != NULL)
                    quiet_add(Q, pl, &in, i0, i1);
            }
            free(reason);
        }
        ident_motion_release(&m);
    }
    progress("dominant frequency", pl->n, pl->n);
    shimmy_progress_done("identify: dominant frequency");
    if (st == SHIMMY_OK)
        *f_dom = have_grid && A.nseg >= 8 ? fdom_peak(&A, &p->chr, rate)
                                           : sqrt(p->chr.fit.band_lo_hz *
                                                  p->chr.fit.band_hi_hz);
    fdom_release(&A);
    return st;
}

/* Whole or in segments (sp, span): fills pl; 0 = whole. */
static int plan(const char *input, const char *gear_path, double from_s, double to_s,
                const ident_analysis_params *p, const ident_segment_params *sp,
                seg_plan *pl, shimmy_status *st, char *err, size_t errlen)
{
    memset(pl, 0, sizeof *pl);
    *st = SHIMMY_OK;
    double S = sp->segment_s;
    if (S == 0 || ident_motion_file_detect(input))
        return 0;
    if (isnan(S)) {
        struct stat sb;
        if (stat(input, &sb) == 0 && (long long)sb.st_size < IDENT_SEGMENT_AUTO_MIN_BYTES)
            return 0;
        S = IDENT_SEGMENT_DEFAULT_S;
    }
    ingest_span span;
    *st = ingest_probe_span(input, gear_path, &span, err, errlen);
    if (*st != SHIMMY_OK || !(span.rate_hz > 0) || !(span.t_last_s > span.t_first_s)) {
        /* an error is the whole analysis' to report, with its message */
        *st = SHIMMY_OK;
        return 0;
    }
    pl->from = from_s;
    pl->to = to_s;
    pl->lo = isnan(from_s) ? span.t_first_s : fmax(from_s, span.t_first_s);
    pl->hi = isnan(to_s) ? span.t_last_s : fmin(to_s, span.t_last_s);
    double len = pl->hi - pl->lo;
    if (!(len > 0))
        return 0;
    if (isnan(sp->segment_s) && len < 2 * S)
        return 0;
    pl->S = S;
    pl->pad = ident_segment_pad_s(p, span.rate_hz);
    pl->n = (size_t)ceil(len / S - 1e-9);
    if (pl->n < 1)
        pl->n = 1;
    if (pl->n < 2)
        return 0;
    pl->b = malloc((pl->n + 1) * sizeof *pl->b);
    if (pl->b == NULL) {
        *st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        return 0;
    }
    for (size_t k = 0; k < pl->n; k++)
        pl->b[k] = pl->lo + (double)k * S;
    pl->b[pl->n] = INFINITY;
    return 1;
}

static shimmy_status run_segmented(const char *input, const char *gear_path, double from_s,
                                   double to_s, const ident_analysis_params *p,
                                   const ident_segment_params *sp, ingest_gear *gear,
                                   ingest_recording *rec, ident_analysis *out,
                                   ident_segment_info *info, seg_hook hook, void *ctx,
                                   int *whole, char *err, size_t errlen)
{
    ident_analysis_params defaults;
    if (p == NULL) {
        ident_analysis_params_init(&defaults);
        p = &defaults;
    }
    ident_segment_params sdef;
    if (sp == NULL) {
        ident_segment_params_init(&sdef);
        sp = &sdef;
    }
    ident_segment_info idef;
    if (info == NULL)
        info = &idef;
    ident_segment_info_init(info);
    *whole = 0;
    shimmy_status st = segment_params_check(sp, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    seg_plan pl;
    if (!plan(input, gear_path, from_s, to_s, p, sp, &pl, &st, err, errlen)) {
        if (st != SHIMMY_OK)
            return st;
        *whole = 1;
        return ident_analysis_run_file_range(input, gear_path, from_s, to_s, p, gear, rec,
                                             out, err, errlen);
    }
    info->segmented = 1;
    info->segment_s = pl.S;
    info->pad_s = pl.pad;
    info->n_segments = pl.n;
    info->span_s[0] = pl.lo;
    info->span_s[1] = pl.hi;
    if ((st = ingest_gear_read(gear_path, gear, err, errlen)) != SHIMMY_OK) {
        free(pl.b);
        return st;
    }
    shimmy_progress_only("identify: "); /* the segments, not each one's stages */
    ident_analysis_params sp2 = *p;
    double f_dom = p->chr.f_dom_hz;
    if (!(f_dom > 0)) {
        quiet_bins Q = {0, NULL, NULL};
        if (sp->quiet_boundaries) {
            Q.n = (size_t)ceil((pl.hi - pl.lo) / QUIET_BIN_S) + 1;
            Q.ss = calloc(Q.n, sizeof *Q.ss);
            Q.count = calloc(Q.n, sizeof *Q.count);
            if (Q.ss == NULL || Q.count == NULL)
                st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        }
        if (st == SHIMMY_OK)
            st = pass_fdom(&pl, input, gear_path, p, &f_dom, sp->quiet_boundaries ? &Q : NULL,
                           err, errlen);
        if (st == SHIMMY_OK && sp->quiet_boundaries) {
            double K = p->chr.gate_factor > 0 ? p->chr.gate_factor : 4.0;
            info->n_moved = quiet_boundaries(&pl, &Q, p->chr.min_amp_psi_rad / (M_SQRT2 * K));
        }
        free(Q.ss);
        free(Q.count);
        if (st != SHIMMY_OK) {
            shimmy_progress_only(NULL);
            free(pl.b);
            return st;
        }
        info->f_dom_pass = 1;
    }
    sp2.chr.f_dom_hz = f_dom;
    info->f_dom_hz = f_dom;

    ident_analysis_release(out);
    seg_state S;
    memset(&S, 0, sizeof S);
    S.pl = &pl;
    S.p = p;
    S.out = out;
    S.info = info;
    S.pending = calloc(pl.n, sizeof *S.pending);
    ident_analysis *seg = malloc(sizeof *seg);
    if (S.pending == NULL || seg == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    else
        ident_analysis_init(seg);
    for (size_t k = 0; k < pl.n && st == SHIMMY_OK; k++) {
        progress("segments", k, pl.n);
        double a, b, start = NAN, c0, c1;
        core_of(&pl, k, &c0, &c1);
        if (S.have_grid && k > 0) {
            /* the load starts on the window grid */
            double m = floor((c0 - pl.pad - S.g_t0) * S.rate / (double)S.hn);
            start = S.g_t0 + m * (double)S.hn / S.rate - 0.25 / S.rate;
        }
        load_of(&pl, k, start, &a, &b);
        st = one_segment(&S, input, gear_path, a, b, &sp2, seg, k, hook, ctx, err, errlen);
        if (st == SHIMMY_ERR_NOT_FOUND) {
            st = SHIMMY_OK;
            if (S.have_grid)
                st = placeholders(&S, k, err, errlen);
            else
                S.pending[S.n_pending++] = k;
        }
    }
    if (st == SHIMMY_OK) {
        progress("segments", pl.n, pl.n);
        shimmy_progress_done("identify: segments");
    }
    shimmy_progress_only(NULL);
    if (st == SHIMMY_OK && S.n_analysed == 0)
        st = shimmy_errf(err, errlen, S.first_st ? S.first_st : SHIMMY_ERR_INVALID, "%s",
                         S.first_err);
    if (st == SHIMMY_OK)
        st = finalise(&S, gear, err, errlen);
    free(seg);
    free(S.w);
    free(S.pk);
    free(S.pending);
    free(S.a_med);
    free(pl.b);
    if (st != SHIMMY_OK)
        ident_analysis_release(out);
    return st;
}

shimmy_status ident_analysis_run_segmented(const char *input, const char *gear_path,
                                           double from_s, double to_s,
                                           const ident_analysis_params *p,
                                           const ident_segment_params *sp, ingest_gear *gear,
                                           ingest_recording *rec, ident_analysis *out,
                                           ident_segment_info *info, char *err,
                                           size_t errlen)
{
    int whole;
    return run_segmented(input, gear_path, from_s, to_s, p, sp, gear, rec, out, info, NULL,
                         NULL, &whole, err, errlen);
}

/* ----------------------------------------------------------------- JSON -- */

int ident_segment_settings_json(json_t *summary, const ident_segment_info *info)
{
    json_t *settings = json_object_get(summary, "settings");
    if (settings == NULL)
        return -1;
    json_t *o = json_object();
    if (o == NULL)
        return -1;
    int bad = json_object_set_new(o, "segmented", json_boolean(info->segmented));
    bad |= json_object_set_new(o, "segment_s",
                               info->segmented ? json_real(info->segment_s) : json_null());
    bad |= json_object_set_new(o, "pad_s", info->segmented ? json_real(info->pad_s)
                                                           : json_null());
    bad |= json_object_set_new(o, "n_segments",
                               json_integer((json_int_t)(info->segmented ? info->n_segments
                                                                         : 1)));
    bad |= json_object_set_new(o, "n_failed", json_integer((json_int_t)info->n_failed));
    bad |= json_object_set_new(o, "n_boundaries_moved",
                               json_integer((json_int_t)info->n_moved));
    bad |= json_object_set_new(o, "f_dom_from",
                               json_string(!info->segmented ? "record"
                                           : info->f_dom_pass ? "first_pass"
                                                              : "given"));
    bad |= json_object_set_new(settings, "segments", o);
    return bad ? -1 : 0;
}

/* -------------------------------------------------------- investigation -- */

typedef struct landing_ctx {
    const ident_landing_params *lp;
    double rolling_radius_m;
    ident_landing *L;
    int first;
} landing_ctx;

/* The landing of a segment's core, merged into ctx->L. */
static shimmy_status landing_hook(void *vctx, const ident_analysis *seg, size_t i0, size_t i1,
                                  size_t k, char *err, size_t errlen)
{
    landing_ctx *c = vctx;
    const ident_motion *m = &seg->motion;
    if (i1 - i0 < 2)
        return SHIMMY_OK;
    const double *w[IDENT_MOTION_MAX_WHEELS] = {NULL};
    size_t nw = m->n_wheels < IDENT_MOTION_MAX_WHEELS ? m->n_wheels : IDENT_MOTION_MAX_WHEELS;
    for (size_t q = 0; q < nw; q++)
        w[q] = m->wheel_hz[q] + i0;
    ident_landing Lk;
    shimmy_status st = ident_landing_events(m->t_s + i0, i1 - i0,
                                            m->strut_m ? m->strut_m + i0 : NULL,
                                            m->v_mps + i0, w, nw, c->rolling_radius_m, c->lp,
                                            &Lk, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    ident_landing *L = c->L;
    if (c->first) {
        *L = Lk;
        c->first = 0;
        return SHIMMY_OK;
    }
    (void)k;
    if (!L->on_ground_at_start && !isfinite(L->t_touchdown_s) && isfinite(Lk.t_touchdown_s)) {
        L->t_touchdown_s = Lk.t_touchdown_s;
        L->touchdown_by = Lk.touchdown_by;
    }
    for (size_t q = 0; q < Lk.n_contacts; q++) {
        int goes_on = q == 0 && isnan(Lk.t_contact_s[0]) && L->n_contacts > 0 &&
                      isnan(L->t_liftoff_s[L->n_contacts - 1]);
        if (goes_on) {
            L->t_liftoff_s[L->n_contacts - 1] = Lk.t_liftoff_s[0];
            continue;
        }
        if (L->n_contacts >= IDENT_LANDING_MAX_CONTACTS)
            break;
        L->t_contact_s[L->n_contacts] = isnan(Lk.t_contact_s[q]) ? m->t_s[i0]
                                                                  : Lk.t_contact_s[q];
        L->t_liftoff_s[L->n_contacts] = Lk.t_liftoff_s[q];
        L->n_contacts++;
    }
    if (Lk.n_wheels > L->n_wheels)
        L->n_wheels = Lk.n_wheels;
    for (size_t q = 0; q < Lk.n_wheels; q++)
        if (isnan(L->t_spinup_s[q]) && isfinite(Lk.t_spinup_s[q]))
            L->t_spinup_s[q] = Lk.t_spinup_s[q];
    return SHIMMY_OK;
}

shimmy_status ident_investigate_segmented(const char *rec_path, const char *gear_path,
                                          const ident_analysis_params *p,
                                          const ident_segment_params *sp,
                                          ident_investigation *out, ident_segment_info *info,
                                          char *err, size_t errlen)
{
    ident_investigation_release(out);
    shimmy_result_date(out->date, sizeof out->date);
    out->recording_path = shimmy_strdup(rec_path);
    out->gear_path = shimmy_strdup(gear_path);
    if (out->recording_path == NULL || out->gear_path == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", rec_path);
    /* the rolling radius is the gear file's: read it for the hook */
    ingest_gear g;
    ingest_gear_init(&g);
    shimmy_status st = ingest_gear_read(gear_path, &g, err, errlen);
    double R = g.rolling_radius_m;
    ingest_gear_release(&g);
    if (st != SHIMMY_OK)
        return st;
    landing_ctx c = {&out->landing_params, R, &out->landing, 1};
    memset(&out->landing, 0, sizeof out->landing);
    out->landing.t_touchdown_s = NAN;
    out->landing.touchdown_by = "";
    for (size_t k = 0; k < IDENT_LANDING_MAX_CONTACTS; k++)
        out->landing.t_contact_s[k] = out->landing.t_liftoff_s[k] = NAN;
    for (size_t k = 0; k < IDENT_MOTION_MAX_WHEELS; k++)
        out->landing.t_spinup_s[k] = NAN;
    int whole = 0;
    st = run_segmented(rec_path, gear_path, NAN, NAN, p, sp, &out->gear, &out->rec, &out->an,
                       info, landing_hook, &c, &whole, err, errlen);
    if (st == SHIMMY_OK && whole) {
        st = ingest_survey(&out->rec, NULL, NULL, &out->survey, err, errlen);
        if (st == SHIMMY_OK)
            st = ident_landing_from_motion(&out->an.motion, out->gear.rolling_radius_m,
                                           &out->landing_params, &out->landing, err, errlen);
    }
    return st;
}
