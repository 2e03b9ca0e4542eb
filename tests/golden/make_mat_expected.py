#!/usr/bin/python3
"""Expected values of the MAT-files in tests/data/mat, from SciPy and h5py.

The C tests (tests/ingest/test_mat_files.c) read every file with the MAT
reader and compare each numeric array with what this script found:

    /usr/bin/python3 tests/golden/make_mat_expected.py

writes tests/golden/mat/<file>.json for every tests/data/mat/<file>.mat that
is not a negative case, and (re)writes the SciPy-written recordings
tests/data/mat/savemat_recording_{v4,v5,v7}.mat. Each JSON file lists the
numeric arrays with their MATLAB path ("x", "s.f", "s(2).f", "c{3}"),
MATLAB class, dimensions, number of elements, the sum of the values in
column-major order (summed one by one in double precision, as the C test
does), and all values when there are at most 24 of them, else the first and
last 6. Non-finite numbers are written as the strings "nan", "inf", "-inf".

v4 and v5 files are read with scipy.io.loadmat(mat_dtype=True), v7.3
(HDF5) files with h5py following MATLAB's HDF5 conventions (MATLAB_class,
MATLAB_empty, object references for cells and struct arrays).

    /usr/bin/python3 tests/golden/make_mat_expected.py --dump IN.mat OUT.json

writes every numeric array of IN.mat with all its values, and every char
array as text, as SciPy's loadmat reads them: the writer test uses it to
check that SciPy reads what ingest_write_mat writes.
"""
import json
import os
import sys
import warnings

import numpy as np
import scipy.io
import scipy.sparse
from scipy.io.matlab import MatlabFunction, MatlabObject, MatlabOpaque

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data", "mat")
OUT = os.path.join(HERE, "mat")

# Files that must fail to read (the C test checks their messages).
NEGATIVE = {"scipy_corrupted_zlib_checksum.mat", "scipy_corrupted_zlib_data.mat",
            "scipy_malformed1.mat", "scipy_bad_miuint32.mat",
            "scipy_miuint32_for_miint32.mat"}  # uint32 dimensions: matio cannot
MAX_ALL = 24
HEAD = 6

CLASS_OF_DTYPE = {
    "float64": "double", "float32": "single", "int8": "int8", "uint8": "uint8",
    "int16": "int16", "uint16": "uint16", "int32": "int32", "uint32": "uint32",
    "int64": "int64", "uint64": "uint64", "bool": "logical",
}


def num(x):
    x = float(x)
    if np.isnan(x):
        return "nan"
    if np.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


class Listing:
    def __init__(self, full=False):
        self.full = full
        self.arrays = []
        self.text = {}

    def numeric(self, name, cls, dims, values):
        """values: the elements in MATLAB (column-major) order."""
        vals = [float(v) for v in np.asarray(values, dtype=np.float64).ravel()]
        total = 0.0
        for v in vals:
            total += v
        e = {"name": name, "class": cls, "dims": [int(d) for d in dims], "n": len(vals),
             "sum": num(total)}
        if self.full or len(vals) <= MAX_ALL:
            e["values"] = [num(v) for v in vals]
        else:
            e["head"] = [num(v) for v in vals[:HEAD]]
            e["tail"] = [num(v) for v in vals[-HEAD:]]
        self.arrays.append(e)


# ------------------------------------------------------------ v4 / v5 --

def walk_loadmat(ls, name, obj, raw, v4):
    """obj from loadmat(mat_dtype=True) (MATLAB classes), raw the same item
    from loadmat(mat_dtype=False), which keeps complex values complex."""
    if scipy.sparse.issparse(obj):
        return
    if isinstance(obj, (MatlabObject, MatlabFunction, MatlabOpaque)):
        return
    if not isinstance(obj, np.ndarray):
        return
    if obj.dtype.names is not None:  # struct (array)
        flat, rflat = obj.ravel(order="F"), raw.ravel(order="F")
        for e, rec in enumerate(flat):
            for f in obj.dtype.names:
                sub = f"{name}.{f}" if flat.size == 1 else f"{name}({e + 1}).{f}"
                walk_loadmat(ls, sub, rec[f], rflat[e][f], v4)
        return
    if obj.dtype == object:  # cell
        for e, (item, ritem) in enumerate(zip(obj.ravel(order="F"), raw.ravel(order="F"))):
            walk_loadmat(ls, f"{name}{{{e + 1}}}", item, ritem, v4)
        return
    if obj.dtype.kind in "US":
        if obj.size == 0:
            ls.text[name] = ""
        else:
            ls.text[name] = "".join(str(x) for x in obj.ravel(order="F"))
        return
    if obj.dtype.kind == "c" or np.asarray(raw).dtype.kind == "c":
        return
    cls = "double" if v4 else CLASS_OF_DTYPE[str(obj.dtype.newbyteorder("="))]
    ls.numeric(name, cls, obj.shape, obj.ravel(order="F"))


def list_loadmat(path, full=False):
    ls = Listing(full)
    v4 = scipy.io.matlab.matfile_version(path)[0] == 0
    # MATLAB's 16-bit char data are UTF-16 code units.
    extra = {} if v4 else {"uint16_codec": "utf-16"}
    opts = dict(squeeze_me=False, struct_as_record=True, **extra)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", np.ComplexWarning)  # mat_dtype drops imaginary parts
        d = scipy.io.loadmat(path, mat_dtype=True, **opts)
    raw = scipy.io.loadmat(path, mat_dtype=False, **opts)
    for name, obj in d.items():
        if name.startswith("__"):
            continue
        walk_loadmat(ls, name, obj, raw[name], v4)
    return ls


# ---------------------------------------------------------------- v7.3 --

def walk_h5(ls, f, name, obj):
    import h5py
    cls = obj.attrs.get("MATLAB_class", b"")
    cls = cls.decode() if isinstance(cls, bytes) else str(cls)
    if isinstance(obj, h5py.Group):
        if "MATLAB_sparse" in obj.attrs or cls != "struct":
            return  # sparse, function handle, object
        if "MATLAB_fields" in obj.attrs:
            fields = [b"".join(x).decode() for x in obj.attrs["MATLAB_fields"]]
        else:
            fields = list(obj.keys())
        members = [obj[k] for k in fields if k in obj]
        is_array = members and all(isinstance(m, h5py.Dataset) and
                                   m.dtype == h5py.ref_dtype and
                                   "MATLAB_class" not in m.attrs for m in members)
        if not is_array:
            for k in fields:
                if k in obj:
                    walk_h5(ls, f, f"{name}.{k}", obj[k])
            return
        refs = {k: np.array(obj[k]).ravel(order="C") for k in fields if k in obj}
        count = len(next(iter(refs.values())))
        for e in range(count):
            for k in fields:
                if k in refs:
                    sub = f"{name}.{k}" if count == 1 else f"{name}({e + 1}).{k}"
                    walk_h5(ls, f, sub, f[refs[k][e]])
        return
    if obj.attrs.get("MATLAB_empty", 0):
        dims = [int(x) for x in np.array(obj).ravel()]
        if cls == "char":
            ls.text[name] = ""
        elif cls in CLASS_OF_DTYPE.values():
            ls.numeric(name, cls, dims, [])
        return
    if cls == "cell":
        for e, ref in enumerate(np.array(obj).ravel(order="C")):
            walk_h5(ls, f, f"{name}{{{e + 1}}}", f[ref])
        return
    if cls == "char":
        codes = np.array(obj).ravel(order="C")
        ls.text[name] = "".join(chr(c) for c in codes)
        return
    if obj.dtype.names is not None or cls not in CLASS_OF_DTYPE.values():
        return  # complex (compound real/imag), objects, function handles
    arr = np.array(obj)
    ls.numeric(name, cls, list(reversed(arr.shape)), arr.ravel(order="C"))


def list_h5(path, full=False):
    import h5py
    ls = Listing(full)
    with h5py.File(path, "r") as f:
        for name in f.keys():
            if name.startswith("#"):
                continue
            walk_h5(ls, f, name, f[name])
    return ls


def is_hdf5(path):
    with open(path, "rb") as fp:
        fp.seek(512)
        return fp.read(8) == b"\x89HDF\r\n\x1a\n"


def listing(path, full=False):
    return list_h5(path, full) if is_hdf5(path) else list_loadmat(path, full)


# ------------------------------------------------- SciPy-written files --

def write_scipy_recordings():
    """Recordings as SciPy users write them: time + channels + units."""
    n = 200
    t = np.arange(n) / 512.0
    rec = {
        "time": t.reshape(-1, 1),
        "ACC_JD_Y": (0.3 * np.sin(2 * np.pi * 12.5 * t)).reshape(-1, 1),
        "PSI": (0.01 * np.cos(2 * np.pi * 12.5 * t)).reshape(1, -1),  # row vector
        "COUNTS": (np.arange(n, dtype=np.int16) - 100).reshape(-1, 1),
        "units": {"ACC_JD_Y": "g", "PSI": "rad", "COUNTS": "1"},
    }
    scipy.io.savemat(os.path.join(DATA, "savemat_recording_v5.mat"), rec, format="5")
    scipy.io.savemat(os.path.join(DATA, "savemat_recording_v7.mat"), rec, format="5",
                     do_compression=True)
    v4 = {k: np.asarray(v, dtype=np.float64) for k, v in rec.items() if k != "units"}
    scipy.io.savemat(os.path.join(DATA, "savemat_recording_v4.mat"), v4, format="4")


def to_json(ls, source):
    return {"source": source, "arrays": ls.arrays, "text": ls.text}


def main(argv):
    if len(argv) == 4 and argv[1] == "--dump":
        ls = listing(argv[2], full=True)
        with open(argv[3], "w") as fp:
            json.dump(to_json(ls, os.path.basename(argv[2])), fp)
        return 0
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    write_scipy_recordings()
    os.makedirs(OUT, exist_ok=True)
    for name in sorted(os.listdir(DATA)):
        if not name.endswith(".mat") or name in NEGATIVE:
            continue
        ls = listing(os.path.join(DATA, name))
        with open(os.path.join(OUT, name[:-4] + ".json"), "w") as fp:
            json.dump(to_json(ls, name), fp, indent=0)
            fp.write("\n")
        print(f"{name}: {len(ls.arrays)} numeric arrays")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
