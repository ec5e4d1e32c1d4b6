#!/usr/bin/python3
"""Summary and figure of the beam1d case (docs/validation.md).

Reads the result artifacts of the beam1d pipeline and the closed-form artifact, and writes summary.json:
steady-state contact deflections (physical, modal, modal + static correction, closed form), the
discrepancies of formulation §4 against the physical solution over the first `--window` seconds, the
agreement of all-modes decoupled FOH with tight Runge-Kutta, and every run's wall times and step counts.
The figure shows the contact-node vertical displacement of the three solutions over the window.
"""
import argparse
import json
import os
import sys

import h5py
import numpy as np

SCHEMES = ["decoupled-foh", "decoupled-zoh", "newmark", "ode45"]


def load_result(path):
    with h5py.File(path, "r") as f:
        if f.attrs.get("schema") != "railmodal.result":
            sys.exit(f"beam1d_summary: {path}: not a railmodal.result artifact")
        run = {key: f.attrs[key] for key in ("steps", "rejected_steps", "setup_seconds", "stepping_seconds")}
        run["time"] = f["time"][()]
        run["contact"] = f["contact/displacement"][0, :]
    return run


def discrepancy(u, u_ref):
    """||u - u_ref||_2 / ||u_ref||_2 over a time series (formulation §4)."""
    return float(np.linalg.norm(u - u_ref) / np.linalg.norm(u_ref))


def tail_mean(run, tail):
    """Steady-state value: mean over the last `tail` seconds (the response has settled by then)."""
    t = run["time"]
    return float(np.mean(run["contact"][t >= t[-1] - tail]))


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--dir", required=True, help="beam1d output directory")
    parser.add_argument("--reduced-modes", type=int, required=True)
    parser.add_argument("--window", type=float, default=0.05, help="discrepancy and figure window (s)")
    parser.add_argument("--tail", type=float, default=0.02, help="steady-state averaging window (s)")
    parser.add_argument("--figure", required=True)
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args()

    runs = {}
    for name in os.listdir(args.dir):
        if name.endswith(".result.h5"):
            runs[name[: -len(".result.h5")]] = load_result(os.path.join(args.dir, name))
    with h5py.File(os.path.join(args.dir, "analytic.h5"), "r") as f:
        analytic = float(np.ravel(f["contact/w"][()])[0])

    physical = runs["physical.decoupled-foh"]
    window = physical["time"] <= args.window + 1e-12

    def in_window(run):
        return run["contact"][run["time"] <= args.window + 1e-12]

    def window_discrepancy(name, ref=physical):
        """Discrepancy over the window (the steady-state runs are longer than it)."""
        return discrepancy(in_window(runs[name]), in_window(ref))

    rk_tight = runs["physical.rk-tight"]
    steady = {s: tail_mean(runs[f"{s}.decoupled-foh"], args.tail) for s in ("physical", "modal", "corrected")}
    summary = {
        "reduced_modes": args.reduced_modes,
        "steady_state_physical_m": steady["physical"],
        "steady_state_modal_m": steady["modal"],
        "steady_state_corrected_m": steady["corrected"],
        "steady_state_analytic_m": analytic,
        "physical_vs_analytic_relative": (steady["physical"] - analytic) / analytic,
        "corrected_vs_physical_relative": (steady["corrected"] - steady["physical"]) / steady["physical"],
        "modal_truncation_offset_relative": (steady["modal"] - steady["physical"]) / steady["physical"],
        "discrepancy_window_s": args.window,
        "discrepancy_modal": window_discrepancy("modal.decoupled-foh"),
        "discrepancy_corrected": window_discrepancy("corrected.decoupled-foh"),
        "discrepancy_allmodes_foh_vs_rk_tight": window_discrepancy("allmodes.decoupled-foh", rk_tight),
        "discrepancy_physical_foh_vs_rk_tight": window_discrepancy("physical.decoupled-foh", rk_tight),
        "runs": {
            name: {
                "setup_s": float(run["setup_seconds"]),
                "stepping_s": float(run["stepping_seconds"]),
                "wall_s": float(run["setup_seconds"] + run["stepping_seconds"]),
                "steps": int(run["steps"]),
                "rejected_steps": int(run["rejected_steps"]),
                "discrepancy_vs_physical": window_discrepancy(name),
            }
            for name, run in sorted(runs.items())
        },
    }
    tmp = args.output + ".tmp"
    with open(tmp, "w") as f:
        json.dump(summary, f, indent=2)
    os.replace(tmp, args.output)
    plot(runs, physical, window, analytic, args)


def plot(runs, physical, window, analytic, args):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    t_ms = physical["time"][window] * 1e3
    styles = {"physical": ("k-", "physical coordinates"),
              "modal": ("C0--", f"{args.reduced_modes} modes"),
              "corrected": ("C3:", f"{args.reduced_modes} modes + static correction")}
    for solution, (style, label) in styles.items():
        ax.plot(t_ms, runs[f"{solution}.decoupled-foh"]["contact"][window] * 1e3, style, lw=1.2, label=label)
    ax.axhline(analytic * 1e3, color="0.5", lw=0.8, label="closed form, steady state")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("contact-node vertical displacement (mm)")
    ax.set_title("1D moving-element rail, V = 300 km/h, decoupled FOH")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    tmp = args.figure + ".tmp.png"
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, args.figure)


if __name__ == "__main__":
    main()
