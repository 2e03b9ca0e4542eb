"""make_many_events.py COPIES T0 T1 OUT - a recording with many shimmy events:
rows of testdata/flight228.csv with T0 <= time < T1, repeated COPIES times
end to end (times shifted by (T1 - T0) per copy; the samples are the same).
flight228 has two events (15.4-17.9 s shimmy, 19.3-20.1 s damped)."""
import sys

copies, t0, t1, out = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
with open("testdata/flight228.csv") as f:
    header = f.readline()
    rows = []
    for line in f:
        t, rest = line.split(",", 1)
        if t0 <= float(t) < t1:
            rows.append((float(t), rest))
span = t1 - t0
with open(out, "w") as f:
    f.write(header)
    for k in range(copies):
        for t, rest in rows:
            f.write("%.17g,%s" % (t + k * span, rest))
