/*
 * dsp.h - generic signal processing: Butterworth design as second-order
 * sections, causal and zero-phase filtering (one or many channels, threaded),
 * time- and frequency-domain integration, the strong-motion double
 * integration chain, Welch PSD, spectrogram, analytic signal, polyphase
 * resampling, NaN-run handling and FFT sizes. Nothing here knows about
 * landing gears.
 *
 * Conventions:
 *  - A second-order-section (SOS) cascade is a flat array of nsec rows of six
 *    doubles [b0 b1 b2 a0 a1 a2], row-major, as scipy.signal uses; a0 must be
 *    1. Section s computes, in direct form II transposed (as SciPy's sosfilt):
 *      y = b0 x + z0;  z0 = b1 x - a1 y + z1;  z1 = b2 x - a2 y.
 *    Filter state arrays hold nsec rows of two doubles [z0 z1].
 *  - Multi-channel arrays are channel-major: channel c of an array of
 *    n_samples per channel starts at c * n_samples.
 *  - Frequencies are in Hz, sample rates fs in Hz, times in s.
 *  - Handles: _create validates every parameter and allocates everything
 *    (FFTW plans, buffers, worker threads); _execute cannot fail and never
 *    allocates; _destroy accepts NULL. A failed _create frees what it
 *    allocated and sets *out to NULL.
 *  - Functions taking `char *err, size_t errlen` fill err on failure and
 *    return SHIMMY_ERR_INVALID for a bad parameter, SHIMMY_ERR_NOMEM when an
 *    allocation fails (common.h).
 *  - FFTs use FFTW (plans made once with FFTW_ESTIMATE). FFTW transforms are
 *    unnormalised; each routine below states its own normalisation.
 */
#ifndef SHIMMY_DSP_H
#define SHIMMY_DSP_H

#include <stddef.h>

#include "common/common.h"

/* ------------------------------------------------------------ FFT sizes -- */

/* Smallest m >= n of the form 2^a 3^b 5^c 7^d (fast for FFTW); 1 for n = 0.
 * Returns 0 if no such size fits in a size_t. */
size_t dsp_fftsize_good(size_t n);

/* ---------------------------------------------------- Butterworth design -- */

typedef enum dsp_btype {
    DSP_LOWPASS = 0,
    DSP_HIGHPASS,
    DSP_BANDPASS,
    DSP_BANDSTOP
} dsp_btype;

#define DSP_BUTTER_MAX_ORDER 10
/* Rows of six doubles a dsp_butter output array must hold at most. */
#define DSP_BUTTER_MAX_SECTIONS 10

/* Number of sections dsp_butter produces: (order + 1) / 2 for low/high-pass,
 * order for band-pass/stop; 0 for an invalid order or type. */
size_t dsp_butter_nsec(int order, dsp_btype type);

/*
 * Digital Butterworth filter as SOS, identical to
 *   scipy.signal.butter(order, Wn, btype, fs=fs, output='sos')
 * (analogue prototype, low/high/band transform of the pre-warped corner(s)
 * 2 fs' tan(pi Wn / fs') with fs' = 2, bilinear transform, then zpk2sos with
 * pairing='nearest': the poles closest to the unit circle in the last section,
 * the overall gain in the first).
 *   order  1 .. DSP_BUTTER_MAX_ORDER
 *   f1     corner (Hz) for low/high-pass; lower band edge for band types;
 *          0 < f1 < fs/2
 *   f2     upper band edge (Hz) for band types, f1 < f2 < fs/2; ignored for
 *          low/high-pass
 *   fs     sample rate (Hz), > 0
 *   sos    out: dsp_butter_nsec(order, type) rows of six doubles (caller's
 *          array of at least 6 * DSP_BUTTER_MAX_SECTIONS doubles is enough)
 *   nsec   out: number of rows written (may be NULL)
 */
shimmy_status dsp_butter(int order, dsp_btype type, double f1, double f2, double fs,
                         double *sos, size_t *nsec, char *err, size_t errlen);

/* Frequency response H(e^{j 2 pi f / fs}) of an SOS cascade at f (Hz):
 * real and imaginary parts (either pointer may be NULL). */
void dsp_sos_response(const double *sos, size_t nsec, double f, double fs, double *re,
                      double *im);

/* Checks an SOS array: nsec >= 1, finite coefficients, a0 == 1. */
shimmy_status dsp_sos_check(const double *sos, size_t nsec, char *err, size_t errlen);

/* ------------------------------------------------------ causal filtering -- */

/* Steady-state initial conditions of the cascade for a unit step, as
 * scipy.signal.sosfilt_zi: zi (nsec rows of two doubles, caller's array).
 * Multiply by the input's first value to start without a transient.
 * The sos array must pass dsp_sos_check. */
void dsp_sosfilt_zi(const double *sos, size_t nsec, double *zi);

/*
 * Causal filtering, identical to scipy.signal.sosfilt(sos, x, zi=zi).
 *   x   n input samples; y n outputs (y may equal x: in place)
 *   zi  NULL to start from rest; else nsec rows of two doubles: the initial
 *       state on entry, the final state on return (zf)
 */
shimmy_status dsp_sosfilt(const double *sos, size_t nsec, const double *x, size_t n,
                          double *zi, double *y, char *err, size_t errlen);

/* ---------------------------------------------- zero-phase filtering ------ */

/* Pass as padlen to use SciPy's default padding length. */
#define DSP_PADLEN_DEFAULT ((size_t)-1)

/* SciPy's default padlen for sosfiltfilt: 3 * (2 nsec + 1 - min(number of
 * sections with b2 == 0, number with a2 == 0)). */
size_t dsp_sosfiltfilt_padlen_default(const double *sos, size_t nsec);

typedef struct dsp_sosfiltfilt dsp_sosfiltfilt;

/*
 * Zero-phase forward-backward filter of many channels of equal length,
 * identical to scipy.signal.sosfiltfilt(sos, x, axis=-1, padtype='odd',
 * padlen=padlen) applied to each channel: odd extension of padlen samples at
 * each end (2 x[0] - x[padlen..1] and 2 x[n-1] - x[n-2..n-1-padlen]), the
 * forward pass started from sosfilt_zi * (first extended sample), the
 * backward pass from sosfilt_zi * (last forward output), the extension cut
 * off. The magnitude response is |H|^2, the phase zero.
 *   sos, nsec   the cascade (copied; dsp_sos_check must pass)
 *   n_samples   samples per channel, > padlen
 *   n_channels  >= 1
 *   threads     worker threads including the caller's: 0 = one per online
 *               CPU; capped at the number of 4-channel blocks
 *   padlen      DSP_PADLEN_DEFAULT or 0 .. n_samples - 1
 * Channels are processed four at a time, interleaved, so that the compiler
 * vectorises the recurrence across them; blocks go to the worker threads.
 */
shimmy_status dsp_sosfiltfilt_create(const double *sos, size_t nsec, size_t n_samples,
                                     size_t n_channels, size_t threads, size_t padlen,
                                     dsp_sosfiltfilt **out, char *err, size_t errlen);
/* x, y: n_channels * n_samples, channel-major; y may equal x (in place). */
void dsp_sosfiltfilt_execute(dsp_sosfiltfilt *h, const double *x, double *y);
void dsp_sosfiltfilt_destroy(dsp_sosfiltfilt *h);
size_t dsp_sosfiltfilt_get_threads(const dsp_sosfiltfilt *h);

/* One channel, one call (creates and destroys a one-thread handle); default
 * padlen. y may equal x. */
shimmy_status dsp_sosfiltfilt_once(const double *sos, size_t nsec, const double *x, size_t n,
                                   double *y, char *err, size_t errlen);

/* ----------------------------------------------------------- integration -- */

/* Cumulative trapezoid with y[0] = 0, identical to
 * scipy.integrate.cumulative_trapezoid(x, dx=dt, initial=0):
 * y[i] = y[i-1] + dt * (x[i-1] + x[i]) / 2. y may equal x. Unit of y is the
 * unit of x times s. */
void dsp_cumtrapz(const double *x, size_t n, double dt, double *y);

/* Removes the mean or the least-squares straight line (against the sample
 * index) from x in place. */
typedef enum dsp_detrend {
    DSP_DETREND_NONE = 0,
    DSP_DETREND_MEAN,
    DSP_DETREND_LINEAR
} dsp_detrend;
void dsp_detrend_apply(double *x, size_t n, dsp_detrend how);

/* Multiplies the first and last m samples of x by a half-cosine (Hann) ramp:
 * w[i] = 0.5 (1 - cos(pi (i + 0.5) / m)), i = 0 .. m-1, mirrored at the end;
 * requires 2 m <= n (else the whole signal would be tapered; m is clamped to
 * n / 2). */
void dsp_taper_cosine(double *x, size_t n, size_t m);

typedef struct dsp_fdint dsp_fdint;

/*
 * Frequency-domain integration: y = IFFT( W(f) X(f) / (j 2 pi f)^k ), with
 * the high-pass weight W(f) = 0 for f <= f1, 0.5 (1 - cos(pi (f - f1) /
 * (f2 - f1))) for f1 < f < f2, 1 for f >= f2 (so the DC bin is always 0).
 * The signal is zero-padded to nfft = dsp_fftsize_good(n + pad) samples,
 * pad = n / 2 (room for the integrated signal to decay before it wraps
 * around). Normalisation: FFTW forward (unnormalised) then backward divided
 * by nfft, so the operation is a (circular) filter with exactly that
 * frequency response; for odd k the Nyquist bin is zeroed (its response is
 * imaginary). Unit of y: unit of x times s^k. The caller removes trends and
 * tapers the ends first if the record does not start and end at rest.
 *   n       samples, >= 2
 *   fs      sample rate (Hz), > 0
 *   k       1 (velocity from acceleration) or 2 (displacement)
 *   f1, f2  transition band (Hz): 0 <= f1 < f2 <= fs / 2
 */
shimmy_status dsp_fdint_create(size_t n, double fs, int k, double f1, double f2,
                               dsp_fdint **out, char *err, size_t errlen);
/* x, y: n samples (y may equal x). */
void dsp_fdint_execute(dsp_fdint *h, const double *x, double *y);
size_t dsp_fdint_get_nfft(const dsp_fdint *h);
void dsp_fdint_destroy(dsp_fdint *h);

/*
 * Double integration in the time domain, strong-motion practice, applied
 * identically (same filter, same padding, same steps) to every channel, so
 * the chain adds no phase difference between channels:
 *   1. remove the mean or linear trend (detrend)
 *   2. cosine taper of taper_s seconds at each end (dsp_taper_cosine)
 *   3. zero-phase Butterworth high-pass (order, highpass_hz; sosfiltfilt)
 *   4. cumulative trapezoid -> velocity, 5. high-pass
 *   6. cumulative trapezoid -> displacement, 7. high-pass
 * Samples within unreliable_s of either end are unreliable (filter transients
 * and taper): unreliable_s = taper_s + settle_periods / highpass_hz. Why:
 * the slowest pole of an order-N Butterworth high-pass decays as
 * exp(-2 pi f_c sin(pi / 2N) t), for N = 4 by a factor 10 per 0.96 / f_c,
 * so three corner periods bring an edge transient down by ~1e-3; the taper
 * distorts its own length.
 */
typedef struct dsp_dblint_params {
    dsp_detrend detrend;  /* default DSP_DETREND_LINEAR */
    double highpass_hz;   /* high-pass corner (Hz), 0 < highpass_hz < fs / 2 */
    int highpass_order;   /* 1 .. DSP_BUTTER_MAX_ORDER; default 4 */
    double taper_s;       /* taper length at each end (s), >= 0; default
                             1 / highpass_hz (one corner period) */
    double settle_periods;/* corner periods counted as transient, >= 0;
                             default 3 */
} dsp_dblint_params;

/* Fills the defaults above for a given corner (Hz). */
void dsp_dblint_params_default(dsp_dblint_params *p, double highpass_hz);

typedef struct dsp_dblint dsp_dblint;

/*   fs          sample rate (Hz), > 0
 *   n_samples   per channel; must exceed the high-pass's padlen and 2 taper
 *   n_channels  >= 1; threads as for dsp_sosfiltfilt_create */
shimmy_status dsp_dblint_create(const dsp_dblint_params *p, double fs, size_t n_samples,
                                size_t n_channels, size_t threads, dsp_dblint **out,
                                char *err, size_t errlen);
/* acc: n_channels * n_samples (channel-major, unit U); vel (U s, may be
 * NULL) and disp (U s^2): same shape. acc is not modified. */
void dsp_dblint_execute(dsp_dblint *h, const double *acc, double *vel, double *disp);
/* Seconds at each end to skip. */
double dsp_dblint_unreliable_s(const dsp_dblint *h);
/* Ratio of the chain's steady-state response at f (Hz) to the ideal double
 * integral -1 / (2 pi f)^2: real (zero phase), the product of the three
 * zero-phase high-passes |H|^6 and the trapezoid rule's (x / tan x)^2 with
 * x = pi f / fs. Lets a caller correct amplitudes near the corner. */
double dsp_dblint_gain(const dsp_dblint *h, double f);
void dsp_dblint_destroy(dsp_dblint *h);

/* ---------------------------------------------------------------- spectra -- */

/* Pass as noverlap for the default (nperseg / 2 for Welch). */
#define DSP_NOVERLAP_DEFAULT ((size_t)-1)

typedef struct dsp_welch dsp_welch;

/*
 * Welch power spectral density, identical to scipy.signal.welch(x, fs,
 * window=w, nperseg, noverlap, nfft=nperseg, detrend='constant',
 * return_onesided=True, scaling='density', average='mean'): segments of
 * nperseg samples every nperseg - noverlap, each minus its mean, times the
 * window, |FFT|^2 / (fs sum w^2), doubled except at DC (and Nyquist for even
 * nperseg), averaged. Unit: unit of x squared per Hz.
 *   n         samples, >= nperseg
 *   nperseg   >= 2 (FFT length; choose a dsp_fftsize_good size for speed)
 *   noverlap  < nperseg, or DSP_NOVERLAP_DEFAULT (nperseg / 2)
 *   window    nperseg weights (copied), or NULL for the periodic Hann window
 *             0.5 - 0.5 cos(2 pi i / nperseg) (SciPy's 'hann')
 */
shimmy_status dsp_welch_create(size_t n, size_t nperseg, size_t noverlap, double fs,
                               const double *window, dsp_welch **out, char *err,
                               size_t errlen);
/* Number of frequencies nperseg / 2 + 1; f[j] = j fs / nperseg. */
size_t dsp_welch_nfreq(const dsp_welch *h);
void dsp_welch_freqs(const dsp_welch *h, double *f);
/* x: n samples; psd: nfreq values. */
void dsp_welch_execute(dsp_welch *h, const double *x, double *psd);
void dsp_welch_destroy(dsp_welch *h);

typedef struct dsp_stft dsp_stft;

/*
 * Spectrogram (short-time PSD), identical to scipy.signal.spectrogram(x, fs,
 * window=w, nperseg, noverlap, nfft=nperseg, detrend='constant',
 * return_onesided=True, scaling='density', mode='psd'): the per-segment
 * periodograms that Welch averages. Note SciPy's default window for
 * spectrogram is ('tukey', 0.25) and default noverlap nperseg // 8: pass
 * them explicitly to compare. Parameters as for dsp_welch_create, except
 * noverlap's default here is nperseg / 8 (SciPy's).
 */
shimmy_status dsp_stft_create(size_t n, size_t nperseg, size_t noverlap, double fs,
                              const double *window, dsp_stft **out, char *err,
                              size_t errlen);
size_t dsp_stft_nfreq(const dsp_stft *h);
size_t dsp_stft_nseg(const dsp_stft *h);
void dsp_stft_freqs(const dsp_stft *h, double *f);
/* Segment centres t[k] = (nperseg / 2 + k (nperseg - noverlap)) / fs. */
void dsp_stft_times(const dsp_stft *h, double *t);
/* x: n samples; sxx: nfreq * nseg values, frequency-major like SciPy's
 * (nfreq, nseg) array: sxx[j * nseg + k]. */
void dsp_stft_execute(dsp_stft *h, const double *x, double *sxx);
void dsp_stft_destroy(dsp_stft *h);

typedef struct dsp_hilbert dsp_hilbert;

/*
 * Analytic signal z = x + j H{x}, identical to scipy.signal.hilbert(x, nfft)
 * (FFT, zero the negative frequencies, double the positive ones, inverse FFT;
 * backward transform divided by nfft). With nfft > n the input is
 * zero-padded and the first n samples kept.
 *   n     samples, >= 2
 *   nfft  0 for nfft = n (SciPy's default), else >= n (dsp_fftsize_good(n)
 *         is fast but changes the result slightly at the ends)
 *   fs    sample rate (Hz), > 0, for the instantaneous frequency
 */
shimmy_status dsp_hilbert_create(size_t n, size_t nfft, double fs, dsp_hilbert **out,
                                 char *err, size_t errlen);
/* x: n samples; re, im: n values each (re equals x up to rounding). */
void dsp_hilbert_execute(dsp_hilbert *h, const double *x, double *re, double *im);
/*
 * Instantaneous amplitude |z|, phase (rad, unwrapped as numpy.unwrap of
 * angle(z)) and frequency (Hz, the phase's derivative / 2 pi by central
 * differences inside, one-sided differences at the two ends). Each output
 * (n values) may be NULL.
 */
void dsp_hilbert_inst(dsp_hilbert *h, const double *x, double *amp, double *phase,
                      double *freq_hz);
void dsp_hilbert_destroy(dsp_hilbert *h);

/* Unwraps a phase (rad) in place like numpy.unwrap (period 2 pi). */
void dsp_unwrap(double *phase, size_t n);

/* ------------------------------------------------------------ resampling -- */

typedef struct dsp_resample dsp_resample;

/*
 * Polyphase resampling by up / down, identical to
 * scipy.signal.resample_poly(x, up, down) with its defaults
 * window=('kaiser', 5.0), padtype='constant' (zeros outside the signal):
 * up and down are reduced by their gcd; the FIR is firwin(2 L + 1,
 * 1 / max(up, down), window=('kaiser', 5.0)) * up with L = 10 max(up, down).
 *   up, down   >= 1, each <= DSP_RESAMPLE_MAX_FACTOR after reduction
 *   n_in       input samples, >= 1
 * Output length ceil(n_in up / down).
 */
#define DSP_RESAMPLE_MAX_FACTOR 10000
shimmy_status dsp_resample_create(size_t up, size_t down, size_t n_in, dsp_resample **out,
                                  char *err, size_t errlen);
size_t dsp_resample_nout(const dsp_resample *h);
/* x: n_in samples; y: nout samples (must not overlap x). */
void dsp_resample_execute(dsp_resample *h, const double *x, double *y);
void dsp_resample_destroy(dsp_resample *h);

/*
 * Best rational approximation up / down of ratio (> 0, e.g. fs_out / fs_in)
 * by continued fractions with up, down <= max_factor: the first convergent
 * within rel_tol (|up/down - ratio| <= rel_tol ratio), else the closest one
 * found; *rel_err (may be NULL) receives its relative error.
 * SHIMMY_ERR_INVALID when ratio is not positive and finite or no
 * approximation within max_factor reaches rel_tol.
 */
shimmy_status dsp_rational_approx(double ratio, size_t max_factor, double rel_tol,
                                  size_t *up, size_t *down, double *rel_err, char *err,
                                  size_t errlen);

/* ------------------------------------------------------------- NaN runs -- */

typedef enum dsp_interp {
    DSP_INTERP_LINEAR = 0,
    DSP_INTERP_CUBIC  /* Lagrange cubic through two valid samples each side;
                         linear where a side has only one */
} dsp_interp;

typedef struct dsp_segment {
    size_t start; /* first sample */
    size_t len;   /* number of samples */
} dsp_segment;

/* Result of dsp_gaps_process; caller-owned, _init / _release. */
typedef struct dsp_gaps {
    dsp_segment *seg;         /* valid segments in order (owned), nseg entries */
    size_t nseg;
    size_t n_runs;            /* invalid runs found */
    size_t n_bridged_runs;    /* of those, bridged by interpolation */
    size_t n_bridged_samples; /* samples filled by interpolation */
    size_t n_invalid;         /* samples still invalid (NaN in y) */
    size_t n_short_dropped;   /* valid segments dropped as shorter than min_len */
} dsp_gaps;

void dsp_gaps_init(dsp_gaps *g);
void dsp_gaps_release(dsp_gaps *g);

/*
 * Finds runs of invalid samples (x not finite, or flags[i] != 0), bridges
 * interior runs of at most max_bridge samples by interpolation, and splits
 * the rest into valid segments at the remaining gaps (runs at either end of
 * the signal are never bridged: they have only one side). Segments shorter
 * than min_len are not reported (counted in n_short_dropped). Filters then
 * run on each segment separately, never through a gap.
 *   x          n samples (not modified)
 *   flags      n flags, nonzero = invalid (e.g. clipped), or NULL
 *   max_bridge longest run bridged (samples), 0 = bridge nothing
 *   y          out: n samples: x with bridged runs filled and the remaining
 *              invalid samples set to NaN (y may equal x)
 *   g          out: initialised by the caller, filled (previous content freed)
 */
shimmy_status dsp_gaps_process(const double *x, const unsigned char *flags, size_t n,
                               size_t max_bridge, dsp_interp method, size_t min_len,
                               double *y, dsp_gaps *g, char *err, size_t errlen);

/* ------------------------------------------- AR prediction padding (Burg) -- */
/*
 * Edge padding by linear prediction, for filters that must run up to the
 * end of a record (or of a segment cut by a dropout or clipping): each end
 * is continued by an autoregressive model fitted by Burg's method to the
 * samples next to it (the right end forwards, the left end backwards on the
 * reversed samples), then the outer part of each extension is tapered to 0.
 * An oscillation that goes on past the edge is continued instead of being
 * mirrored (odd extension) or cut (zero padding), so a zero-phase high-pass
 * or a double integrator sees almost no edge step; measured in
 * identify/motion.h.
 */

/*
 * Burg's method: AR coefficients a[0..order] (a[0] = 1) of the model
 *   x[i] = -(a[1] x[i-1] + ... + a[order] x[i-order]) + e[i]
 * minimising the sum of forward and backward prediction errors with
 * reflection coefficients |k| <= 1, so the model is stable (its predictions
 * never grow). A reflection step whose error energy is zero (an exactly
 * predictable signal) stops the recursion with the remaining coefficients 0.
 *   x      n samples, n > order
 *   order  >= 1
 *   work   2 n doubles (caller's scratch)
 */
void dsp_burg(const double *x, size_t n, size_t order, double *a, double *work);

/* Continues x (n >= order samples, the last `order` used) by m samples
 * predicted with the model a[0..order] (a[0] = 1) into y. */
void dsp_ar_predict(const double *a, size_t order, const double *x, size_t n, size_t m,
                    double *y);

typedef struct dsp_arpad_params {
    size_t order;   /* AR order, >= 1; default 32 */
    size_t fit_n;   /* samples at each end the model is fitted to, > order
                       (a shorter signal uses all its samples) */
    size_t ext_n;   /* samples added at each end, >= 1 */
    size_t taper_n; /* outer samples of each extension multiplied by a
                       half-cosine falling to 0, <= ext_n */
} dsp_arpad_params;

typedef struct dsp_arpad dsp_arpad;

/* Allocates the scratch for the parameters (checked here). */
shimmy_status dsp_arpad_create(const dsp_arpad_params *p, dsp_arpad **out, char *err,
                               size_t errlen);
/*
 * y (n + 2 ext_n samples, must not overlap x) = [left extension, x, right
 * extension]. x: n samples, n > order (else both extensions are zeros).
 * Returns the number of ends (0, 1, 2) whose prediction was not finite and
 * was replaced by zeros.
 */
int dsp_arpad_execute(dsp_arpad *h, const double *x, size_t n, double *y);
/*
 * dsp_arpad_execute of nch channels of the same length n (x[c] -> y[c],
 * each as above), the same result bit for bit; faster: the ends of two
 * channels are fitted and predicted in one loop, so that the serial sums of
 * Burg's recursion and of the prediction overlap (about 2-3x on the motion's
 * order-512 padding). Returns the ends replaced by zeros over all channels.
 */
int dsp_arpad_execute_multi(dsp_arpad *h, const double *const *x, size_t n, size_t nch,
                            double *const *y);
void dsp_arpad_destroy(dsp_arpad *h);

#endif /* SHIMMY_DSP_H */
