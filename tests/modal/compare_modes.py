#!/usr/bin/python3
"""Two railmodal.modes artifacts of one railmodal.fe model compared as tests/modal/mpi_eigs_test.cpp does (e.g.
bin/mpi/railmodal-eigs against bin/railmodal-eigs): ω per mode and per cluster mean (neighbours within 1e-8
relative are one cluster), and per cluster the largest principal angle sin θ = ||(I - P_a) Φ_b||_M against its
Davis-Kahan bound (ρ_a + ρ_b) / relative gap to the nearest other mode, ρ the relative residuals (eq. 2.7a).

Usage: /usr/bin/python3 tests/modal/compare_modes.py rail.fe.h5 a.modes.h5 b.modes.h5
"""
import sys

import h5py
import numpy as np
import scipy.sparse as sp

CLUSTER_WIDTH = 1e-8


def read_csc(fe, name):
    group = fe["matrices/" + name]
    return sp.csc_matrix((group["data"][:], group["indices"][:], group["indptr"][:]),
                         shape=tuple(group["shape"][:]))


def residuals(stiffness, mass, omega, shapes):
    k_phi = stiffness @ shapes
    return np.linalg.norm(k_phi - (mass @ shapes) * omega**2, axis=0) / np.linalg.norm(k_phi, axis=0)


def main(fe_path, a_path, b_path):
    with h5py.File(fe_path, "r") as fe, h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        base = a.attrs.get("base", "attached")  # the modes' pencil: K + Kw, or K for a free base
        base = base.decode() if isinstance(base, bytes) else str(base)
        stiffness = read_csc(fe, "K") if base == "free" else read_csc(fe, "K") + read_csc(fe, "Kw")
        mass = read_csc(fe, "M")
        omega_a, omega_b = a["omega"][:], b["omega"][:]
        if omega_a.size != omega_b.size:
            raise SystemExit(f"{omega_a.size} modes in {a_path}, {omega_b.size} in {b_path}")
        shapes_a, shapes_b = a["shapes"][:], b["shapes"][:]
    rho_a = residuals(stiffness, mass, omega_a, shapes_a)
    rho_b = residuals(stiffness, mass, omega_b, shapes_b)
    m = omega_a.size
    worst = {"omega": (0.0, 0), "mean": (0.0, 0), "sine": (0.0, 0), "ratio": (0.0, 0)}
    first = 0
    while first < m:
        end = first + 1
        while end < m and omega_a[end] - omega_a[end - 1] <= CLUSTER_WIDTH * omega_a[end]:
            end += 1
        cluster = slice(first, end)
        mean = abs(omega_b[cluster].mean() - omega_a[cluster].mean()) / omega_a[cluster].mean()
        each = np.max(np.abs(omega_b[cluster] - omega_a[cluster]) / omega_a[cluster])
        basis_a, basis_b = shapes_a[:, cluster], shapes_b[:, cluster]
        outside = basis_b - basis_a @ (basis_a.T @ (mass @ basis_b))
        sine = np.sqrt(max(0.0, np.linalg.eigvalsh(outside.T @ (mass @ outside)).max()))
        lam = omega_a[first] ** 2
        gap = np.inf
        if first > 0:
            gap = min(gap, lam - omega_a[first - 1] ** 2)
        if end < m:
            gap = min(gap, omega_a[end] ** 2 - lam)
        bound = (rho_a[cluster].max() + rho_b[cluster].max()) / (gap / lam)
        for key, value in (("omega", each), ("mean", mean), ("sine", sine), ("ratio", sine / bound)):
            if value > worst[key][0]:
                worst[key] = (value, first)
        first = end
    hz = omega_a / (2 * np.pi)
    for key, label in (("omega", "omega, each mode"), ("mean", "omega, cluster means"),
                       ("sine", "largest principal angle sine"), ("ratio", "sine / Davis-Kahan bound")):
        value, at = worst[key]
        print(f"{label}: {value:.3e} (mode {at}, {hz[at]:.2f} Hz)")
    print(f"max relative residual: {rho_a.max():.3e} ({a_path}), {rho_b.max():.3e} ({b_path})")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    main(*sys.argv[1:])
