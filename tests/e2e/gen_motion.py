#!/usr/bin/python3
"""gen_motion.py OUT.csv [options] - writes a motion file (the CSV of
`shimmy motion`, identify/motion_io.c) with a closed-form oscillation at
road level, for the comparison tests (tests/e2e/test_compare.sh):

    psi(t) = A e(t - onset) sin(2 pi f (t - onset))
    y_c(t) = eta A e(t - onset) sin(2 pi f (t - onset) + xi)

plus white noise (seeded), constant ground speed V, every sample valid.
The envelope e(tau) is 0 before the onset, a raised-cosine ramp to 0.2 over
0.3 s, exponential growth to 1 over --grow seconds, then a decay at --decay
1/s (the same shape as tests/identify/test_compare.c), so a simulated side
can be written with a known start-time shift, frequency factor, eta factor,
xi offset and sample rate against a measured one.

Options (defaults in brackets): --rate HZ [1024] --t0 S [0] --duration S [15]
--onset S [5] --f HZ [13] --eta M [0.45] --xi DEG [220] --amp DEG [1]
--v MPS [57] --noise DEG [0.002] --grow S [2] --decay 1/S [2] --seed N [1]
"""
import argparse
import math
import random


def envelope(tau, grow, decay):
    if tau <= 0.0:
        return 0.0
    if tau < 0.3:
        return 0.1 * (1.0 - math.cos(math.pi * tau / 0.3))
    if tau < 0.3 + grow:
        return 0.2 * math.exp(math.log(5.0) / grow * (tau - 0.3))
    return math.exp(-decay * (tau - 0.3 - grow))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    for name, default in (("rate", 1024.0), ("t0", 0.0), ("duration", 15.0), ("onset", 5.0),
                          ("f", 13.0), ("eta", 0.45), ("xi", 220.0), ("amp", 1.0),
                          ("v", 57.0), ("noise", 0.002), ("grow", 2.0), ("decay", 2.0)):
        ap.add_argument("--" + name, type=float, default=default)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    n = int(a.duration * a.rate) + 1
    amp, noise, xi = math.radians(a.amp), math.radians(a.noise), math.radians(a.xi)
    valid = 1 | 2 | 8 | 16  # lateral, yaw, contact, reliable
    with open(a.out, "w") as fp:
        fp.write("# shimmy motion file, version 0.1.0\n")
        fp.write("# rate_hz: %r\n" % a.rate)
        fp.write("# source: tests/e2e/gen_motion.py (closed form, seed %d)\n" % a.seed)
        fp.write("# layout_kind: displacement\n")
        fp.write("# note: synthetic road-level motion: f %g Hz, eta %g m, xi %g deg, onset "
                 "%g s\n" % (a.f, a.eta, a.xi, a.onset))
        fp.write("time_s,y_axle_m,y_c_m,psi_deg,phi_deg,v_mps,valid\n")
        for i in range(n):
            t = a.t0 + i / a.rate
            tau = t - a.onset
            e = amp * envelope(tau, a.grow, a.decay)
            th = 2.0 * math.pi * a.f * tau
            psi = e * math.sin(th) + noise * rng.gauss(0.0, 1.0)
            y = a.eta * (e * math.sin(th + xi) + noise * rng.gauss(0.0, 1.0))
            fp.write("%.9f,%.9e,%.9e,%.9e,NaN,%g,%d\n" % (t, y, y, math.degrees(psi), a.v,
                                                          valid))


if __name__ == "__main__":
    main()
