#!/usr/bin/python3
"""Independent check of a railmodal.modes artifact against its railmodal.fe artifact with scipy (not the
tool's code): per mode the relative residual ||(K+Kw)phi - w^2 M phi|| / ||(K+Kw)phi|| and its double-precision
round-off floor eps || |K+Kw| |phi| || / ||(K+Kw)phi|| (an exact eigenvector evaluated in double cannot do
better), and the M-orthonormality max |Phi^T M Phi - I| (docs/validation.md, "Eigensolver cost").

Usage: /usr/bin/python3 tests/modal/check_modes.py rail.fe.h5 rail.modes.h5
"""
import sys

import h5py
import numpy as np
import scipy.sparse as sp


def read_csc(fe, name):
    group = fe["matrices/" + name]
    return sp.csc_matrix((group["data"][:], group["indices"][:], group["indptr"][:]),
                         shape=tuple(group["shape"][:]))


def main(fe_path, modes_path, block=250):
    with h5py.File(fe_path, "r") as fe, h5py.File(modes_path, "r") as modes:
        stiffness = read_csc(fe, "K") + read_csc(fe, "Kw")
        mass = read_csc(fe, "M")
        omega = modes["omega"][:]
        shapes = modes["shapes"]
        m = omega.size
        residual, floor = np.empty(m), np.empty(m)
        gram = np.zeros((m, m))
        blocks = [(b, min(b + block, m)) for b in range(0, m, block)]
        mass_shapes = {}
        for begin, end in blocks:  # column blocks: one block of shapes and M*shapes in memory at a time
            phi = shapes[:, begin:end]
            k_phi, m_phi = stiffness @ phi, mass @ phi
            norm = np.linalg.norm(k_phi, axis=0)
            residual[begin:end] = np.linalg.norm(k_phi - m_phi * omega[begin:end] ** 2, axis=0) / norm
            floor[begin:end] = np.finfo(float).eps * np.linalg.norm(abs(stiffness) @ abs(phi), axis=0) / norm
            for other_begin, other_end in blocks:
                if other_begin > begin:
                    break
                other = phi if other_begin == begin else shapes[:, other_begin:other_end]
                gram[other_begin:other_end, begin:end] = other.T @ m_phi
        orthonormality = np.abs(np.triu(gram) - np.eye(m)).max()
    worst = int(residual.argmax())
    print(f"{m} modes, {omega[0] / 2 / np.pi:.4f} to {omega[-1] / 2 / np.pi:.2f} Hz")
    print(f"relative residual: max {residual.max():.3e} (mode {worst + 1}, its round-off floor "
          f"{floor[worst]:.3e}), median {np.median(residual):.3e}; max residual / floor "
          f"{(residual / floor).max():.2f}")
    print(f"M-orthonormality: max |Phi^T M Phi - I| = {orthonormality:.3e}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
