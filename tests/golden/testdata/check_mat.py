#!/usr/bin/python3
"""check_mat.py CSV MAT [MAT...] - checks that MAT-files written by
`shimmy simulate` hold exactly the recording of the CSV file it wrote for the
same scenario and seed: SciPy's loadmat for v5 files, h5py for v7.3 (HDF5)
files. Every channel of the CSV must be a variable with bit-identical samples
(NaN where the CSV cell is empty), `time` must equal the CSV time column, and
`units.NAME` the unit in the CSV header. Exit status 0 when all hold; the
first failure is printed."""
import sys

import numpy as np


def read_csv(path):
    with open(path) as f:
        header = f.readline().rstrip("\n").split(",")
    cols = []
    for h in header:
        name, _, unit = h.partition(" [")
        cols.append((name, unit.rstrip("]")))
    data = np.genfromtxt(path, delimiter=",", skip_header=1, dtype=float,
                         missing_values="", filling_values=np.nan)
    return cols, data


def load_v5(path):
    import scipy.io
    m = scipy.io.loadmat(path, squeeze_me=True)
    units = m["units"]
    unit_of = {k: str(units[k].item()) if units[k].size else "" for k in units.dtype.names}
    return {k: np.asarray(v, dtype=float).ravel() for k, v in m.items()
            if not k.startswith("__") and k not in ("units", "source")}, unit_of


def load_v73(path):
    import h5py
    out, unit_of = {}, {}
    with h5py.File(path, "r") as f:
        for k in f.keys():
            if k in ("units", "source", "#refs#"):
                continue
            out[k] = np.asarray(f[k], dtype=float).ravel()
        for k in f["units"].keys():
            raw = np.asarray(f["units"][k]).ravel()
            unit_of[k] = "" if f["units"][k].attrs.get("MATLAB_empty", 0) else \
                "".join(chr(c) for c in raw)
    return out, unit_of


def check(csv_path, mat_path):
    cols, data = read_csv(csv_path)
    with open(mat_path, "rb") as f:
        head = f.read(128)
    v73 = head.startswith(b"MATLAB 7.3")
    variables, unit_of = (load_v73 if v73 else load_v5)(mat_path)
    for j, (name, unit) in enumerate(cols):
        key = "time" if j == 0 else name
        if key not in variables:
            return "%s: no variable %s" % (mat_path, key)
        got, want = variables[key], data[:, j]
        if got.shape != want.shape:
            return "%s: %s has %d samples, the CSV %d" % (mat_path, key, got.size, want.size)
        if not np.array_equal(np.isnan(got), np.isnan(want)):
            return "%s: %s: NaN samples differ" % (mat_path, key)
        ok = ~np.isnan(want)
        if not np.array_equal(got[ok], want[ok]):
            i = int(np.argmax(got[ok] != want[ok]))
            return "%s: %s: sample %d is %r, the CSV has %r" % (mat_path, key, i,
                                                                got[ok][i], want[ok][i])
        if j > 0 and unit_of.get(name) != unit:
            return "%s: units.%s is %r, the CSV says %r" % (mat_path, name,
                                                            unit_of.get(name), unit)
    print("%s (%s): %d channels x %d samples identical to %s"
          % (mat_path, "v7.3" if v73 else "v5", len(cols) - 1, data.shape[0], csv_path))
    return None


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    for mat_path in sys.argv[2:]:
        problem = check(sys.argv[1], mat_path)
        if problem:
            print(problem, file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
