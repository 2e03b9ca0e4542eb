#!/usr/bin/python3
"""make_golden.py - SciPy reference results for the dsp/ tests.

Writes tests/golden/dsp/*.bin from seeded inputs: every file holds both the
inputs and SciPy's outputs, so the C tests need no Python. Run from the
repository root:  /usr/bin/python3 tests/golden/make_golden.py

File format (little-endian): the line "SHIMMY-GOLDEN 1\n", comment lines
starting with '#', then records, each an ASCII line "@ NAME ROWS COLS\n"
followed by ROWS*COLS float64 values, row-major.
"""
import os
import sys

import numpy as np
import scipy
from scipy import integrate, signal

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "dsp")


class Golden:
    def __init__(self, name, comment):
        self.path = os.path.join(OUT, name)
        self.parts = [b"SHIMMY-GOLDEN 1\n",
                      ("# %s\n# scipy %s, numpy %s\n" % (comment, scipy.__version__,
                                                         np.__version__)).encode()]

    def add(self, name, a):
        a = np.asarray(a, dtype="<f8")
        if a.ndim == 0:
            a = a.reshape(1, 1)
        elif a.ndim == 1:
            a = a.reshape(1, -1)
        assert a.ndim == 2
        self.parts.append(("@ %s %d %d\n" % (name, a.shape[0], a.shape[1])).encode())
        self.parts.append(np.ascontiguousarray(a).tobytes())

    def write(self):
        with open(self.path, "wb") as f:
            f.write(b"".join(self.parts))
        print("wrote %s (%d bytes)" % (self.path, os.path.getsize(self.path)))


BTYPE = {"lowpass": 0, "highpass": 1, "bandpass": 2, "bandstop": 3}


def butter_cases():
    g = Golden("butter.bin", "scipy.signal.butter(N, Wn, btype, fs=fs, output='sos'); "
                             "meta = [order, type (0 lp 1 hp 2 bp 3 bs), f1, f2, fs]")
    cases = []
    for n in range(1, 11):
        cases.append((n, "lowpass", 25.0, 0.0, 1000.0))
        cases.append((n, "highpass", 0.5, 0.0, 2048.0))
    for n in (1, 2, 3, 5, 10):
        cases.append((n, "lowpass", 440.0, 0.0, 1000.0))   # near Nyquist
        cases.append((n, "highpass", 1.0, 0.0, 1000.0))
    for n in (1, 2, 3, 4, 5, 8, 10):
        cases.append((n, "bandpass", 8.0, 20.0, 256.0))
    for n in (2, 3, 6):
        cases.append((n, "bandpass", 100.0, 300.0, 1000.0))  # wide, centre near fs/4
    for n in (1, 2, 3, 4, 7, 10):
        cases.append((n, "bandstop", 45.0, 55.0, 500.0))
    for i, (n, bt, f1, f2, fs) in enumerate(cases):
        wn = f1 if bt in ("lowpass", "highpass") else [f1, f2]
        sos = signal.butter(n, wn, bt, fs=fs, output="sos")
        g.add("meta%d" % i, [n, BTYPE[bt], f1, f2, fs])
        g.add("sos%d" % i, sos)
    g.add("count", [len(cases)])
    g.write()


def filter_cases(rng):
    # Causal: a 4th-order low-pass with and without initial conditions.
    g = Golden("sosfilt.bin", "scipy.signal.sosfilt(sos, x[, zi]) and sosfilt_zi")
    n = 800
    t = np.arange(n) / 500.0
    x = np.sin(2 * np.pi * 7 * t) + 0.3 * rng.standard_normal(n) + 1.5
    for name, sos in (("lp4", signal.butter(4, 40.0, "lowpass", fs=500.0, output="sos")),
                      ("hp3", signal.butter(3, 5.0, "highpass", fs=500.0, output="sos"))):
        zi0 = rng.standard_normal((sos.shape[0], 2))
        g.add(name + "_sos", sos)
        g.add(name + "_zi0", zi0)
        g.add(name + "_y_rest", signal.sosfilt(sos, x))
        y, zf = signal.sosfilt(sos, x, zi=zi0)
        g.add(name + "_y_zi", y)
        g.add(name + "_zf", zf)
        g.add(name + "_ss_zi", signal.sosfilt_zi(sos))
    g.add("x", x)
    g.write()

    # Zero-phase: several channels (not a multiple of 4) with offset, drift,
    # a low-frequency and a shimmy-band component and noise.
    g = Golden("sosfiltfilt.bin", "scipy.signal.sosfiltfilt(sos, x, axis=-1) with its defaults "
                                  "(padtype='odd', padlen=3*ntaps); x has 5 channels")
    fs, n, nch = 200.0, 1200, 5
    t = np.arange(n) / fs
    x = np.empty((nch, n))
    for c in range(nch):
        x[c] = (rng.uniform(-2, 2) + rng.uniform(-0.5, 0.5) * t
                + np.sin(2 * np.pi * (0.3 + 0.1 * c) * t + c)
                + 0.5 * np.sin(2 * np.pi * 13.0 * t + 0.7 * c)
                + 0.2 * rng.standard_normal(n))
    g.add("x", x)
    g.add("fs", fs)
    filt = (("hp4", signal.butter(4, 2.0, "highpass", fs=fs, output="sos")),
            ("lp3", signal.butter(3, 20.0, "lowpass", fs=fs, output="sos")),
            ("bp2", signal.butter(2, [10.0, 16.0], "bandpass", fs=fs, output="sos")))
    for name, sos in filt:
        g.add(name + "_sos", sos)
        g.add(name + "_y", signal.sosfiltfilt(sos, x, axis=-1))
    g.add("hp4_pad0_y", signal.sosfiltfilt(filt[0][1], x[:2], axis=-1, padlen=0))
    g.add("hp4_pad50_y", signal.sosfiltfilt(filt[0][1], x[:2], axis=-1, padlen=50))
    g.write()


def spectra_cases(rng):
    g = Golden("spectra.bin", "scipy.signal.welch (hann, default noverlap, density) and "
                              "spectrogram (mode='psd')")
    fs = 512.0
    n = 4096
    t = np.arange(n) / fs
    x = (2.0 * np.sin(2 * np.pi * 13.0 * t) + 0.5 * np.sin(2 * np.pi * 60.25 * t + 1)
         + rng.standard_normal(n) + 3.0)
    g.add("x", x)
    g.add("fs", fs)
    f, p = signal.welch(x, fs, nperseg=256)
    g.add("welch256_f", f)
    g.add("welch256_p", p)
    f, p = signal.welch(x, fs, nperseg=101, noverlap=30)
    g.add("welch101_f", f)
    g.add("welch101_p", p)
    xs = x[:2048]
    f, tt, s = signal.spectrogram(xs, fs, window="hann", nperseg=128, noverlap=64,
                                  mode="psd")
    g.add("spec_hann_f", f)
    g.add("spec_hann_t", tt)
    g.add("spec_hann_s", s)
    w = signal.get_window(("tukey", 0.25), 128)
    f, tt, s = signal.spectrogram(xs, fs, nperseg=128, mode="psd")  # defaults
    g.add("spec_tukey_w", w)
    g.add("spec_tukey_t", tt)
    g.add("spec_tukey_s", s)
    g.write()

    g = Golden("hilbert.bin", "scipy.signal.hilbert(x[, N]); amp = abs, phase = "
                              "numpy.unwrap(numpy.angle(z))")
    for name, n, nfft in (("even", 1000, None), ("odd", 999, None), ("pad", 1000, 1024)):
        fsh = 1000.0
        t = np.arange(n) / fsh
        env = 1.0 + 0.5 * np.sin(2 * np.pi * 0.8 * t)
        x = env * np.cos(2 * np.pi * (40.0 * t + 30.0 * t * t)) + 0.05 * rng.standard_normal(n)
        z = signal.hilbert(x) if nfft is None else signal.hilbert(x, N=nfft)[:n]
        g.add(name + "_x", x)
        g.add(name + "_nfft", 0 if nfft is None else nfft)
        g.add(name + "_re", z.real)
        g.add(name + "_im", z.imag)
        g.add(name + "_amp", np.abs(z))
        g.add(name + "_phase", np.unwrap(np.angle(z)))
    g.write()


def resample_cases(rng):
    g = Golden("resample.bin", "scipy.signal.resample_poly(x, up, down) with defaults "
                               "(window=('kaiser', 5.0), padtype='constant')")
    n = 500
    t = np.arange(n) / 500.0
    x = np.sin(2 * np.pi * 11 * t) + 0.4 * np.cos(2 * np.pi * 47 * t) + 0.1 * rng.standard_normal(n) + 0.8
    g.add("x", x)
    cases = ((3, 2), (2, 3), (1, 4), (5, 1), (160, 147), (256, 125), (6, 4), (7, 7))
    for i, (up, down) in enumerate(cases):
        g.add("ud%d" % i, [up, down])
        g.add("y%d" % i, signal.resample_poly(x, up, down))
    g.add("count", [len(cases)])
    g.write()

    g = Golden("integrate.bin", "scipy.integrate.cumulative_trapezoid(x, dx=dt, initial=0)")
    x = np.cos(np.linspace(0, 20, 600)) + 0.2 * rng.standard_normal(600)
    g.add("x", x)
    g.add("dt", 0.01)
    g.add("y", integrate.cumulative_trapezoid(x, dx=0.01, initial=0))
    g.write()


def main():
    os.makedirs(OUT, exist_ok=True)
    rng = np.random.default_rng(20000228)
    butter_cases()
    filter_cases(rng)
    spectra_cases(rng)
    resample_cases(rng)
    total = sum(os.path.getsize(os.path.join(OUT, f)) for f in os.listdir(OUT))
    print("total %d bytes" % total)
    return 0


if __name__ == "__main__":
    sys.exit(main())
