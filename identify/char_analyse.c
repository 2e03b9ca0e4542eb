/*
 * char_analyse.c - the characteristics stage (identify/characteristics.h): the dominant frequency, the windows, one joint fit per
 * window and the derived quantities of DESIGN.md section 7; then events and
 * verdict (char_events.c, char_verdict.c).
 */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/numeric.h"
#include "dsp/dsp.h"
#include "identify/char_internal.h"

void ident_char_result_init(ident_char_result *r)
{
    memset(r, 0, sizeof *r);
    r->f_dom_hz = r->window_s = r->hop_s = NAN;
    r->max_amp_psi_quiet_rad = NAN;
    r->gate_rms_psi_rad = r->max_amp_psi_gated_rad = NAN;
}

void ident_char_result_release(ident_char_result *r)
{
    free(r->windows);
    free(r->events);
    ident_char_result_init(r);
}

void char_reason_add(char (*reasons)[IDENT_CHAR_REASON_LEN], size_t *n, const char *fmt,
                     ...)
{
    if (*n >= IDENT_CHAR_MAX_REASONS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(reasons[*n], IDENT_CHAR_REASON_LEN, fmt, ap);
    va_end(ap);
    (*n)++;
}

double char_median(double *x, size_t n)
{
    return shimmy_median(x, n);
}

static int usable_sample(const ident_char_input *in, size_t i)
{
    return (in->reason == NULL || in->reason[i] == 0) && isfinite(in->y_c[i]) &&
           isfinite(in->psi[i]);
}

/*
 * Dominant frequency: the peak in the band of the Welch spectrum of psi plus
 * y_c, each normalised by its RMS over the usable samples (unusable samples
 * set to zero), parabolic interpolation of the log power. The geometric
 * middle of the band when nothing is usable.
 */
static shimmy_status dominant_frequency(const ident_char_input *in,
                                        const ident_char_params *p, double *f_dom,
                                        char *err, size_t errlen)
{
    const double lo = p->fit.band_lo_hz, hi = p->fit.band_hi_hz;
    *f_dom = sqrt(lo * hi);
    size_t n = in->n, nseg = (size_t)llround(p->welch_segment_s * in->rate_hz);
    if (nseg > n)
        nseg = n;
    if (nseg < 8)
        return SHIMMY_OK;
    double *x = malloc(n * sizeof *x), *psd = NULL, *sum = NULL;
    dsp_welch *w = NULL;
    shimmy_status st = dsp_welch_create(n, nseg, DSP_NOVERLAP_DEFAULT, in->rate_hz, NULL,
                                        &w, err, errlen);
    if (st == SHIMMY_OK && x != NULL) {
        size_t nf = dsp_welch_nfreq(w);
        psd = malloc(nf * sizeof *psd);
        sum = calloc(nf, sizeof *sum);
        if (psd != NULL && sum != NULL) {
            size_t used = 0;
            for (int k = 0; k < 2; k++) {
                const double *s = k ? in->y_c : in->psi;
                double mean = 0, ss = 0;
                used = 0;
                for (size_t i = 0; i < n; i++)
                    if (usable_sample(in, i)) {
                        mean += s[i];
                        used++;
                    }
                if (used == 0)
                    break;
                mean /= (double)used;
                for (size_t i = 0; i < n; i++) {
                    x[i] = usable_sample(in, i) ? s[i] - mean : 0.0;
                    ss += x[i] * x[i];
                }
                double rms = sqrt(ss / (double)used);
                if (!(rms > 0))
                    continue;
                for (size_t i = 0; i < n; i++)
                    x[i] /= rms;
                dsp_welch_execute(w, x, psd);
                for (size_t j = 0; j < nf; j++)
                    sum[j] += psd[j];
            }
            double df = in->rate_hz / (double)nseg;
            size_t jlo = (size_t)ceil(lo / df), jhi = (size_t)floor(hi / df);
            if (jlo < 1)
                jlo = 1;
            if (jhi + 1 >= nf)
                jhi = nf - 2;
            if (used > 0 && jlo <= jhi) {
                size_t best = jlo;
                for (size_t j = jlo; j <= jhi; j++)
                    if (sum[j] > sum[best])
                        best = j;
                double delta = 0;
                if (sum[best - 1] > 0 && sum[best] > 0 && sum[best + 1] > 0) {
                    double lm = log(sum[best - 1]), l0 = log(sum[best]),
                           lp = log(sum[best + 1]);
                    double den = lm - 2 * l0 + lp;
                    if (den < 0)
                        delta = fmax(-0.5, fmin(0.5, 0.5 * (lm - lp) / den));
                }
                if (sum[best] > 0)
                    *f_dom = fmin(hi, fmax(lo, ((double)best + delta) * df));
            }
        } else {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        }
    } else if (st == SHIMMY_OK) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    free(x);
    free(psd);
    free(sum);
    dsp_welch_destroy(w);
    return st;
}

static void window_nan(ident_char_window *w)
{
    double *d[] = {&w->f_hz, &w->v_mps, &w->lambda_m, &w->lambda_over_a, &w->amp_y_m,
                   &w->amp_psi_rad, &w->eta_m, &w->eta_over_a, &w->xi_deg,
                   &w->growth_per_s, &w->damping_ratio, &w->f_se_hz, &w->eta_se_m,
                   &w->xi_se_deg, &w->growth_se_per_s, &w->amp_psi_se_rad, &w->r2_y,
                   &w->r2_psi, &w->r2, &w->f0_hz};
    for (size_t i = 0; i < sizeof d / sizeof d[0]; i++)
        *d[i] = NAN;
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++)
        w->w_over_a[m] = NAN;
    for (int k = 0; k < IDENT_CHAR_MAX_WHEELS; k++)
        w->wheel_hz[k] = NAN;
    w->locked_harmonic = 0;
    w->locked_wheel = -1;
    w->event = -1;
    w->rms_psi_rad = NAN;
}

/* RMS of x[0 .. n) about its mean, as ident_dsfit_execute normalises
 * (NAN when a value is not finite). */
static double rms_about_mean(const double *x, size_t n)
{
    double mean = 0;
    for (size_t i = 0; i < n; i++)
        mean += x[i];
    mean /= (double)n;
    double ss = 0;
    for (size_t i = 0; i < n; i++) {
        double d = x[i] - mean;
        ss += d * d;
    }
    return isfinite(ss) ? sqrt(ss / (double)n) : NAN;
}

/* Step 1a: the window may hold an oscillation of the presence amplitude
 * (always, with the gate off). */
static int gate_open(ident_char_window *w, const ident_char_input *in,
                     const ident_char_params *p)
{
    w->rms_psi_rad = rms_about_mean(in->psi + w->i0, w->n);
    if (!(p->gate_factor > 0) || !(w->rms_psi_rad >= 0))
        return 1;
    if (M_SQRT2 * p->gate_factor * w->rms_psi_rad >= p->min_amp_psi_rad)
        return 1;
    w->gated = 1;
    return 0;
}

/* Mean of the finite values of x[i0 .. i0 + n); NAN when none. */
static double finite_mean(const double *x, size_t i0, size_t n, size_t *count)
{
    double s = 0;
    size_t c = 0;
    for (size_t i = i0; i < i0 + n; i++)
        if (isfinite(x[i])) {
            s += x[i];
            c++;
        }
    if (count)
        *count = c;
    return c ? s / (double)c : NAN;
}

/* A window the yaw alone can measure: its only reasons come from the
 * lateral motion (invalid, or the unreliable ends of its segments), and psi
 * is valid throughout. Such windows count for an event only between usable
 * ones (char_events.c), so the unreliable ends of a yaw segment never
 * extend an event. */
static int yaw_only_candidate(const ident_char_window *w, const ident_char_input *in)
{
    const unsigned lateral = IDENT_CHAR_LATERAL_INVALID | IDENT_CHAR_UNRELIABLE |
                             IDENT_CHAR_NONFINITE;
    if (w->reasons == 0 || (w->reasons & ~lateral) != 0)
        return 0;
    for (size_t i = w->i0; i < w->i0 + w->n; i++)
        if (!isfinite(in->psi[i]) ||
            (in->reason != NULL && (in->reason[i] & IDENT_CHAR_YAW_INVALID)))
            return 0;
    return 1;
}

/* The fit of psi alone (psi as both signals of the joint fit: the same f
 * and g as a single-signal fit): f, growth, yaw amplitude, lambda. */
static void fit_yaw_only(ident_char_window *w, const ident_char_input *in,
                         const ident_char_params *p, ident_dsfit *fit)
{
    ident_dsfit_result fr;
    ident_dsfit_execute(fit, in->psi + w->i0, in->psi + w->i0, &fr);
    w->f0_hz = fr.f0_hz;
    w->fit_ok = fr.ok;
    if (!fr.ok)
        return;
    w->yaw_only = 1;
    w->f_hz = fr.f_hz;
    w->growth_per_s = fr.g_per_s;
    w->damping_ratio = -fr.g_per_s / (2 * M_PI * fr.f_hz);
    w->amp_psi_rad = fr.amp[1];
    w->amp_psi_se_rad = fr.amp_se[1];
    w->f_se_hz = fr.f_se_hz;
    w->growth_se_per_s = fr.g_se_per_s;
    w->r2_psi = fr.r2[1];
    w->r2 = fr.r2[1];
    const double a = in->a_m != NULL ? w->a_m : p->tyre.a;
    w->lambda_m = w->v_mps / w->f_hz;
    w->lambda_over_a = w->lambda_m / a;
    w->present = w->amp_psi_rad >= p->min_amp_psi_rad && w->r2 >= p->min_r2;
}

static void fill_window(ident_char_window *w, const ident_char_input *in,
                        const ident_char_params *p, ident_dsfit *fit,
                        const model_tyre tyres[MODEL_TYRE_N_MODELS])
{
    const double a = in->a_m != NULL ? w->a_m : p->tyre.a; /* tyre load */
    size_t i0 = w->i0, n = w->n;
    w->t_start_s = in->t0_s + (double)i0 / in->rate_hz;
    w->t_end_s = in->t0_s + (double)(i0 + n - 1) / in->rate_hz;
    w->t_mid_s = 0.5 * (w->t_start_s + w->t_end_s);
    w->a_m = a;
    unsigned reasons = 0;
    int finite = 1;
    for (size_t i = i0; i < i0 + n; i++) {
        if (in->reason != NULL)
            reasons |= in->reason[i];
        if (!isfinite(in->y_c[i]) || !isfinite(in->psi[i]))
            finite = 0;
    }
    if (!finite)
        reasons |= IDENT_CHAR_NONFINITE;
    if (!(a > 0))
        reasons |= IDENT_CHAR_NO_A; /* tyre load: no a in the window */
    size_t nv = 0;
    w->v_mps = finite_mean(in->v, i0, n, &nv);
    if (nv == 0)
        reasons |= IDENT_CHAR_NO_SPEED;
    else if (!(w->v_mps >= p->v_min_mps))
        reasons |= IDENT_CHAR_LOW_SPEED;
    for (size_t k = 0; k < in->n_wheels; k++)
        w->wheel_hz[k] = finite_mean(in->wheel_hz[k], i0, n, NULL);
    w->reasons = reasons & ((1u << IDENT_CHAR_N_REASONS) - 1);
    w->usable = w->reasons == 0;
    if (!finite || (!w->usable && yaw_only_candidate(w, in))) {
        if (yaw_only_candidate(w, in) && gate_open(w, in, p))
            fit_yaw_only(w, in, p, fit);
        return;
    }
    if (!gate_open(w, in, p))
        return; /* too little yaw energy for a present oscillation */
    ident_dsfit_result fr;
    ident_dsfit_execute(fit, in->y_c + i0, in->psi + i0, &fr);
    w->fit_ok = fr.ok;
    w->f0_hz = fr.f0_hz;
    if (!fr.ok)
        return; /* no converged fit in the band: the table shows no numbers */
    w->f_hz = fr.f_hz;
    w->growth_per_s = fr.g_per_s;
    w->damping_ratio = -fr.g_per_s / (2 * M_PI * fr.f_hz);
    w->amp_y_m = fr.amp[0];
    w->amp_psi_rad = fr.amp[1];
    w->amp_psi_se_rad = fr.amp_se[1];
    w->eta_m = fr.ratio;
    w->eta_se_m = fr.ratio_se;
    w->eta_over_a = fr.ratio / a;
    w->xi_deg = fr.dphase_rad * SHIMMY_DEG_PER_RAD;
    w->xi_se_deg = fr.dphase_se_rad * SHIMMY_DEG_PER_RAD;
    w->f_se_hz = fr.f_se_hz;
    w->growth_se_per_s = fr.g_se_per_s;
    w->r2_y = fr.r2[0];
    w->r2_psi = fr.r2[1];
    w->r2 = fr.r2_joint;
    w->lambda_m = w->v_mps / w->f_hz;
    w->lambda_over_a = w->lambda_m / a;
    if (isfinite(w->lambda_m) && w->lambda_m > 0 && isfinite(w->eta_m))
        for (int m = 0; m < MODEL_TYRE_N_MODELS; m++)
            w->w_over_a[m] =
                model_tyre_energy(&tyres[m], w->lambda_m, w->eta_m, fr.dphase_rad) / a;
    /* forced check, per window: the first wheel and harmonic within lock_tol */
    for (size_t k = 0; k < in->n_wheels && w->locked_wheel < 0; k++) {
        double fw = w->wheel_hz[k];
        if (!(fw >= p->wheel_min_hz))
            continue;
        for (int hmn = 1; hmn <= p->lock_harmonics; hmn++)
            if (fabs(w->f_hz - hmn * fw) <= p->lock_tol * hmn * fw) {
                w->locked_harmonic = hmn;
                w->locked_wheel = (int)k;
                break;
            }
    }
    w->present = w->amp_psi_rad >= p->min_amp_psi_rad && w->r2 >= p->min_r2;
}

/* tyre load: with a per sample, the window's a (mean of the finite
 * values; NAN when none or not > 0) and the tyre models bound at it. */
static shimmy_status window_tyres(const ident_char_input *in, const ident_char_params *p,
                                  ident_char_window *w,
                                  model_tyre tyres[MODEL_TYRE_N_MODELS], char *err,
                                  size_t errlen)
{
    double a = finite_mean(in->a_m, w->i0, w->n, NULL);
    w->a_m = a > 0 ? a : NAN;
    if (!(a > 0))
        return SHIMMY_OK;
    model_tyre_params tp;
    char_tyre_at(p, a, &tp);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        shimmy_status st = model_tyre_bind(&tyres[m], (model_tyre_model)m, &tp, err, errlen);
        if (st != SHIMMY_OK) {
            shimmy_err_prefix(err, errlen, "window at %.3f s (a = %.4g m)",
                              in->t0_s + (double)w->i0 / in->rate_hz, a);
            return st;
        }
    }
    return SHIMMY_OK;
}

/* Peak yaw and peak y_c of each event from the motion itself (the window
 * fits give amplitudes only where they are usable; a loads engineer asks
 * for the largest excursion and when it happened). */
static void event_peaks(ident_char_result *r, const ident_char_input *in,
                        const ident_char_params *p)
{
    for (size_t e = 0; e < r->n_events; e++) {
        ident_char_event *ev = &r->events[e];
        ev->peak_psi_rad = ev->t_peak_psi_s = ev->peak_y_c_m = ev->t_peak_y_c_s = NAN;
        double t0 = ev->t_start_s, t1 = ev->t_end_s;
        size_t i0 = t0 > in->t0_s ? (size_t)floor((t0 - in->t0_s) * in->rate_hz) : 0;
        size_t i1 = (size_t)ceil((t1 - in->t0_s) * in->rate_hz);
        for (size_t i = i0; i <= i1 && i < in->n; i++) {
            int yaw_ok = in->reason == NULL || !(in->reason[i] & IDENT_CHAR_YAW_INVALID);
            int lat_ok = in->reason == NULL ||
                         !(in->reason[i] & (IDENT_CHAR_LATERAL_INVALID | IDENT_CHAR_UNRELIABLE));
            double t = in->t0_s + (double)i / in->rate_hz;
            if (yaw_ok && isfinite(in->psi[i]) &&
                !(fabs(in->psi[i]) <= ev->peak_psi_rad)) {
                ev->peak_psi_rad = fabs(in->psi[i]);
                ev->t_peak_psi_s = t;
            }
            if (lat_ok && isfinite(in->y_c[i]) && !(fabs(in->y_c[i]) <= ev->peak_y_c_m)) {
                ev->peak_y_c_m = fabs(in->y_c[i]);
                ev->t_peak_y_c_s = t;
            }
        }
        /* the decay of the previous event rather than a new occurrence */
        if (e > 0)
            char_mark_decay(r, p, e);
    }
}

/* Step 2 over all windows, on p->threads threads. Each window is computed
 * on its own (its fitter's buffers are overwritten, never carried over),
 * so the result does not depend on which thread took it. */
typedef struct fit_job {
    const ident_char_input *in;
    const ident_char_params *p;
    const model_tyre *tyres; /* MODEL_TYRE_N_MODELS, bound at p->tyre */
    ident_char_result *out;
    ident_dsfit **fits;      /* one per thread */
    atomic_size_t next;      /* next window to take */
    atomic_size_t done;
    pthread_mutex_t mu;
    size_t err_k;            /* window of the first error (nw: none) */
    shimmy_status st;
    char err[SHIMMY_ERRLEN];
} fit_job;

typedef struct fit_arg {
    fit_job *job;
    size_t t;
} fit_arg;

static void fit_run(fit_job *job, size_t t)
{
    const ident_char_input *in = job->in;
    ident_char_result *out = job->out;
    const size_t nw = out->n_windows;
    model_tyre tyres[MODEL_TYRE_N_MODELS];
    memcpy(tyres, job->tyres, sizeof tyres);
    for (;;) {
        size_t k = atomic_fetch_add(&job->next, 1);
        if (k >= nw)
            break;
        ident_char_window *w = &out->windows[k];
        window_nan(w);
        w->i0 = k * out->hop_n;
        w->n = out->window_n;
        if (in->a_m != NULL) {
            char e[SHIMMY_ERRLEN];
            shimmy_status st = window_tyres(in, job->p, w, tyres, e, sizeof e);
            if (st != SHIMMY_OK) {
                pthread_mutex_lock(&job->mu);
                if (k < job->err_k) {
                    job->err_k = k;
                    job->st = st;
                    snprintf(job->err, sizeof job->err, "%s", e);
                }
                pthread_mutex_unlock(&job->mu);
                continue;
            }
        }
        fill_window(w, in, job->p, job->fits[t], tyres);
        size_t d = atomic_fetch_add(&job->done, 1) + 1;
        if (t == 0 && d % 64 == 0)
            shimmy_progress("characteristics", (double)d / (double)nw);
    }
}

static void *fit_thread(void *arg)
{
    fit_arg *a = arg;
    fit_run(a->job, a->t);
    return NULL;
}

static size_t fit_threads(const ident_char_params *p, size_t nw)
{
    size_t nt = p->threads;
    if (nt == 0) {
        long c = sysconf(_SC_NPROCESSORS_ONLN);
        nt = c > 0 ? (size_t)c : 1;
    }
    size_t most = nw / 16 + 1; /* a thread's start costs about one fit */
    return nt < most ? nt : most;
}

static shimmy_status fit_windows(const ident_char_input *in, const ident_char_params *p,
                                 const model_tyre *tyres, ident_char_result *out,
                                 char *err, size_t errlen)
{
    size_t nt = fit_threads(p, out->n_windows);
    fit_job job;
    memset(&job, 0, sizeof job);
    job.in = in;
    job.p = p;
    job.tyres = tyres;
    job.out = out;
    job.err_k = out->n_windows;
    atomic_init(&job.next, 0);
    atomic_init(&job.done, 0);
    job.fits = calloc(nt, sizeof *job.fits);
    fit_arg *args = calloc(nt, sizeof *args);
    pthread_t *tid = calloc(nt, sizeof *tid);
    shimmy_status st = SHIMMY_OK;
    if (job.fits == NULL || args == NULL || tid == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    /* FFTW plans are made here, on one thread */
    for (size_t t = 0; t < nt && st == SHIMMY_OK; t++)
        st = ident_dsfit_create(out->window_n, in->rate_hz, &p->fit, &job.fits[t], err,
                                errlen);
    if (st == SHIMMY_OK) {
        pthread_mutex_init(&job.mu, NULL);
        size_t started = 0;
        for (size_t t = 1; t < nt; t++) {
            args[t].job = &job;
            args[t].t = t;
            if (pthread_create(&tid[t], NULL, fit_thread, &args[t]) != 0)
                break; /* the threads started (and this one) do the rest */
            started = t;
        }
        fit_run(&job, 0);
        for (size_t t = 1; t <= started; t++)
            pthread_join(tid[t], NULL);
        pthread_mutex_destroy(&job.mu);
        shimmy_progress_done("characteristics");
        if (job.st != SHIMMY_OK)
            st = shimmy_errf(err, errlen, job.st, "%s", job.err);
    }
    for (size_t t = 0; job.fits != NULL && t < nt; t++)
        ident_dsfit_destroy(job.fits[t]);
    free(job.fits);
    free(args);
    free(tid);
    return st;
}

shimmy_status ident_char_analyse(const ident_char_input *in, const ident_char_params *p,
                                 ident_char_result *out, char *err, size_t errlen)
{
    ident_char_result_release(out);
    if (in->y_c == NULL || in->psi == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "no lateral (y_c) or yaw (psi) motion given");
    int have_v = 0;
    for (size_t i = 0; in->v != NULL && i < in->n && !have_v; i++)
        have_v = isfinite(in->v[i]);
    if (!have_v)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "no ground speed%s: the wavelength lambda = V / f cannot be "
                           "computed (give a ground_speed channel, or wheel_speed "
                           "channels and the rolling radius)",
                           in->v == NULL ? "" : " (no finite sample of the speed)");
    if (in->n_wheels > IDENT_CHAR_MAX_WHEELS)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%zu wheel-speed signals: at most %d", in->n_wheels,
                           IDENT_CHAR_MAX_WHEELS);
    for (size_t k = 0; k < in->n_wheels; k++)
        if (in->wheel_hz[k] == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "wheel-speed signal %zu is missing", k);
    if (!isfinite(in->t0_s))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "start time is not finite");
    shimmy_status st = ident_char_params_check(p, in->rate_hz, err, errlen);
    if (st)
        return st;
    double f_dom = p->f_dom_hz;
    if (!(f_dom > 0) && (st = dominant_frequency(in, p, &f_dom, err, errlen)))
        return st;
    double win_s = p->window_s > 0 ? p->window_s : p->window_cycles / f_dom;
    double hop_s = p->hop_s > 0 ? p->hop_s : p->hop_cycles / f_dom;
    size_t wn = (size_t)llround(win_s * in->rate_hz);
    size_t hn = (size_t)llround(hop_s * in->rate_hz);
    if (wn < 8)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "analysis window of %g s is only %zu samples at %g Hz: need "
                           "at least 8 (raise the window or the sample rate)",
                           win_s, wn, in->rate_hz);
    if (hn < 1)
        hn = 1;
    out->f_dom_hz = f_dom;
    out->n_wheels = in->n_wheels;
    out->window_n = wn;
    out->hop_n = hn;
    out->window_s = (double)wn / in->rate_hz;
    out->hop_s = (double)hn / in->rate_hz;
    if (in->n < wn)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "record of %g s (%zu samples) is shorter than one analysis "
                           "window (%g s = %g cycles at %.3g Hz): no characteristics "
                           "can be measured",
                           (double)in->n / in->rate_hz, in->n, out->window_s,
                           out->window_s * f_dom, f_dom);
    model_tyre tyres[MODEL_TYRE_N_MODELS];
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++)
        if ((st = model_tyre_bind(&tyres[m], (model_tyre_model)m, &p->tyre, err, errlen)))
            return st;
    size_t nw = (in->n - wn) / hn + 1;
    out->windows = calloc(nw, sizeof *out->windows);
    if (out->windows == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    out->n_windows = nw;
    if ((st = fit_windows(in, p, tyres, out, err, errlen))) {
        ident_char_result_release(out);
        return st;
    }
    char_tally_windows(out, p);
    if ((st = char_find_events(out, p, err, errlen)) ||
        (st = char_judge(out, p, in->n_wheels > 0, err, errlen))) {
        ident_char_result_release(out);
        return st;
    }
    event_peaks(out, in, p);
    return SHIMMY_OK;
}
