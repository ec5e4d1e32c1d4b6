#!/usr/bin/python3
"""The study's fig. 9: the linearised model's analytic response against the non-linear integration
(docs/usage.md, "The linearised model").

LINEAR is the railmodal.linear_response artifact of `railmodal-linear response`, NONLINEAR the
railmodal.coupled_result of railmodal-wheelset-track on the same scenario and roughness (the same sample
times). For each side of the linear artifact (left, and right unless it has one contact only) the normal
contact force's deviation from its quasi-static value, F₃ − N̄ (N̄ the artifacts' mean_normal_force), of both
runs overlaid (--last: the last milliseconds only), their difference, and their FFT amplitude spectra over the
whole series to --frequency-max (default 5 kHz); written as <prefix>.png and <prefix>.pdf. Prints per side the
relative rms difference ‖ΔF_lin − ΔF_nl‖₂/‖ΔF_nl‖₂ over the series (formulation §4's discrepancy, the
non-linear run the reference) and the two dynamic rms values.
"""
import argparse

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from artifacts import open_artifact  # noqa: E402
from mode_study import discrepancy, save_png_and_pdf  # noqa: E402
from wheelset_track_summary import SIDES, amplitude_spectrum, read_coupled  # noqa: E402

NORMAL = 0  # contact_forces columns: F₃, F₁, F₂


def read_linear_response(path):
    """A railmodal.linear_response artifact (docs/artifacts.md) as read_coupled gives a coupled result: time,
    scheme and per side its contact forces and N̄."""
    try:
        with open_artifact(path, "railmodal.linear_response") as f:
            run = {"time": f["time"][()], "scheme": f.attrs["scheme"], "sides": [s for s in SIDES if s in f]}
            for side in run["sides"]:
                run[side] = {"forces": f[side + "/contact_forces"][()],
                             "mean_normal_force": float(f[side].attrs["mean_normal_force"])}
    except KeyError as error:
        raise SystemExit(f"{path}: not a readable railmodal.linear_response artifact ({error})")
    return run


def normal_deviation(run, side):
    return run[side]["forces"][:, NORMAL] - run[side]["mean_normal_force"]


def same_times(linear, nonlinear, args):
    t, t_ref = linear["time"], nonlinear["time"]
    # Both sample the same output grid i Δt_out: equal to the round-off of the times' accumulation.
    if t.size != t_ref.size or not np.allclose(t, t_ref, rtol=0.0, atol=1e-9 * max(abs(t_ref[-1]), 1e-300)):
        raise SystemExit(f"{args.linear}: {t.size} samples over {t[-1]:g} s, {args.nonlinear}: {t_ref.size} over "
                         f"{t_ref[-1]:g} s; the same scenario's sample times expected")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("linear", help="railmodal-linear response output (.linear_response.h5)")
    parser.add_argument("nonlinear", help="railmodal-wheelset-track output (.coupled.h5)")
    parser.add_argument("-o", "--output", required=True, help="prefix of the figure")
    parser.add_argument("--frequency-max", type=float, default=5000.0, help="Hz, the spectra's range (5000)")
    parser.add_argument("--last", type=float, help="ms: show only the last part of the time series")
    args = parser.parse_args()
    if not (args.frequency_max > 0):
        parser.error("--frequency-max must be > 0")
    if args.last is not None and not (args.last > 0):
        parser.error("--last must be > 0")
    linear, nonlinear = read_linear_response(args.linear), read_coupled(args.nonlinear)
    same_times(linear, nonlinear, args)
    time = nonlinear["time"]
    dt = time[1] - time[0]
    shown = time >= time[-1] - 1e-3 * args.last if args.last is not None else np.ones(time.size, bool)
    labels = {"linear": f"linearised ({linear['scheme']})",
              "nonlinear": f"non-linear ({nonlinear['scheme']})"}

    sides = linear["sides"]
    if not sides:
        raise SystemExit(f"{args.linear}: no contact group (left, right)")
    fig, axes = plt.subplots(3, len(sides), figsize=(6.0 * len(sides), 8.4), squeeze=False,
                             gridspec_kw={"height_ratios": [2, 1, 2]})
    report = []
    for column, side in enumerate(sides):
        f_lin, f_nl = normal_deviation(linear, side), normal_deviation(nonlinear, side)
        series, difference, spectra = axes[:, column]
        series.plot(1e3 * time[shown], 1e-3 * f_nl[shown], lw=0.8, color="C0", label=labels["nonlinear"])
        series.plot(1e3 * time[shown], 1e-3 * f_lin[shown], lw=0.8, color="C3", ls="--", label=labels["linear"])
        series.set_ylabel(f"{side}: F₃ − N̄ (kN)")
        series.set_title(f"{side} normal force deviation (N̄ = {1e-3 * nonlinear[side]['mean_normal_force']:.2f} kN)")
        series.legend(fontsize=8)
        difference.plot(1e3 * time[shown], 1e-3 * (f_lin - f_nl)[shown], lw=0.8, color="k")
        difference.set_ylabel("linearised − non-linear (kN)")
        difference.set_xlabel("time (ms)")
        for run, colour, style in ((f_nl, "C0", "-"), (f_lin, "C3", "--")):
            frequency, amplitude = amplitude_spectrum(run, dt)
            kept = frequency <= args.frequency_max
            spectra.semilogy(frequency[kept], amplitude[kept], lw=0.6, color=colour, ls=style)
        spectra.set_xlabel("frequency (Hz)")
        spectra.set_ylabel("amplitude, whole series (N)")
        for ax in (series, difference, spectra):
            ax.grid(True, alpha=0.3)
        report.append(f"{side}: relative rms difference "
                      f"{discrepancy(f_lin, f_nl, f'linear_response: {side}'):.3e}, "
                      f"dynamic rms {f_lin.std():.1f} N (linearised), {f_nl.std():.1f} N (non-linear)")
    fig.tight_layout()
    save_png_and_pdf(fig, args.output)
    print(f"linear_response: wrote {args.output}.png/.pdf; " + "; ".join(report))


if __name__ == "__main__":
    main()
