#!/usr/bin/python3
"""Summary of the coupled wheelset/two-rail runs (docs/usage.md, "Coupled wheelset/track runs").

Reads foh.coupled.h5 and newmark.coupled.h5 (FASTSIM), exact.coupled.h5 (decoupled FOH with the exact
non-steady theory) and reference.coupled.h5 (the Dormand–Prince reference, over the whole run or a first
window of it: WT_REFERENCE_DURATION) in --dir and writes --output (summary.json): per run the set-up and
stepping times, steps and contact iterations; per side the mean normal force against the quasi-static N̄, its
dynamic rms, min and max, the samples without contact, the mean creep forces; the discrepancy of each
fixed-step scheme against the reference over the reference's window (formulation §4: ‖u − u_ref‖₂/‖u_ref‖₂
over the series, of the left wheel's vertical contact displacement and of the left normal force's deviation
from N̄); Newmark against FOH and the exact theory against FASTSIM (both FOH) over the whole run. Figures in
--dir: wheelset_track_forces.png (the normal forces of the three schemes over the reference window's last
10 ms, left and right) and wheelset_track_spectra.png (the normal forces' amplitude spectral densities, Welch,
up to the highest natural frequency of the bodies' bases).
"""
import argparse
import json
import os

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from artifacts import open_artifact  # noqa: E402
from mode_study import discrepancy, save_figure, write_json  # noqa: E402
from scipy.signal import welch  # noqa: E402

SCHEMES = {"foh": "decoupled FOH", "newmark": "Newmark", "reference": "Dormand–Prince reference"}
RUNS = {**SCHEMES, "exact": "decoupled FOH, exact non-steady theory"}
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
    the first non-zero frequency (the mean, e.g. the quasi-static force, is removed): a sine's amplitude at
    its own frequency (linear_response.py compares them)."""
    amplitude = 2 * np.abs(np.fft.rfft(signal - signal.mean())) / signal.size
    return np.fft.rfftfreq(signal.size, dt)[1:], amplitude[1:]


SEGMENT_SECONDS = 0.02  # Welch segments of 20 ms: 50 Hz resolution, 100 segments (half-overlapping) in 1 s


def amplitude_spectral_density(signal, dt):
    """(frequencies, √PSD) of the signal less its mean by Welch's method (Hann segments of SEGMENT_SECONDS or
    the whole signal if shorter, half overlap), from the first non-zero frequency: averaged over segments, so
    a 1 s run's spectrum is not the noise of a single periodogram."""
    frequency, density = welch(signal - signal.mean(), fs=1.0 / dt,
                               nperseg=min(signal.size, round(SEGMENT_SECONDS / dt)))
    return frequency[1:], np.sqrt(density[1:])


def side_summary(side):
    normal = side["forces"][:, 0]
    return {"mean_normal_force": float(normal.mean()), "quasi_static_normal_force": side["mean_normal_force"],
            "dynamic_rms": float(normal.std()), "min": float(normal.min()), "max": float(normal.max()),
            "lost_contact_samples": side["lost"],
            "mean_longitudinal_force": float(side["forces"][:, 1].mean()),
            "mean_lateral_force": float(side["forces"][:, 2].mean())}


def window_of(run, reference, name):
    """The number of the run's samples that the reference covers, after checking that they are at the
    reference's times (the same grid, the reference a first window of the run)."""
    n = reference["time"].size
    if run["time"].size < n or not np.allclose(run["time"][:n], reference["time"], rtol=0, atol=1e-12):
        raise SystemExit(f"{name}: its {run['time'].size} samples do not start with the reference's {n} times")
    return n


def discrepancies(run, reference, n, what):
    """Formulation §4 over the first n samples: the left wheel's vertical contact displacement and the left
    normal force's deviation from N̄."""
    left, ref_left = run["left"], reference["left"]
    n_bar = ref_left["mean_normal_force"]
    return {"discrepancy_wheel_vertical": discrepancy(left["wheel"][:n, 2], ref_left["wheel"][:n, 2], what),
            "discrepancy_normal_force": discrepancy(left["forces"][:n, 0] - n_bar,
                                                    ref_left["forces"][:n, 0] - n_bar, what)}


def model_range_hz(path):
    """The highest natural frequency of a decoupled run's state-space bases: |λ|max / 2π (its diagnostics)."""
    try:
        with open_artifact(path, "railmodal.coupled_result") as f:
            bases = json.loads(f.attrs["diagnostics"])["bases"]
            return max(basis["spectral_radius"] for basis in bases) / (2 * np.pi)
    except (KeyError, TypeError, ValueError) as error:
        raise SystemExit(f"{path}: no state-space bases in its diagnostics ({error!r})")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dir", required=True)
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args()
    runs = {name: read_coupled(os.path.join(args.dir, name + ".coupled.h5")) for name in RUNS}
    reference, foh = runs["reference"], runs["foh"]
    if runs["exact"]["time"].size != foh["time"].size:
        raise SystemExit(f"exact: {runs['exact']['time'].size} samples, foh {foh['time'].size}")
    summary = {"wheelset_modes": int(foh["wheelset_modes"]), "rail_modes": int(foh["rail_modes"]),
               "duration_s": float(foh["time"][-1]), "reference_window_s": float(reference["time"][-1]),
               "model_range_hz": model_range_hz(os.path.join(args.dir, "foh.coupled.h5")), "schemes": {}}
    for name, run in runs.items():
        entry = {key: (float(run[key]) if "seconds" in key else int(run[key]))
                 for key in ["setup_seconds", "stepping_seconds", "steps", "contact_newton_iterations"]}
        entry.update({side: side_summary(run[side]) for side in SIDES})
        if name in ["foh", "newmark"]:  # the exact theory's run is another model: against FASTSIM's below
            entry.update(discrepancies(run, reference, window_of(run, reference, name), name))
        summary["schemes"][name] = entry
    summary["newmark_against_foh"] = discrepancies(runs["newmark"], foh, foh["time"].size, "newmark")
    summary["exact_against_fastsim"] = discrepancies(runs["exact"], foh, foh["time"].size, "exact")

    time = reference["time"]
    shown = np.flatnonzero(time >= time[-1] - 0.01)
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, side in zip(axes, SIDES):
        for scheme, label in SCHEMES.items():
            ax.plot(time[shown] * 1e3, runs[scheme][side]["forces"][shown, 0] / 1e3, label=label,
                    lw=0.8, ls="--" if scheme == "reference" else "-")
        ax.set_ylabel(f"{side} normal force (kN)")
        ax.grid(alpha=0.3)
    axes[0].legend()
    axes[1].set_xlabel("time (ms)")
    fig.tight_layout()
    save_figure(fig, os.path.join(args.dir, "wheelset_track_forces.png"))

    fig, ax = plt.subplots(figsize=(8, 4))
    dt = foh["time"][1] - foh["time"][0]
    for forces, label, style in [(foh["left"]["forces"], "left (decoupled FOH)", "-"),
                                 (foh["right"]["forces"], "right (decoupled FOH)", "-"),
                                 (runs["exact"]["left"]["forces"], "left (exact non-steady theory)", ":")]:
        frequency, amplitude = amplitude_spectral_density(forces[:, 0], dt)
        kept = frequency <= summary["model_range_hz"]
        ax.semilogy(frequency[kept], amplitude[kept], style, lw=0.6, label=label)
    ax.set_xlim(0, summary["model_range_hz"])
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("normal force, amplitude spectral density (N/√Hz)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    save_figure(fig, os.path.join(args.dir, "wheelset_track_spectra.png"))

    write_json(args.output, summary)
    for name in ["foh", "newmark"]:
        s = summary["schemes"][name]
        print(f"{name}: set-up {s['setup_seconds']:.3g} s, stepping {s['stepping_seconds']:.3g} s, discrepancy "
              f"over the reference's {summary['reference_window_s']:.3g} s (wheel z) "
              f"{s['discrepancy_wheel_vertical']:.2e}, (force) {s['discrepancy_normal_force']:.2e}")
    exact = summary["schemes"]["exact"]
    print(f"exact: set-up {exact['setup_seconds']:.3g} s, stepping {exact['stepping_seconds']:.3g} s")
    for pair in ["newmark_against_foh", "exact_against_fastsim"]:
        d = summary[pair]
        print(f"{pair}: (wheel z) {d['discrepancy_wheel_vertical']:.2e}, (force) {d['discrepancy_normal_force']:.2e}")
    left = summary["schemes"]["foh"]["left"]
    print(f"left normal force: mean {left['mean_normal_force']:.1f} N (N̄ {left['quasi_static_normal_force']:.1f}), "
          f"rms {left['dynamic_rms']:.1f} N, min {left['min']:.1f}, max {left['max']:.1f}, "
          f"lost {left['lost_contact_samples']}")


if __name__ == "__main__":
    main()
