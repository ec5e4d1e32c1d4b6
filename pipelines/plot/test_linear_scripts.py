#!/usr/bin/python3
"""Self-check of the linearised model's scripts on small generated inputs (seconds; run it by hand:
/usr/bin/python3 pipelines/plot/test_linear_scripts.py).

receptance_check.py on two made-up FE artifacts with mirror maps (a 4-node "wheelset", its contact nodes at
y = ∓0.75, and a 4-node "rail") against a CSV of their receptances from a dense numpy solve of the whole
operator, rotated by an independently built cant rotation: it must pass to round-off, and fail (exit status 1)
when one receptance is off by 2 %, or when the wheelset's contact nodes are swapped in the CSV. Then the three
plotting scripts on generated CSVs, a linear response and a coupled result: they must run and write their figures."""
import csv
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np
import scipy.sparse as sparse

HERE = os.path.dirname(os.path.abspath(__file__))
SPEED, BETA, INCLINATION = 30.0, 2e-5, 1.0 / 40.0
FREQUENCIES = [0.0, 40.0, 41.0, 300.0, 2999.0, 3000.0]


def mirrored_model(rng, xyz):
    """Seven matrices on the nodes xyz (3 DOFs each) that commute with the reflection y → −y."""
    n = 3 * len(xyz)
    image = [int(np.argmin(np.linalg.norm(xyz - xyz[p] * [1, -1, 1], axis=1))) for p in range(len(xyz))]
    mirror = np.array([3 * image[d // 3] + d % 3 for d in range(n)])
    sign = np.array([-1.0 if d % 3 == 1 else 1.0 for d in range(n)])
    r = np.zeros((n, n))
    r[np.arange(n), mirror] = sign

    def symmetrised(a):
        return 0.5 * (a + r @ a @ r.T)

    def spd(scale):
        b = rng.normal(size=(n, n))
        return symmetrised(scale * (b @ b.T + n * np.eye(n)))

    skew = rng.normal(size=(n, n))
    matrices = {"M": spd(1.0), "K": spd(1e6), "G": symmetrised(skew - skew.T), "A": spd(1e-2), "Kw": spd(1e5),
                "Cw": spd(10.0), "Kcw": symmetrised(rng.normal(size=(n, n)))}
    return matrices, mirror, sign


def write_fe(path, matrices, mirror, sign, xyz, contact_nodes):
    with h5py.File(path, "w") as f:
        f.attrs["schema"] = "railmodal.fe"
        for name, a in matrices.items():
            c = sparse.csc_matrix(a)
            g = f.create_group("matrices/" + name)
            g["data"], g["indices"], g["indptr"] = c.data, c.indices.astype(np.int64), c.indptr.astype(np.int64)
            g["shape"] = np.array(c.shape, np.int64)
        f["dofs/contact"] = np.array([3 * p + i for p in contact_nodes for i in range(3)], np.int64)
        f["dofs/mirror"], f["dofs/mirror_sign"] = mirror, sign
        f["nodes/xyz"] = xyz


def write_static(path):
    with h5py.File(path, "w") as f:
        f.attrs["schema"] = "railmodal.static"
        f.attrs["speed"] = SPEED


def dense_response(m, frequency):
    """The inverse of the whole frequency-domain operator (K_eq (1 + iωβ) − ω² M + iω C_eq)."""
    w = 2 * math.pi * frequency
    k_eq = m["K"] + m["Kw"] - SPEED ** 2 * m["A"] + SPEED * m["Kcw"]
    return np.linalg.inv(k_eq * (1 + 1j * w * BETA) - w ** 2 * m["M"] + 1j * w * (m["Cw"] - 2 * SPEED * m["G"]))


def receptance_rows(wheelset, rail, wheelset_left, wheelset_right, rail_node, swap=False):
    if swap:
        wheelset_left, wheelset_right = wheelset_right, wheelset_left
    theta = math.atan(INCLINATION)
    # The left rail's profile axes (y_r to the field side, +y; z_r tilted toward the track centre, −y) as
    # rotation of the model frame about x by θ.
    axes = np.array([[1, 0, 0], [0, math.cos(theta), -math.sin(theta)], [0, math.sin(theta), math.cos(theta)]])
    rows = []
    for f in FREQUENCIES:
        h_w = dense_response(wheelset, f if f > 0 else 1.0)
        left, right = 3 * wheelset_left, 3 * wheelset_right
        block = dense_response(rail, f if f > 0 else 1.0)[3 * rail_node:3 * rail_node + 3,
                                                          3 * rail_node:3 * rail_node + 3]
        h_r = axes @ block @ axes.T
        values = {"wheelset.left.zz": h_w[left + 2, left + 2], "wheelset.left.yy": h_w[left + 1, left + 1],
                  "wheelset.left.yz": h_w[left + 1, left + 2], "wheelset.left_right.zz": h_w[right + 2, left + 2],
                  "track.left.zz": h_r[2, 2], "track.left.yy": h_r[1, 1], "track.left.yz": h_r[1, 2]}
        for name in ["coupled.wheel.left.zz", "coupled.wheel.left.yy", "coupled.wheel.left.yz",
                     "coupled.wheel.left_right.zz", "coupled.rail.left.zz", "coupled.rail.left.yy",
                     "coupled.rail.left.yz"]:
            values[name] = 0.5 * values[name.replace("coupled.wheel", "wheelset").replace("coupled.rail", "track")]
        row = {"frequency_hz": f}
        for name, h in values.items():
            row[name + ".magnitude"], row[name + ".phase"] = abs(h), float(np.angle(h))
        rows.append(row)
    return rows


def write_rows(path, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def run(*arguments):
    return subprocess.run([sys.executable, *arguments], capture_output=True, text=True)


def expect(result, status, what):
    if result.returncode != status:
        raise SystemExit(f"test_linear_scripts: {what}: exit status {result.returncode}, expected {status}\n"
                         f"{result.stdout}{result.stderr}")
    print(f"test_linear_scripts: {what}: ok")


def write_coupled(path, scheme, forces):
    with h5py.File(path, "w") as f:
        f.attrs["schema"] = "railmodal.coupled_result"
        for key, value in {"scheme": scheme, "setup_seconds": 0.0, "stepping_seconds": 0.0, "steps": 0,
                           "contact_newton_iterations": 0, "wheelset_modes": 1, "rail_modes": 1}.items():
            f.attrs[key] = value
        f["time"] = 1e-5 * np.arange(forces.shape[0])
        for side in ("left", "right"):
            f[side + "/contact_forces"] = forces
            f[side + "/wheel_displacement"] = np.zeros_like(forces)
            f[side].attrs["mean_normal_force"] = 6e4
            f[side].attrs["lost_contact_samples"] = 0


def main():
    rng = np.random.default_rng(16)
    check = os.path.join(HERE, "receptance_check.py")
    with tempfile.TemporaryDirectory() as d:
        wheelset_dir, rail_dir = os.path.join(d, "w"), os.path.join(d, "r")
        os.makedirs(wheelset_dir)
        os.makedirs(rail_dir)
        # Contact nodes: the wheelset's at y = −0.75 (the right wheel) listed first, as the assembly writes them.
        wheelset_xyz = np.array([[0, -0.75, -0.46], [0, 0.75, -0.46], [0.1, -0.5, 0.0], [0.1, 0.5, 0.0]])
        rail_xyz = np.array([[0, 0, 0.172], [0, 0, 0.0], [0.2, 0.03, 0.1], [0.2, -0.03, 0.1]])
        wheelset, w_mirror, w_sign = mirrored_model(rng, wheelset_xyz)
        rail, r_mirror, r_sign = mirrored_model(rng, rail_xyz)
        write_fe(os.path.join(wheelset_dir, "wheelset.fe.h5"), wheelset, w_mirror, w_sign, wheelset_xyz, [0, 1])
        write_fe(os.path.join(rail_dir, "rail.fe.h5"), rail, r_mirror, r_sign, rail_xyz, [0])
        write_static(os.path.join(wheelset_dir, "wheelset.static.h5"))
        write_static(os.path.join(rail_dir, "rail.static.h5"))
        good = receptance_rows(wheelset, rail, 1, 0, 0)
        table = os.path.join(d, "R.csv")
        write_rows(table, good)
        arguments = [check, "--wheelset", wheelset_dir, "--rail", rail_dir, "--csv", table, "--stiffness-damping",
                     str(BETA), "--frequencies", "40", "300", "3000"]
        # Dense inverse against sparse LU per mirror class: round-off of a 12 × 12 system (κ ~ 1e3).
        expect(run(*arguments, "--tolerance", "1e-9"), 0, "exact receptances pass at 1e-9")
        off = [dict(r) for r in good]
        off[3]["track.left.yz.magnitude"] *= 1.02  # the 300 Hz row
        write_rows(table, off)
        expect(run(*arguments), 1, "track.left.yz 2 % off fails at 1 %")
        write_rows(table, receptance_rows(wheelset, rail, 1, 0, 0, swap=True))
        expect(run(*arguments), 1, "the wheelset's contact nodes swapped fails")
        write_rows(table, good)

        figures = os.path.join(d, "fig")
        expect(run(os.path.join(HERE, "linear_receptances.py"), table, "-o", figures), 0, "linear_receptances")
        stability = os.path.join(d, "E.csv")
        def growth(v, i):  # eigenvalue 2 turns unstable between 20 and 60 m/s
            return -1.0 + 0.02 * v if i == 2 else -1.0 - 0.1 * i

        write_rows(stability, [{"speed_m_s": v, "real_per_s": growth(v, i), "frequency_hz": 100.0 * (i + 1) + 0.1 * v,
                                "damping_ratio": 0.01, "wheelset_share": 0.2 * i, "left_rail_share": 0.1,
                                "right_rail_share": 0.1, "unstable": int(growth(v, i) > 0)}
                               for v in (20.0, 60.0, 100.0) for i in range(5)])
        result = run(os.path.join(HERE, "linear_stability.py"), stability, "-o", figures, "--tracks", "3")
        expect(result, 0, "linear_stability")
        if "2 unstable" not in result.stdout:
            raise SystemExit(f"test_linear_scripts: linear_stability should list 2 unstable:\n{result.stdout}")
        t = np.arange(4000)
        forces = np.zeros((t.size, 3))
        forces[:, 0] = 6e4 + 1e3 * np.sin(2 * math.pi * 500 * 1e-5 * t)
        write_coupled(os.path.join(d, "n.coupled.h5"), "decoupled-foh", forces)
        forces[:, 0] += 10.0 * np.sin(2 * math.pi * 800 * 1e-5 * t)
        with h5py.File(os.path.join(d, "l.linear_response.h5"), "w") as f:
            f.attrs["schema"], f.attrs["scheme"] = "railmodal.linear_response", "linearised-analytic"
            f["time"] = 1e-5 * t
            for side in ("left", "right"):
                f[side + "/contact_forces"] = forces
                f[side].attrs["mean_normal_force"] = 6e4
        result = run(os.path.join(HERE, "linear_response.py"), os.path.join(d, "l.linear_response.h5"),
                     os.path.join(d, "n.coupled.h5"), "-o", figures + "_response")
        expect(result, 0, "linear_response")
        # rms of 10 sin against rms of 1000 sin over whole periods: 1e-2.
        if "relative rms difference 1.000e-02" not in result.stdout:
            raise SystemExit(f"test_linear_scripts: linear_response's rms difference should be 1e-2:\n{result.stdout}")
        for suffix in ("_vertical", "_lateral", "_map", "_speed", "_response"):
            for extension in (".png", ".pdf"):
                if not os.path.isfile(figures + suffix + extension):
                    raise SystemExit(f"test_linear_scripts: {figures + suffix + extension} not written")
    print("test_linear_scripts: all passed")


if __name__ == "__main__":
    main()
