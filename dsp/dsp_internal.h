/*
 * dsp_internal.h - shared between the files of dsp/ only: the worker-thread
 * pool, the periodogram engine of Welch and the spectrogram, and checks.
 */
#ifndef SHIMMY_DSP_INTERNAL_H
#define SHIMMY_DSP_INTERNAL_H

#include <stddef.h>

#include <fftw3.h>

#include "common/common.h"

/* SHIMMY_ERR_INVALID when a section has a pole at z = 1 (no sosfilt_zi). */
shimmy_status dsp_sos_check_zi(const double *sos, size_t nsec, char *err, size_t errlen);

/* Lock that serialises FFTW planning (the planner is not thread-safe). */
void dsp_fftw_lock(void);
void dsp_fftw_unlock(void);

/*
 * A pool of worker threads that run one function at a time: run() calls
 * fn(ctx, w, nworkers) for w = 0 .. nworkers-1, w = 0 on the caller's thread,
 * and returns when all have finished. Created threads wait on a condition
 * variable between runs; run() neither allocates nor fails.
 */
typedef struct dsp_pool dsp_pool;
typedef void (*dsp_pool_fn)(void *ctx, size_t worker, size_t nworkers);
shimmy_status dsp_pool_create(size_t nworkers, dsp_pool **out, char *err, size_t errlen);
void dsp_pool_run(dsp_pool *p, dsp_pool_fn fn, void *ctx);
size_t dsp_pool_size(const dsp_pool *p);
void dsp_pool_destroy(dsp_pool *p);

/* Number of online CPUs (>= 1). */
size_t dsp_ncpu(void);

/*
 * Periodogram engine: segments of nperseg samples every step = nperseg -
 * noverlap, mean removed, windowed, real FFT, one-sided density scaling
 * (SciPy's _spectral_helper with detrend='constant', scaling='density').
 */
typedef struct dsp_pgram {
    size_t n, nperseg, step, nseg, nfreq;
    double fs, scale;
    double *win;        /* nperseg weights */
    double *in;         /* fftw_malloc, nperseg */
    fftw_complex *out;  /* fftw_malloc, nfreq */
    fftw_plan plan;
} dsp_pgram;

shimmy_status dsp_pgram_init(dsp_pgram *pg, const char *who, size_t n, size_t nperseg,
                             size_t noverlap, double fs, const double *window, char *err,
                             size_t errlen);
/* One-sided density periodogram of segment k (0 .. nseg-1) into p (nfreq). */
void dsp_pgram_segment(dsp_pgram *pg, const double *x, size_t k, double *p);
void dsp_pgram_release(dsp_pgram *pg);

#endif
