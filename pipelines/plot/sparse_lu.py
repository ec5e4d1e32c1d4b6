"""Complex sparse LU factorisations for the pipeline scripts: UMFPACK (SuiteSparse, the library the C++ stages
link; libsuitesparse-dev) through ctypes, with METIS ordering, its symbolic analysis made once for a pattern and
reused for every matrix of that pattern (one numeric factorisation per frequency).

Why not scipy's splu: SuperLU with its COLAMD ordering took 136 s and 134 M entries in L + U for one
factorisation of the quick rail's 34 752-DOF frequency-domain matrix; UMFPACK with METIS 13 s and 41 M."""
import ctypes

import numpy as np
import scipy.sparse as sparse

_CONTROL, _INFO = 20, 90  # UMFPACK_CONTROL, UMFPACK_INFO (umfpack.h)
_ORDERING, _ORDERING_METIS = 10, 3  # Control[UMFPACK_ORDERING], UMFPACK_ORDERING_METIS
_STRATEGY, _STRATEGY_SYMMETRIC = 5, 3  # Control[UMFPACK_STRATEGY], UMFPACK_STRATEGY_SYMMETRIC
_SOLVE_A = 0  # UMFPACK_A: solve A x = b
_LONG, _VOID = ctypes.c_long, ctypes.c_void_p
_P_LONG, _P_DOUBLE, _P_VOID = ctypes.POINTER(ctypes.c_long), ctypes.POINTER(ctypes.c_double), ctypes.POINTER(_VOID)


def _library():
    try:
        lib = ctypes.CDLL("libumfpack.so.5")
    except OSError as error:
        raise SystemExit(f"UMFPACK not found ({error}); install libsuitesparse-dev")
    # The zl interface: complex entries, SuiteSparse_long (long on Linux) indices; a NULL imaginary array
    # means the real one holds interleaved (re, im) pairs, numpy's complex128 layout.
    lib.umfpack_zl_defaults.argtypes = [_P_DOUBLE]
    lib.umfpack_zl_symbolic.argtypes = [_LONG, _LONG, _P_LONG, _P_LONG, _P_DOUBLE, _P_DOUBLE, _P_VOID,
                                        _P_DOUBLE, _P_DOUBLE]
    lib.umfpack_zl_numeric.argtypes = [_P_LONG, _P_LONG, _P_DOUBLE, _P_DOUBLE, _VOID, _P_VOID, _P_DOUBLE,
                                       _P_DOUBLE]
    lib.umfpack_zl_solve.argtypes = [_LONG, _P_LONG, _P_LONG, _P_DOUBLE, _P_DOUBLE, _P_DOUBLE, _P_DOUBLE,
                                     _P_DOUBLE, _P_DOUBLE, _VOID, _P_DOUBLE, _P_DOUBLE]
    lib.umfpack_zl_free_symbolic.argtypes = [_P_VOID]
    lib.umfpack_zl_free_numeric.argtypes = [_P_VOID]
    for name in ["symbolic", "numeric", "solve"]:
        getattr(lib, "umfpack_zl_" + name).restype = _LONG
    return lib


def _doubles(a):
    return a.ctypes.data_as(_P_DOUBLE)


def _longs(a):
    return a.ctypes.data_as(_P_LONG)


class FixedPattern:
    """The union sparsity pattern of a few square matrices, each scattered into it once, so that any linear
    combination Σ c_k A_k is a value array on the same CSC pattern (no entry dropped when a combination
    cancels: UMFPACK's symbolic analysis of the pattern holds for all of them)."""

    def __init__(self, matrices):
        matrices = [sparse.csc_matrix(a) for a in matrices]
        for a in matrices:
            a.eliminate_zeros()
            a.sort_indices()
        union = sum(abs(a) for a in matrices).tocsc()
        union.eliminate_zeros()
        union.sort_indices()
        n = union.shape[0]
        self.shape = union.shape
        self.indptr = union.indptr.astype(np.int64)
        self.indices = union.indices.astype(np.int64)
        keys = np.repeat(np.arange(n, dtype=np.int64), np.diff(union.indptr)) * n + self.indices
        self._parts = []
        for a in matrices:
            own = np.repeat(np.arange(n, dtype=np.int64), np.diff(a.indptr)) * n + a.indices
            self._parts.append((np.searchsorted(keys, own), a.data))

    def values(self, coefficients):
        """The data of Σ c_k A_k on the pattern (complex)."""
        data = np.zeros(self.indices.size, complex)
        for (where, entries), c in zip(self._parts, coefficients):
            data[where] += c * entries
        return data


class ComplexLU:
    """Numeric factorisations of complex matrices on one FixedPattern: factorise(data), then solve(b). The
    symbolic analysis is made on the first matrix factorised (its values too: UMFPACK's pivot preferences use
    them) and kept for the others."""

    def __init__(self, pattern):
        self._lib = _library()
        self._pattern = pattern
        self._control = np.zeros(_CONTROL)
        self._info = np.zeros(_INFO)
        self._lib.umfpack_zl_defaults(_doubles(self._control))
        # The FE operators are structurally symmetric with a non-zero diagonal: the symmetric strategy (an
        # ordering of A + Aᵀ, diagonal pivots preferred) on METIS's nested dissection. Left to choose from
        # values, UMFPACK took the unsymmetric strategy and twice the fill on the quick rail.
        self._control[_STRATEGY] = _STRATEGY_SYMMETRIC
        self._control[_ORDERING] = _ORDERING_METIS
        self._symbolic, self._numeric = _VOID(), _VOID()

    def _analyse(self):
        p = self._pattern
        self._check(self._lib.umfpack_zl_symbolic(p.shape[0], p.shape[1], _longs(p.indptr), _longs(p.indices),
                                                  _doubles(self._data.view(np.float64)), None,
                                                  ctypes.byref(self._symbolic), _doubles(self._control),
                                                  _doubles(self._info)), "symbolic analysis")

    def factor_entries(self):
        """Entries of L + U (UMFPACK_LNZ + UMFPACK_UNZ, both with the diagonal) of the last factorisation."""
        return int(self._info[43] + self._info[44])

    def _check(self, status, what):
        # UMFPACK_OK is 0; a positive status is a warning (1: singular matrix), a negative one an error.
        if status != 0:
            raise SystemExit(f"UMFPACK {what} failed with status {status}")

    def factorise(self, data):
        if self._numeric:
            self._lib.umfpack_zl_free_numeric(ctypes.byref(self._numeric))
        self._data = np.ascontiguousarray(data, complex)
        if not self._symbolic:
            self._analyse()
        p = self._pattern
        self._check(self._lib.umfpack_zl_numeric(_longs(p.indptr), _longs(p.indices),
                                                 _doubles(self._data.view(np.float64)), None, self._symbolic,
                                                 ctypes.byref(self._numeric), _doubles(self._control),
                                                 _doubles(self._info)), "numeric factorisation")

    def solve(self, b):
        b = np.ascontiguousarray(b, complex)
        x = np.zeros_like(b)
        p = self._pattern
        self._check(self._lib.umfpack_zl_solve(_SOLVE_A, _longs(p.indptr), _longs(p.indices),
                                               _doubles(self._data.view(np.float64)), None,
                                               _doubles(x.view(np.float64)), None, _doubles(b.view(np.float64)),
                                               None, self._numeric, _doubles(self._control),
                                               _doubles(self._info)), "solve")
        return x

    def close(self):
        if self._numeric:
            self._lib.umfpack_zl_free_numeric(ctypes.byref(self._numeric))
        if self._symbolic:
            self._lib.umfpack_zl_free_symbolic(ctypes.byref(self._symbolic))

    def __enter__(self):
        return self

    def __exit__(self, *exception):
        self.close()
