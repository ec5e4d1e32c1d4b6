#!/usr/bin/python3
"""The study's fig. 10 from a receptance CSV of `railmodal-linear receptance` (docs/usage.md, "The linearised
model"): the receptances at the left contact of the wheelset alone, the track (left rail) alone and the coupled
system, its wheel side and its rail side, magnitude (log) and phase against frequency.

Writes <prefix>_vertical.png/.pdf (fig. 10 a: the vertical point receptances, zz) and <prefix>_lateral.png/.pdf
(fig. 10 b: the lateral point receptances yy and the crossed ones yz, force along z, response along y), and
prints the largest peaks of the coupled vertical receptance.
"""
import argparse

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from linear_csv import read_receptances  # noqa: E402
from mode_study import save_png_and_pdf  # noqa: E402

CURVES = [("wheelset.left", "wheelset alone", "C0", "-"), ("track.left", "track alone", "C1", "-"),
          ("coupled.wheel.left", "coupled, wheel", "C3", "-"), ("coupled.rail.left", "coupled, rail", "k", "--")]
TITLES = {"zz": "vertical point receptance (zz)", "yy": "lateral point receptance (yy)",
          "yz": "crossed receptance (yz: force z, response y)"}


def receptance_panels(path, frequency, receptances, directions, title):
    """For each direction a column of two panels: |H| on a log axis over the phase, the four curves each."""
    fig, axes = plt.subplots(2, len(directions), figsize=(6.4 * len(directions), 6.4), sharex=True,
                             squeeze=False, gridspec_kw={"height_ratios": [2, 1]})
    for column, direction in enumerate(directions):
        magnitude_axis, phase_axis = axes[0, column], axes[1, column]
        for prefix, label, colour, style in CURVES:
            h = receptances[f"{prefix}.{direction}"]
            magnitude_axis.semilogy(frequency, np.abs(h), color=colour, ls=style, lw=0.9, label=label)
            phase_axis.plot(frequency, np.degrees(np.angle(h)), color=colour, ls=style, lw=0.9)
        magnitude_axis.set_title(TITLES[direction])
        magnitude_axis.set_ylabel("|H| (m/N)")
        phase_axis.set_ylabel("phase (°)")
        phase_axis.set_yticks([-180, -90, 0, 90, 180])
        phase_axis.set_xlabel("frequency (Hz)")
        for ax in (magnitude_axis, phase_axis):
            ax.grid(True, which="both", alpha=0.3)
        magnitude_axis.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save_png_and_pdf(fig, path)


def peaks(frequency, magnitude, count):
    """The `count` largest local maxima of |H| as (frequency, |H|), by height."""
    inner = np.flatnonzero((magnitude[1:-1] > magnitude[:-2]) & (magnitude[1:-1] >= magnitude[2:])) + 1
    best = inner[np.argsort(magnitude[inner])[::-1][:count]]
    return [(frequency[i], magnitude[i]) for i in sorted(best)]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", help="railmodal-linear receptance output")
    parser.add_argument("-o", "--output", required=True, help="prefix of the figures")
    parser.add_argument("--frequency-max", type=float, default=3000.0, help="Hz (default 3000)")
    parser.add_argument("--title", default="", help="a line above the panels")
    args = parser.parse_args()
    if not (args.frequency_max > 0):
        parser.error("--frequency-max must be > 0")
    names = [f"{prefix}.{d}" for prefix, *_ in CURVES for d in TITLES]
    frequency, receptances = read_receptances(args.csv, names)
    shown = frequency <= args.frequency_max
    if np.count_nonzero(shown) < 2:
        raise SystemExit(f"{args.csv}: fewer than two frequencies up to {args.frequency_max:g} Hz")
    frequency = frequency[shown]
    receptances = {n: h[shown] for n, h in receptances.items()}
    title = args.title or f"receptances at the left contact, 0–{args.frequency_max:g} Hz"
    receptance_panels(args.output + "_vertical", frequency, receptances, ["zz"], title)
    receptance_panels(args.output + "_lateral", frequency, receptances, ["yy", "yz"], title)
    top = peaks(frequency, np.abs(receptances["coupled.wheel.left.zz"]), 6)
    print(f"linear_receptances: wrote {args.output}_vertical.png/.pdf and {args.output}_lateral.png/.pdf; "
          "coupled vertical (wheel) peaks: " + ", ".join(f"{f:.0f} Hz ({m:.3e} m/N)" for f, m in top))


if __name__ == "__main__":
    main()
