"""Opening railmodal artifacts from the pipeline scripts (docs/artifacts.md): one place that refuses a missing
or unreadable file and one of another schema, naming the file, with a non-zero exit; and reading their sparse
matrices."""
import os

import h5py
import scipy.sparse as sparse


def open_artifact(path, schema):
    """The HDF5 file at `path` opened for reading if it is a `schema` artifact; SystemExit otherwise."""
    if not os.path.isfile(path):
        raise SystemExit(f"{path}: missing (a {schema} artifact expected)")
    try:
        f = h5py.File(path, "r")
    except OSError as error:
        raise SystemExit(f"{path}: not a readable {schema} artifact ({error})")
    if f.attrs.get("schema") != schema:
        f.close()
        raise SystemExit(f"{path}: not a {schema} artifact")
    return f


def read_sparse(f, name):
    """The sparse matrix stored as the CSC group `name` of the open artifact `f` (docs/artifacts.md)."""
    try:
        g = f[name]
        return sparse.csc_matrix((g["data"][()], g["indices"][()], g["indptr"][()]), shape=tuple(g["shape"][()]))
    except KeyError as error:
        raise SystemExit(f"{f.filename}: no sparse matrix {name} ({error})")
