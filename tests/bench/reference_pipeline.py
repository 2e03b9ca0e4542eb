"""reference_pipeline.py - the steps of `shimmy identify` in NumPy/SciPy, the
reference of the identify benchmark (tests/bench/bench_identify.sh):

    reference_pipeline.py RECORDING GEAR [--runs N] [--out WINDOWS.csv]

Each run, timed from the file's reading on:
 1. read the recording (pandas.read_csv, or scipy.io.loadmat for .mat) and
    the gear file (configparser); convert units to SI;
 2. kinematics: the least-squares solve of the rigid-body model
    reading = n . (a + alpha x r) for a_x, a_y, pitch and yaw acceleration
    (a_z and roll assumed zero, as the tool does for this layout) with
    numpy.linalg.pinv, over every sample at once;
 3. double integration of the axle's lateral and yaw accelerations as the
    tool does: linear detrend, AR (Burg, order 0.25 s x rate, fitted on 1 s)
    prediction over 1 s at each end with the outer 0.5 s cosine-tapered,
    then sosfiltfilt high-pass (4th-order Butterworth, 2.5 Hz), cumulative
    trapezoid, high-pass, cumulative trapezoid, high-pass;
 4. the dominant frequency (scipy.signal.welch, 2 s segments, the RMS-
    normalised psi and y_c summed, peak in the 5-40 Hz band) and windows
    of 4 cycles with a hop of 1 cycle;
 5. per window the joint damped-sinusoid fit of the tool: y_c and psi, each
    divided by its RMS, as e^{g tau} (a sin w tau + b cos w tau) + offset
    + slope + curvature, one (w, g) for both, by scipy.optimize.least_squares
    (Levenberg-Marquardt, the linear terms solved by numpy.linalg.lstsq at
    each evaluation: variable projection), started at the peak of the
    zero-padded (8x) Hann periodogram in the band and g = 0; f, g, eta,
    xi, mean ground speed, lambda = V / f;
 6. per window W / (a_m^2 C_f,alpha a) of the straight-tangent model, the
    closed form eq. 2.22 with a, sigma, t_p of the gear file.
The recording must be one gap-free segment (the benchmark's is): the
reference does not split at dropouts as the tool does.
Prints "SECONDS WINDOWS MIN_SECONDS MIN_CPU_SECONDS" (median and minimum of
the runs' wall times, windows per run, the least CPU time of a run: user +
system of the process, every thread); --out writes
the last run's windows (t_mid_s, f_hz, growth_per_s, eta_m, xi_deg, v_mps,
lambda_m, W_straight_tangent) for comparison with the tool's table.
"""
import configparser
import math
import statistics
import sys
import time

import numpy as np
import pandas as pd
import scipy.fft
import scipy.io
import scipy.optimize
import scipy.signal
from scipy.integrate import cumulative_trapezoid

G0 = 9.80665
SI = {"g": G0, "m/s^2": 1.0, "m/s": 1.0, "kt": 1852.0 / 3600.0, "rad/s": 1.0,
      "rpm": 2 * math.pi / 60.0, "mm": 1e-3, "m": 1.0}
AXES = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1), "-x": (-1, 0, 0),
        "-y": (0, -1, 0), "-z": (0, 0, -1)}
HIGHPASS_HZ, HIGHPASS_ORDER = 2.5, 4
AR_ORDER_S, AR_FIT_S, AR_EXT_S, AR_TAPER_S = 0.25, 1.0, 1.0, 0.5
BAND = (5.0, 40.0)
WINDOW_CYCLES, HOP_CYCLES, WELCH_S, PAD = 4.0, 1.0, 2.0, 8


def length(text, a):
    text = text.strip()
    return float(text[:-1]) * a if text.endswith("a") else float(text)


def read_gear(path):
    cp = configparser.ConfigParser(inline_comment_prefixes=("#", ";"))
    cp.read(path)
    a = float(cp["tyre"]["half_contact_length"])
    tyre = (a, length(cp["tyre"].get("relaxation_length", "3a"), a),
            length(cp["tyre"].get("pneumatic_trail", "0.5a"), a))
    chans = {}
    for sec in cp.sections():
        if sec.startswith("channel "):
            chans[sec[8:].strip()] = dict(cp[sec])
    return cp["recording"]["time"], tyre, chans


def read_recording(path):
    if path.endswith(".mat"):
        m = scipy.io.loadmat(path, squeeze_me=True)
        return {k: np.asarray(v, float).ravel() for k, v in m.items()
                if not k.startswith("__") and k not in ("units", "source")}
    d = pd.read_csv(path)
    return {c.split(" [")[0]: d[c].to_numpy(float) for c in d.columns}


def burg(x, order):
    """AR coefficients a (a[0] = 1) by Burg's method."""
    ef, eb, a = x.astype(float), x.astype(float), np.array([1.0])
    for _ in range(order):
        efp, ebp = ef[1:], eb[:-1]
        k = -2.0 * np.dot(ebp, efp) / (np.dot(efp, efp) + np.dot(ebp, ebp))
        ef, eb = efp + k * ebp, ebp + k * efp
        a = np.concatenate((a, [0.0]))
        a = a + k * a[::-1]
    return a


def ar_extend(x, order, fit_n, ext_n):
    """ext_n samples predicted beyond the end of x by an AR model of its last fit_n."""
    a = burg(x[-fit_n:], order)
    zi = scipy.signal.lfiltic([1.0], a, x[::-1][:order])
    y, _ = scipy.signal.lfilter([1.0], a, np.zeros(ext_n), zi=zi)
    return y


def pad_segment(x, fs):
    order, fit_n = int(round(AR_ORDER_S * fs)), int(round(AR_FIT_S * fs))
    ext_n, taper_n = int(round(AR_EXT_S * fs)), int(round(AR_TAPER_S * fs))
    x = scipy.signal.detrend(x, type="linear")
    after = ar_extend(x, order, fit_n, ext_n)
    before = ar_extend(x[::-1], order, fit_n, ext_n)[::-1]
    taper = 0.5 - 0.5 * np.cos(np.pi * np.arange(taper_n) / taper_n)  # 0 -> 1
    before[:taper_n] *= taper
    after[-taper_n:] *= taper[::-1]
    return np.concatenate((before, x, after)), ext_n


def double_integrate(acc, fs):
    """acc: (channels, n). The strong-motion chain of the tool on the padded segment."""
    padded = [pad_segment(x, fs) for x in acc]
    ext_n = padded[0][1]
    x = np.array([p[0] for p in padded])
    sos = scipy.signal.butter(HIGHPASS_ORDER, HIGHPASS_HZ, "highpass", fs=fs, output="sos")
    x = scipy.signal.sosfiltfilt(sos, x, axis=-1)
    v = scipy.signal.sosfiltfilt(sos, cumulative_trapezoid(x, dx=1 / fs, initial=0, axis=-1),
                                 axis=-1)
    d = scipy.signal.sosfiltfilt(sos, cumulative_trapezoid(v, dx=1 / fs, initial=0, axis=-1),
                                 axis=-1)
    return d[:, ext_n:-ext_n]


def peak(freqs, psd, lo, hi):
    j = np.flatnonzero((freqs >= lo) & (freqs <= hi))
    j = j[(j >= 1) & (j <= len(psd) - 2)]
    b = j[np.argmax(psd[j])]
    pm, p0, pp = psd[b - 1], psd[b], psd[b + 1]
    delta = 0.0
    if pm > 0 and p0 > 0 and pp > 0:
        lm, l0, lp = math.log(pm), math.log(p0), math.log(pp)
        den = lm - 2 * l0 + lp
        if den < 0:
            delta = min(0.5, max(-0.5, 0.5 * (lm - lp) / den))
    return (b + delta) * (freqs[1] - freqs[0])


def dominant_frequency(y, psi, fs):
    total = 0
    for s in (psi, y):
        s = s - s.mean()
        f, p = scipy.signal.welch(s / np.sqrt(np.mean(s * s)), fs, nperseg=int(WELCH_S * fs))
        total = total + p
    return min(BAND[1], max(BAND[0], peak(f, total, *BAND)))


class WindowFit:
    """The joint fit of one window length (basis and start spectrum set up once)."""

    def __init__(self, n, fs):
        self.tau = (np.arange(n) - 0.5 * (n - 1)) / fs
        u = 2.0 * np.arange(n) / (n - 1) - 1.0
        self.trend = np.column_stack((np.ones(n), u, u * u - 1.0 / 3.0))
        self.hann = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n) / (n - 1))
        self.nfft = scipy.fft.next_fast_len(PAD * n)
        self.freqs = np.fft.rfftfreq(self.nfft, 1 / fs)

    def basis(self, w, g):
        e = np.exp(g * self.tau)
        return np.column_stack((e * np.sin(w * self.tau), e * np.cos(w * self.tau),
                                self.trend))

    def residual(self, p, s):
        b = self.basis(p[0], p[1])
        coef = np.linalg.lstsq(b, s, rcond=None)[0]
        return (s - b @ coef).ravel()

    def fit(self, y, psi):
        raw = np.column_stack((y, psi))
        mean = raw.mean(axis=0)
        rms = np.sqrt(np.mean((raw - mean) ** 2, axis=0))
        s = (raw - mean) / rms
        spec = np.abs(np.fft.rfft(s * self.hann[:, None], self.nfft, axis=0)) ** 2
        f0 = peak(self.freqs, spec.sum(axis=1), *BAND)
        r = scipy.optimize.least_squares(self.residual, (2 * np.pi * f0, 0.0), args=(s,),
                                         method="lm", xtol=1e-10, ftol=1e-10)
        w, g = r.x
        coef = np.linalg.lstsq(self.basis(w, g), s, rcond=None)[0]
        amp = np.hypot(coef[0], coef[1]) * rms
        phase = np.arctan2(coef[1], coef[0])
        xi = math.degrees((phase[0] - phase[1]) % (2 * np.pi))
        return w / (2 * np.pi), g, amp[0] / amp[1], xi


def w_straight_tangent(lam, eta, xi_deg, tyre):
    """W / (a_m^2 C_f,alpha a) of the straight-tangent model, eq. 2.22 with V / w = lambda / 2 pi."""
    a, sigma, tp = tyre
    vw = lam / (2 * np.pi)
    x, y = eta * np.cos(np.radians(xi_deg)), eta * np.sin(np.radians(xi_deg))
    q = x * x + y * y + (sigma + a - tp) * x + (vw - sigma / vw * (tp + a)) * y - tp * (sigma + a)
    return -np.pi * vw / (vw * vw + sigma * sigma) * q / a


def run(rec_path, gear_path):
    time_name, tyre, chans = read_gear(gear_path)
    data = read_recording(rec_path)
    t = data["time" if rec_path.endswith(".mat") else time_name]
    fs = 1.0 / np.median(np.diff(t))
    rows, readings, v = [], [], None
    for name, c in chans.items():
        x = data[name] * SI[c["unit"]]
        if c["role"] == "acceleration":
            r = np.array([float(q) for q in c["position"].split()])
            n = np.array(AXES[c["axis"]] if c["axis"] in AXES
                         else [float(q) for q in c["axis"].split()], float)
            rows.append(np.concatenate((n, np.cross(r, n))))
            readings.append(x)
        elif c["role"] == "ground_speed":
            v = x
    a = np.array(rows)[:, [0, 1, 4, 5]]          # a_x, a_y, pitch, yaw
    acc = np.linalg.pinv(a) @ np.array(readings)  # (4, n)
    if not np.all(np.isfinite(acc)):
        raise SystemExit("reference_pipeline: the recording has gaps (not handled here)")
    y_c, psi = double_integrate(acc[[1, 3]], fs)
    ok = np.isfinite(v)
    v = np.interp(t, t[ok], v[ok])
    f_dom = dominant_frequency(y_c, psi, fs)
    wn, hn = int(round(WINDOW_CYCLES / f_dom * fs)), max(1, int(round(HOP_CYCLES / f_dom * fs)))
    fitter = WindowFit(wn, fs)
    out = []
    for i0 in range(0, len(t) - wn + 1, hn):
        sl = slice(i0, i0 + wn)
        f, g, eta, xi = fitter.fit(y_c[sl], psi[sl])
        vm = v[sl].mean()
        lam = vm / f
        out.append((0.5 * (t[i0] + t[i0 + wn - 1]), f, g, eta, xi, vm, lam,
                    w_straight_tangent(lam, eta, xi, tyre)))
    return np.array(out)


def main(argv):
    rec, gear = argv[1], argv[2]
    runs = int(argv[argv.index("--runs") + 1]) if "--runs" in argv else 1
    out = argv[argv.index("--out") + 1] if "--out" in argv else None
    times, cpu = [], []
    for _ in range(runs):
        t0, c0 = time.perf_counter(), time.process_time()
        res = run(rec, gear)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    if out:
        np.savetxt(out, res, delimiter=",", comments="",
                   header="t_mid_s,f_hz,growth_per_s,eta_m,xi_deg,v_mps,lambda_m,"
                          "W_straight_tangent")
    print("%.6f %d %.6f %.6f" % (statistics.median(times), len(res), min(times), min(cpu)))


if __name__ == "__main__":
    main(sys.argv)
