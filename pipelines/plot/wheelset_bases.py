#!/usr/bin/python3
"""The wheelset's two modal bases against each other and against the FE model (docs/validation.md,
"Free base against the attached base").

--attached and --free are two outputs of `make -C pipelines wheelset` with the same mesh and mode count,
WHEELSET_BASE=attached and WHEELSET_BASE=free (OUT= keeps them apart). Prints
  1. the suspended wheelset's lowest frequencies: the attached base's ω against the eigenvalues of
     diag(ω²) + ΦᵀKwΦ of the free base (docs/formulation.md eq. 2.8a);
  2. the vertical point receptance at the left contact node at the static correction's speed V,
     H(f) = Φ_c (K̃(V) − ω² I + iω C̃(V))⁻¹ Φ_cᵀ + R_cc (eqs. 2.8, 5.1), of both bases, modal damping left
     out, against a direct sparse solve of the FE model's (K_eq(V) − ω² M + iω C_eq(V)) x = e_c.
"""
import argparse
import math
import os

import numpy as np
import scipy.sparse.linalg as sparse_linalg

from artifacts import open_artifact, read_sparse

FREQUENCIES_HZ = [20, 50, 150, 200, 300, 500, 700, 1000, 1200, 1400]
VERTICAL = 2  # the left contact node's z among the contact DOFs (x, y, z left, then right)


def reduced_model(directory):
    """K̃(V), C̃(V) without modal damping (the FE model has none), Φ_c, R_cc and the base's K̃(0)."""
    with open_artifact(os.path.join(directory, "wheelset.modes.h5"), "railmodal.modes") as f, \
            open_artifact(os.path.join(directory, "wheelset.static.h5"), "railmodal.static") as s:
        speed = float(s.attrs["speed"])
        omega = f["omega"][()]
        k0 = np.diag(omega ** 2) + (f["reduced/Kw"][()] if "reduced/Kw" in f else 0.0)
        return {
            "speed": speed,
            "stiffness_at_rest": 0.5 * (k0 + k0.T),
            "stiffness": k0 - speed ** 2 * f["reduced/A"][()] + speed * f["reduced/Kcw"][()],
            "damping": f["reduced/Cw"][()] - 2 * speed * f["reduced/G"][()],
            "rows": f["reduced/contact_rows"][()],
            "correction": s["residual_flexibility/contact"][()],
        }


def modal_receptance(model, frequency_hz):
    w = 2 * math.pi * frequency_hz
    impedance = model["stiffness"] - w ** 2 * np.eye(model["stiffness"].shape[0]) + 1j * w * model["damping"]
    rows = model["rows"]
    return (rows @ np.linalg.solve(impedance, rows.T) + model["correction"])[VERTICAL, VERTICAL]


def direct_receptances(fe_path, speed, frequencies):
    with open_artifact(fe_path, "railmodal.fe") as fe:
        m, k, g, a, kw, cw, kcw = (read_sparse(fe, "matrices/" + n)
                                   for n in ["M", "K", "G", "A", "Kw", "Cw", "Kcw"])
        dof = int(fe["dofs/contact"][()][VERTICAL])
    stiffness, damping = k + kw - speed ** 2 * a + speed * kcw, cw - 2 * speed * g
    load = np.zeros(m.shape[0], complex)
    load[dof] = 1.0
    out = []
    for f in frequencies:
        w = 2 * math.pi * f
        out.append(sparse_linalg.spsolve((stiffness - w ** 2 * m + 1j * w * damping).tocsc(), load)[dof])
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--attached", required=True, help="wheelset output directory, WHEELSET_BASE=attached")
    parser.add_argument("--free", required=True, help="wheelset output directory, WHEELSET_BASE=free")
    args = parser.parse_args()
    attached, free = reduced_model(args.attached), reduced_model(args.free)
    if attached["speed"] != free["speed"]:
        raise SystemExit("the two static corrections are at different speeds")
    to_hz = 1 / (2 * math.pi)
    f_attached = np.sqrt(np.abs(np.linalg.eigvalsh(attached["stiffness_at_rest"]))) * to_hz
    f_free = np.sqrt(np.abs(np.linalg.eigvalsh(free["stiffness_at_rest"]))) * to_hz
    print("mode  attached (Hz)  free base + K̃w (Hz)  relative difference")
    for r in range(min(24, f_attached.size)):
        print(f"{r + 1:4d}  {f_attached[r]:12.5f}  {f_free[r]:12.5f}  "
              f"{(f_free[r] - f_attached[r]) / max(f_attached[r], 1e-300):10.2e}")
    direct = direct_receptances(os.path.join(args.attached, "wheelset.fe.h5"), attached["speed"],
                                FREQUENCIES_HZ)
    print(f"vertical point receptance at the left contact node, V = {attached['speed']:.4g} m/s, no modal damping")
    print("  f (Hz)   |H| direct (m/N)   attached: |H - H_direct|/|H_direct|   free: the same")
    for f, h in zip(FREQUENCIES_HZ, direct):
        e_a = abs(modal_receptance(attached, f) - h) / abs(h)
        e_f = abs(modal_receptance(free, f) - h) / abs(h)
        print(f"  {f:6d}   {abs(h):.4e}   {e_a:.2e}   {e_f:.2e}")


if __name__ == "__main__":
    main()
