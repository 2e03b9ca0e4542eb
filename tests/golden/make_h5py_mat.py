"""make_h5py_mat.py - MAT v7.3 files as h5py and hdf5storage write them (no
MATLAB needed), for tests/data/mat/: a 512-byte user block holding the MAT
header, then HDF5 written by h5py. The recording: `time` (512 x 1, 1024 Hz)
and `ACC_Y` = sin(2 pi 13.1 t), `ACC_X` = cos(2 pi 13.1 t) (both exact in
the file; the tests compare against these formulas).

  h5py_nullpad_v73.mat      MATLAB_class attributes as fixed-length NULLPAD
                            strings (h5py's np.bytes_ default, as hdf5storage
                            writes them), a struct group `info` with a
                            scalar `rate_hz`
  h5py_noclass_v73.mat      plain h5py datasets, no MATLAB_class at all
(MATLAB's own v7.3 with a function handle: tests/data/reliability/
mat-v73-function-handle-rejects-file.mat.)

Run: /usr/bin/python3 tests/golden/make_h5py_mat.py tests/data/mat
"""
import sys

import h5py
import numpy as np

OUT = sys.argv[1] if len(sys.argv) > 1 else "tests/data/mat"
N, FS, F = 512, 1024.0, 13.1
t = np.arange(N) / FS
acc_y = np.sin(2 * np.pi * F * t)
acc_x = np.cos(2 * np.pi * F * t)


def header(path):
    text = ("MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: "
            "Thu Jan  1 00:00:00 2026 HDF5 schema 1.00 .").encode()
    hdr = text.ljust(116, b" ") + b"\0" * 8 + b"\x00\x02" + b"IM"
    with open(path, "r+b") as f:
        f.write(hdr)


def nullpad(obj, cls):
    tid = h5py.h5t.C_S1.copy()
    tid.set_size(len(cls))
    tid.set_strpad(h5py.h5t.STR_NULLPAD)
    obj.attrs.create("MATLAB_class", np.bytes_(cls), dtype=h5py.Datatype(tid))


def column(f, name, x):  # MATLAB n x 1 is HDF5 1 x n
    return f.create_dataset(name, data=x.reshape(1, -1))


path = OUT + "/h5py_nullpad_v73.mat"
with h5py.File(path, "w", userblock_size=512, libver="earliest") as f:
    for name, x in (("time", t), ("ACC_Y", acc_y), ("ACC_X", acc_x)):
        nullpad(column(f, name, x), "double")
    g = f.create_group("info")
    nullpad(g, "struct")
    nullpad(g.create_dataset("rate_hz", data=np.array([[FS]])), "double")
header(path)

path = OUT + "/h5py_noclass_v73.mat"
with h5py.File(path, "w", userblock_size=512, libver="earliest") as f:
    for name, x in (("time", t), ("ACC_Y", acc_y), ("ACC_X", acc_x)):
        column(f, name, x)
header(path)
