#!/usr/bin/python3
"""Summary of the coupled wheelset/two-rail runs (docs/usage.md, "Coupled wheelset/track runs").

Reads foh.coupled.h5, newmark.coupled.h5 and reference.coupled.h5 (the Dormand–Prince reference) in --dir and
writes --output (summary.json): per scheme the set-up and stepping times, steps and contact iterations; per
side the mean normal force against the quasi-static N̄, its dynamic rms, min and max, the samples without
contact, the mean creep forces; the discrepancy of each fixed-step scheme against the reference (formulation
§4: ‖u − u_ref‖₂/‖u_ref‖₂ over the series, of the left wheel's vertical contact displacement and of the left
normal force's deviation from N̄). Figures in --dir: wheelset_track_forces.png (the normal forces of the three
schemes over the last 10 ms, left and right) and wheelset_track_spectra.png (the normal forces' amplitude
spectra up to the rail modes' range).
"""
import argparse
import os

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from artifacts import open_artifact  # noqa: E402
from mode_study import discrepancy, save_figure, write_json  # noqa: E402

SCHEMES = {"foh": "decoupled FOH", "newmark": "Newmark", "reference": "Dormand–Prince reference"}
SIDES = ["left", "right"]


def read_coupled(path):
    """A railmodal.coupled_result artifact (docs/artifacts.md); exits naming the file if it is missing or not
    one."""
    try:
        with open_artifact(path, "railmodal.coupled_result") as f:
            run = {key: f.attrs[key] for key in ["scheme", "setup_seconds", "stepping_seconds", "steps",
                                                 "contact_newton_iterations", "wheelset_modes", "rail_modes"]}
            run["time"] = f["time"][()]
            for side in SIDES:
                run[side] = {"forces": f[side + "/contact_forces"][()],
                             "wheel": f[side + "/wheel_displacement"][()],
                             "mean_normal_force": float(f[side].attrs["mean_normal_force"]),
                             "lost": int(f[side].attrs["lost_contact_samples"])}
    except KeyError as error:
        raise SystemExit(f"{path}: not a readable railmodal.coupled_result artifact ({error})")
    return run


def amplitude_spectrum(signal, dt):
    """(frequencies, amplitudes) of the FFT amplitude spectrum 2|X_k|/N of the signal less its mean, from
    the first non-zero frequency (the mean, e.g. the quasi-static force, is removed)."""
    amplitude = 2 * np.abs(np.fft.rfft(signal - signal.mean())) / signal.size
    return np.fft.rfftfreq(signal.size, dt)[1:], amplitude[1:]


def side_summary(side):
    normal = side["forces"][:, 0]
    return {"mean_normal_force": float(normal.mean()), "quasi_static_normal_force": side["mean_normal_force"],
            "dynamic_rms": float(normal.std()), "min": float(normal.min()), "max": float(normal.max()),
            "lost_contact_samples": side["lost"],
            "mean_longitudinal_force": float(side["forces"][:, 1].mean()),
            "mean_lateral_force": float(side["forces"][:, 2].mean())}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dir", required=True)
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args()
    runs = {scheme: read_coupled(os.path.join(args.dir, scheme + ".coupled.h5")) for scheme in SCHEMES}
    reference = runs["reference"]
    summary = {"wheelset_modes": int(reference["wheelset_modes"]), "rail_modes": int(reference["rail_modes"]),
               "duration_s": float(reference["time"][-1]), "schemes": {}}
    for scheme, run in runs.items():
        entry = {key: (float(run[key]) if "seconds" in key else int(run[key]))
                 for key in ["setup_seconds", "stepping_seconds", "steps", "contact_newton_iterations"]}
        entry.update({side: side_summary(run[side]) for side in SIDES})
        if scheme != "reference":
            if run["time"].size != reference["time"].size:
                raise SystemExit(f"{scheme}: {run['time'].size} samples, the reference {reference['time'].size}")
            left, ref_left = run["left"], reference["left"]
            entry["discrepancy_wheel_vertical"] = discrepancy(left["wheel"][:, 2], ref_left["wheel"][:, 2], scheme)
            n_bar = ref_left["mean_normal_force"]
            entry["discrepancy_normal_force"] = discrepancy(left["forces"][:, 0] - n_bar,
                                                            ref_left["forces"][:, 0] - n_bar, scheme)
        summary["schemes"][scheme] = entry

    time = reference["time"]
    window = time >= time[-1] - 0.01
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, side in zip(axes, SIDES):
        for scheme, label in SCHEMES.items():
            ax.plot(time[window] * 1e3, runs[scheme][side]["forces"][window, 0] / 1e3, label=label,
                    lw=0.8, ls="--" if scheme == "reference" else "-")
        ax.set_ylabel(f"{side} normal force (kN)")
        ax.grid(alpha=0.3)
    axes[0].legend()
    axes[1].set_xlabel("time (ms)")
    fig.tight_layout()
    save_figure(fig, os.path.join(args.dir, "wheelset_track_forces.png"))

    fig, ax = plt.subplots(figsize=(8, 4))
    dt = time[1] - time[0]
    for side in SIDES:
        ax.semilogy(*amplitude_spectrum(runs["foh"][side]["forces"][:, 0], dt), lw=0.6,
                    label=f"{side} (decoupled FOH)")
    ax.set_xlim(0, 5000)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("normal force amplitude (N)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    save_figure(fig, os.path.join(args.dir, "wheelset_track_spectra.png"))

    write_json(args.output, summary)
    for scheme in ["foh", "newmark"]:
        s = summary["schemes"][scheme]
        print(f"{scheme}: set-up {s['setup_seconds']:.3g} s, stepping {s['stepping_seconds']:.3g} s, "
              f"discrepancy (wheel z) {s['discrepancy_wheel_vertical']:.2e}, (force) {s['discrepancy_normal_force']:.2e}")
    left = summary["schemes"]["foh"]["left"]
    print(f"left normal force: mean {left['mean_normal_force']:.1f} N (N̄ {left['quasi_static_normal_force']:.1f}), "
          f"rms {left['dynamic_rms']:.1f} N, min {left['min']:.1f}, max {left['max']:.1f}, "
          f"lost {left['lost_contact_samples']}")


if __name__ == "__main__":
    main()
