#!/usr/bin/python3
"""Cross-checks railmodal artifacts with h5py and scipy (tests/common/python_interop_test.cpp).

    h5py_interop.py check FILE   verify a file the C++ ArtifactWriter wrote
    h5py_interop.py write FILE   write a file the C++ ArtifactReader must read

The expected contents are the closed forms below, mirrored in the C++ test.
Exit status 0 if every check passes, 1 with the failed checks on stderr.
"""
import json
import sys

import h5py
import numpy as np
import scipy.sparse


def dense():
    """3 x 4, entry (i, j) = 10 i + j: a transposed read cannot pass."""
    return np.array([[10.0 * i + j for j in range(4)] for i in range(3)])


def complex_matrix():
    """2 x 3, entry (i, j) = (i + 1) + 1j (j - 1)."""
    return np.array([[(i + 1) + 1j * (j - 1) for j in range(3)] for i in range(2)])


def sparse():
    """5 x 4 with an empty column and duplicate-free sorted rows."""
    rows = [0, 4, 1, 2, 4]
    cols = [0, 0, 1, 3, 3]
    values = [-2.0, 1.5, 3.0, 1e-9, 7.0]
    return scipy.sparse.csc_matrix((values, (rows, cols)), shape=(5, 4))


def compressed():
    """40 x 70, entry (i, j) = i - 0.5 j."""
    return np.array([[i - 0.5 * j for j in range(70)] for i in range(40)])


failures = []


def expect(condition, what):
    if not condition:
        failures.append(what)


def check(path):
    with h5py.File(path, "r") as f:
        expect(f.attrs["schema"] == "railmodal.test", "schema attribute reads as str 'railmodal.test'")
        expect(int(f.attrs["schema_version"]) == 1, "schema_version == 1")
        expect(json.loads(f.attrs["parameters"]) == {"modes": 40}, "parameters JSON")
        expect(json.loads(f.attrs["inputs"]) == [], "inputs JSON")
        expect(f["dense"].shape == (3, 4), "dense shape (rows, cols)")
        expect(np.array_equal(f["dense"][...], dense()), "dense values row-major")
        expect(f["dense"].attrs["units"] == "N/m", "units attribute reads as str")
        expect(f["complex"].dtype == np.complex128, "complex reads as complex128")
        expect(np.array_equal(f["complex"][...], complex_matrix()), "complex values")
        g = f["sparse"]
        csc = scipy.sparse.csc_matrix((g["data"][...], g["indices"][...], g["indptr"][...]), shape=tuple(g["shape"][...]))
        expect(g["indices"].dtype == np.int64 and g["indptr"].dtype == np.int64, "CSC indices int64")
        expect(np.array_equal(csc.toarray(), sparse().toarray()), "CSC values")
        expect(g.attrs["units"] == "kg", "units on the sparse group")
        expect(f["ids"].dtype == np.int64 and list(f["ids"][...]) == [3, -1, 7], "int64 index vector")
        expect(f["scalar"].shape == () and f["scalar"][()] == 2.5, "0-d scalar")
        expect(f["shapes"].compression == "gzip" and f["shapes"].shuffle, "shapes deflated and shuffled")
        expect(np.array_equal(f["shapes"][...], compressed()), "compressed values")
        expect(f.attrs["length"] == 42.0 and f.attrs["n_dofs"] == 202, "numeric root attributes")


def write(path):
    with h5py.File(path, "w") as f:
        f.attrs["schema"] = "railmodal.test"
        f.attrs["schema_version"] = 1
        f.attrs["created_by"] = "h5py_interop.py"
        f.attrs["parameters"] = json.dumps({"modes": 40})
        f.attrs["inputs"] = json.dumps([])
        f.attrs["fixed"] = np.bytes_("fixed-length text")
        f["dense"] = dense()
        f["complex"] = complex_matrix()
        s = sparse()
        g = f.create_group("sparse")
        g["data"] = s.data
        g["indices"] = s.indices  # int32, as scipy stores them
        g["indptr"] = s.indptr
        g["shape"] = np.array(s.shape)
        f["ids"] = np.array([3, -1, 7], dtype=np.int32)
        f["scalar"] = 2.5
        f.create_dataset("shapes", data=compressed(), chunks=(8, 16), compression="gzip")


if __name__ == "__main__":
    {"check": check, "write": write}[sys.argv[1]](sys.argv[2])
    for failure in failures:
        print("h5py_interop.py: failed: " + failure, file=sys.stderr)
    sys.exit(1 if failures else 0)
