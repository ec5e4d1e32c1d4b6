#!/usr/bin/python3
"""The uncoupled receptances of railmodal-linear against a direct frequency-domain solve of the FE models
(docs/validation.md, "The linearised model"; issue 16: within 1 % below 3 kHz at the contact node).

--wheelset and --rail are the outputs of `make -C pipelines wheelset` and `make -C pipelines rail` (their
wheelset.fe.h5, wheelset.static.h5, rail.fe.h5, rail.static.h5); --csv a table of `railmodal-linear receptance
--without-modal-damping --stiffness-damping β` on modes and corrections of those models (pass the same β). At
the static corrections' speed V (the same for both bodies: the CSV's scenario has one) each FE model is solved
directly, independent of its modes:

    (K_eq(V) (1 + iη + iωβ) − ω² M + iω C_eq(V)) x = e_c,  K_eq = K + Kw − V² A + V Kcw,  C_eq = Cw − 2V G

(β K_eq the stiffness-proportional damping the tool adds, eq. 6.159; η a hysteretic loss factor, default 0)

(docs/artifacts.md, railmodal.fe; the rail's and the wheelset's artifacts hold the same seven matrices), for
unit loads at the left contact node, y and z. The wheelset's FE frame is the model frame (x along the track,
y to the left, z up); its left contact node is the one at y > 0. The rail's is the left rail's profile frame
(y_r toward the field side, z_r up), turned into the model frame by the rail axes A_r of eq. (6.104),
H_model = A_r H_profile A_rᵀ; A_r keeps e_x, so the (y, z) block of H_model is the rotation of the (y_r, z_r)
block and the x load is not needed. A model with a mirror map (dofs/mirror) is solved per symmetry class
(half the size each; formulation eq. 2.6i: the reflection commutes with all seven matrices).

Prints per frequency the direct receptances and the relative errors |H − H_FE|/|H_FE| of wheelset.left.zz,
.yy, .yz, .left_right.zz and track.left.zz, .yy, .yz, then their maxima at and below 3 kHz; exit status 1
if any error exceeds --tolerance. The frequencies are CSV rows (the tool's grid; nothing is interpolated):
the rows nearest to --frequencies, by default 20 frequencies spaced evenly in log between 20 Hz and 3 kHz.
Without --csv only the direct receptances are printed; --fe-output writes them as a CSV of the tool's format.
"""
import argparse
import math
import os
import time

import numpy as np
import scipy.sparse as sparse

from artifacts import open_artifact, read_sparse
from linear_csv import read_receptances
from mode_study import write_csv
from sparse_lu import ComplexLU, FixedPattern

WHEELSET_NAMES = ["wheelset.left.zz", "wheelset.left.yy", "wheelset.left.yz", "wheelset.left_right.zz"]
TRACK_NAMES = ["track.left.zz", "track.left.yy", "track.left.yz"]
Y, Z = 1, 2  # components of a node's DOFs 3 p + i
CHECK_LIMIT_HZ = 3000.0  # the range of the 1 % check
# The direct solves' residual ‖Z x − e‖ under a unit load: at most 5.9e-9 N on the quick models, 20 Hz–3 kHz
# (round-off of the LU with UMFPACK's refinement); 1e-6 N would mean a wrong mirror map or a failed LU, and it
# is still 1e-4 of the 1 % check.
MAX_RESIDUAL = 1e-6


def mirror_classes(mirror, sign, path):
    """The orthonormal bases T_c (n × n_c, sparse) of the even and odd fields of the reflection
    (R q)_i = s_i q_p(i) (docs/artifacts.md, dofs/mirror): for each pair i < p(i) the fields
    (e_i ± s_i e_p(i))/√2, and a DOF on the mirror plane (p(i) = i) in the class of its sign."""
    n = mirror.size
    j = np.arange(n)
    if not (np.all((mirror >= 0) & (mirror < n)) and np.all(mirror[mirror] == j) and np.all(np.abs(sign) == 1)
            and np.all(sign[mirror] == sign)):
        raise SystemExit(f"{path}: dofs/mirror is not an involution with matching signs ±1")
    pair, on_plane = j < mirror, j == mirror
    bases = []
    for parity in (1, -1):
        fixed = j[on_plane & (sign == parity)]
        first, second = j[pair], mirror[pair]
        columns = np.arange(first.size + fixed.size)
        rows = np.concatenate([first, second, fixed])
        cols = np.concatenate([columns[:first.size], columns[:first.size], columns[first.size:]])
        values = np.concatenate([np.full(first.size, math.sqrt(0.5)), parity * sign[first] * math.sqrt(0.5),
                                 np.ones(fixed.size)])
        bases.append(sparse.csc_matrix((values, (rows, cols)), shape=(n, columns.size)))
    return bases


class DirectModel:
    """An FE artifact's frequency-domain operator at speed V, one LU pattern per symmetry class."""

    def __init__(self, path, speed):
        started = time.perf_counter()
        with open_artifact(path, "railmodal.fe") as fe:
            m, k, g, a, kw, cw, kcw = (read_sparse(fe, "matrices/" + n)
                                       for n in ["M", "K", "G", "A", "Kw", "Cw", "Kcw"])
            self.contact = fe["dofs/contact"][()]
            self.nodes = fe["nodes/xyz"][()] if "nodes/xyz" in fe else None
            classes = (mirror_classes(fe["dofs/mirror"][()], fe["dofs/mirror_sign"][()], path)
                       if "dofs/mirror" in fe else [sparse.identity(m.shape[0], format="csc")])
        self.path, self.n = path, m.shape[0]
        self.mass, self.stiffness = m, k + kw - speed ** 2 * a + speed * kcw
        self.damping = cw - 2 * speed * g
        self.classes = []
        for t in classes:
            pattern = FixedPattern([t.T @ x @ t for x in (self.stiffness, self.mass, self.damping)])
            self.classes.append((t, pattern, ComplexLU(pattern)))
        self.setup_seconds = time.perf_counter() - started
        self.factorise_seconds = 0.0
        self.max_residual = 0.0

    def node_dof(self, node_index, component):
        """The DOF of component x, y, z (0, 1, 2) of the contact node `node_index` (0-based)."""
        return int(self.contact[3 * node_index + component])

    def node_y(self, node_index):
        if self.nodes is None:
            raise SystemExit(f"{self.path}: no nodes/xyz (version ≥ 3 needed to tell the left contact node)")
        return float(self.nodes[self.node_dof(node_index, 0) // 3, 1])

    def responses(self, frequency_hz, damping, load_dofs, response_dofs):
        """H[i, j]: the displacement at response_dofs[i] under a unit load at load_dofs[j] (m/N); damping =
        (η, β)."""
        w = 2 * math.pi * frequency_hz
        loss_factor, stiffness_damping = damping
        coefficients = [1 + 1j * (loss_factor + w * stiffness_damping), -w ** 2, 1j * w]
        started = time.perf_counter()
        for t, pattern, lu in self.classes:
            lu.factorise(pattern.values(coefficients))
        self.factorise_seconds += time.perf_counter() - started
        h = np.zeros((len(response_dofs), len(load_dofs)), complex)
        for j, dof in enumerate(load_dofs):
            load = np.zeros(self.n, complex)
            load[dof] = 1.0
            x = np.zeros(self.n, complex)
            for t, _, lu in self.classes:
                b = t.T @ load
                if np.any(b):
                    x += t @ lu.solve(b)
            # The solve checked on the whole model (for the classes: that the mirror map is one of it).
            residual = (coefficients[0] * (self.stiffness @ x) + coefficients[1] * (self.mass @ x)
                        + coefficients[2] * (self.damping @ x) - load)
            self.max_residual = max(self.max_residual, float(np.linalg.norm(residual)))
            if not self.max_residual <= MAX_RESIDUAL:
                raise SystemExit(f"{self.path}: the direct solve at {frequency_hz:g} Hz has the residual "
                                 f"{self.max_residual:.1e} N under a unit load (at most {MAX_RESIDUAL:g})")
            h[:, j] = x[response_dofs]
        return h


def rail_axes(inclination):
    """The left rail's profile axes in the model frame (columns e_x, y_r, z_r; eq. 6.104, s = +1)."""
    theta = math.atan(inclination)
    return np.array([[1.0, 0.0, 0.0],
                     [0.0, math.cos(theta), -math.sin(theta)],
                     [0.0, math.sin(theta), math.cos(theta)]])


def wheelset_receptances(model, frequency_hz, damping):
    left = 1 if model.node_y(1) > 0 else 0  # the model frame's y points to the left
    if not model.node_y(left) > 0 > model.node_y(1 - left):
        raise SystemExit(f"{model.path}: the contact nodes are not on either side of y = 0")
    loads = [model.node_dof(left, Y), model.node_dof(left, Z)]
    responses = [model.node_dof(left, Y), model.node_dof(left, Z), model.node_dof(1 - left, Z)]
    h = model.responses(frequency_hz, damping, loads, responses)  # rows y, z, right z; columns y, z
    return {"wheelset.left.zz": h[1, 1], "wheelset.left.yy": h[0, 0], "wheelset.left.yz": h[0, 1],
            "wheelset.left_right.zz": h[2, 1]}


def track_receptances(model, frequency_hz, damping, axes):
    if model.contact.size != 3:
        raise SystemExit(f"{model.path}: {model.contact.size} contact DOFs, a rail has 3")
    dofs = [model.node_dof(0, Y), model.node_dof(0, Z)]
    rotation = axes[1:, 1:]  # (y, z) of the model frame from (y_r, z_r)
    h = rotation @ model.responses(frequency_hz, damping, dofs, dofs) @ rotation.T
    return {"track.left.zz": h[1, 1], "track.left.yy": h[0, 0], "track.left.yz": h[0, 1]}


def static_speed(directory, body):
    path = os.path.join(directory, body + ".static.h5")
    with open_artifact(path, "railmodal.static") as s:
        return float(s.attrs["speed"])


def chosen_frequencies(targets, grid):
    """The grid frequencies nearest to the targets, once each, ascending."""
    chosen = sorted(set(float(round(f)) if grid is None else float(grid[np.argmin(np.abs(grid - f))])
                        for f in targets))
    if not chosen[0] > 0:
        # At 0 Hz the wheelset's operator is singular (its spin, a zero-frequency field).
        raise SystemExit("receptance_check: the frequencies must be at least one grid step above 0 Hz")
    return chosen


def polar(h):
    return f"{abs(h):.4e} {math.atan2(h.imag, h.real):+.3f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--wheelset", required=True, help="wheelset output directory (wheelset.fe.h5, .static.h5)")
    parser.add_argument("--rail", required=True, help="rail output directory (rail.fe.h5, rail.static.h5)")
    parser.add_argument("--csv", help="railmodal-linear receptance --without-modal-damping output")
    parser.add_argument("--stiffness-damping", type=float, default=0.0, help="β (s), the CSV's (default 0)")
    parser.add_argument("--loss-factor", type=float, default=0.0, help="η, a hysteretic K_eq(1 + iη) (default 0)")
    parser.add_argument("--frequencies", type=float, nargs="+",
                        default=list(np.geomspace(20.0, 3000.0, 20)), help="Hz (default: 20 from 20 to 3000)")
    parser.add_argument("--tolerance", type=float, default=0.01, help="largest relative error (default 0.01)")
    # The rails' cant of the contact geometry (contact/profile_contact_geometry.hpp, eq. 6.20, default 1:40).
    parser.add_argument("--rail-inclination", type=float, default=1.0 / 40.0, help="tan of the cant (1/40)")
    parser.add_argument("--fe-output", help="write the direct receptances as a CSV of the tool's columns")
    args = parser.parse_args()
    if not (args.loss_factor >= 0 and args.stiffness_damping >= 0):
        parser.error("--loss-factor and --stiffness-damping must be ≥ 0")
    damping = (args.loss_factor, args.stiffness_damping)
    if not (args.tolerance > 0):
        parser.error("--tolerance must be > 0")
    if not all(f > 0 for f in args.frequencies):
        parser.error("--frequencies must be > 0")

    speed = static_speed(args.wheelset, "wheelset")
    if static_speed(args.rail, "rail") != speed:
        raise SystemExit("the wheelset's and the rail's static corrections are at different speeds")
    names = WHEELSET_NAMES + TRACK_NAMES
    grid, tool = read_receptances(args.csv, names) if args.csv else (None, None)
    frequencies = chosen_frequencies(args.frequencies, grid)

    wheelset = DirectModel(os.path.join(args.wheelset, "wheelset.fe.h5"), speed)
    rail = DirectModel(os.path.join(args.rail, "rail.fe.h5"), speed)
    axes = rail_axes(args.rail_inclination)
    print(f"receptance_check: V = {speed:.6g} m/s, η = {args.loss_factor:g}, β = {args.stiffness_damping:g} s; "
          f"wheelset {wheelset.n} DOFs, "
          f"rail {rail.n} DOFs, in {len(wheelset.classes)} and {len(rail.classes)} symmetry classes "
          f"(set-up {wheelset.setup_seconds + rail.setup_seconds:.1f} s)", flush=True)
    print("direct FE receptances, |H| (m/N) and phase (rad):")
    print(" f (Hz) " + "".join(f"{n:>24}" for n in names))
    direct = {}
    for f in frequencies:
        direct[f] = wheelset_receptances(wheelset, f, damping)
        direct[f].update(track_receptances(rail, f, damping, axes))
        print(f"{f:7.0f} " + "".join(f"{polar(direct[f][n]):>24}" for n in names), flush=True)
    print(f"direct solves: {len(frequencies)} frequencies, numeric LU {wheelset.factorise_seconds:.1f} s "
          f"(wheelset) + {rail.factorise_seconds:.1f} s (rail), largest residual ‖Z x − e‖ "
          f"{max(wheelset.max_residual, rail.max_residual):.1e} N (unit loads)")
    if args.fe_output:
        write_csv(args.fe_output, [dict([("frequency_hz", f)] + [(f"{n}.{part}", v) for n in names for part, v in
                                                                 (("magnitude", abs(direct[f][n])),
                                                                  ("phase", np.angle(direct[f][n])))])
                                   for f in frequencies])
    if tool is None:
        return

    row = {float(f): i for i, f in enumerate(grid)}
    errors = {n: np.array([abs(tool[n][row[f]] - direct[f][n]) / abs(direct[f][n]) for f in frequencies])
              for n in names}
    print(f"relative error |H − H_FE|/|H_FE| of {args.csv}:")
    print(" f (Hz) " + "".join(f"{n:>24}" for n in names))
    for i, f in enumerate(frequencies):
        print(f"{f:7.0f} " + "".join(f"{errors[n][i]:24.2e}" for n in names))
    below = np.array(frequencies) <= CHECK_LIMIT_HZ
    if np.any(below):
        print("max≤3kHz" + "".join(f"{errors[n][below].max():24.2e}" for n in names))
    # A NaN error (a zero or non-finite H_FE) fails like an error above the tolerance.
    worst = max(names, key=lambda n: np.max(np.nan_to_num(errors[n], nan=np.inf)))
    largest = np.max(np.nan_to_num(errors[worst], nan=np.inf))
    if not largest <= args.tolerance:
        print(f"receptance_check: FAILED, {worst} off by {largest:.2e} > {args.tolerance:g}")
        raise SystemExit(1)
    print(f"receptance_check: passed, largest error {largest:.2e} ({worst}) ≤ {args.tolerance:g}")


if __name__ == "__main__":
    main()
