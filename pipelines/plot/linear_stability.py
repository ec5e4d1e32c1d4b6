#!/usr/bin/python3
"""Stability of the linearised wheelset/track model from a CSV of `railmodal-linear stability` (docs/usage.md,
"The linearised model"; one row per coupled eigenvalue λ = real + 2πi f, 0 ≤ f, at each speed).

Writes <prefix>_map.png/.pdf, the eigenvalue map at one speed (--speed, default the largest): frequency against
real part (growth rate), coloured by the wheelset's energy share, the unstable ones (real part > 0) ringed; and
<prefix>_speed.png/.pdf, the real part against speed of the --tracks eigenvalues of the largest real parts at
that speed, each followed to the neighbouring speeds by the nearest eigenvalue of the same body content (an
optimal one-to-one matching of the tracks to the eigenvalues at the next speed, its cost |Δλ| + |λ| |Δs_w|, λ =
Re λ + 2πi f, s_w the wheelset's energy share: by frequency or |Δλ| alone, the quick case's unstable 730 Hz
wheel mode jumped to rail modes a few Hz away). Prints the table of the unstable eigenvalues:
speed, growth rate, frequency, damping ratio and energy shares.
"""
import argparse

import matplotlib
import numpy as np
from scipy.optimize import linear_sum_assignment

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from linear_csv import read_stability  # noqa: E402
from mode_study import save_png_and_pdf  # noqa: E402


def at_speed(table, speed):
    """The rows of one speed, as a dict of arrays."""
    rows = table["speed_m_s"] == speed
    return {key: values[rows] for key, values in table.items()}


def eigenvalue_map(root, rows, speed):
    fig, ax = plt.subplots(figsize=(7.0, 5.0))
    points = ax.scatter(rows["real_per_s"], rows["frequency_hz"], c=rows["wheelset_share"], cmap="viridis",
                        vmin=0.0, vmax=1.0, s=14, zorder=3)
    unstable = rows["unstable"]
    if np.any(unstable):
        ax.scatter(rows["real_per_s"][unstable], rows["frequency_hz"][unstable], s=90, facecolors="none",
                   edgecolors="C3", linewidths=1.2, zorder=4, label=f"unstable ({np.count_nonzero(unstable)})")
        ax.legend(loc="upper left", fontsize=8)
    ax.axvline(0.0, color="k", lw=0.6)
    fig.colorbar(points, ax=ax, label="wheelset energy share")
    # Growth rates of a few 1/s beside decay rates of 10³ 1/s: logarithmic both ways, linear within the
    # smallest |Re λ| (its decade).
    smallest = float(np.percentile(np.abs(rows["real_per_s"]), 5))
    ax.set_xscale("symlog", linthresh=10.0 ** np.floor(np.log10(max(smallest, 1e-6))), linscale=2.0)
    ax.set_xlabel("real part of λ (growth rate, 1/s)")
    ax.set_ylabel("frequency (Hz)")
    ax.set_title(f"coupled eigenvalues at V = {speed:g} m/s")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save_png_and_pdf(fig, root)


def tracks(table, speeds, reference, count):
    """count tracks of (real part, frequency) per speed, of the eigenvalues of the largest real parts at
    `reference`. Every eigenvalue of the table is tracked, matched outwards from `reference` to the other speeds by
    the cost |Δλ| + |λ| |Δs_w| in one assignment per speed: a close pair moving together (the 395/396 Hz wheelset
    pair of the paper case, 0.8 Hz apart, moves 5 Hz between 76.7 and 83.3 m/s) then keeps its order, which the
    chosen tracks alone, matched among themselves, would not. NaN where a speed has fewer eigenvalues."""
    k = speeds.index(reference)
    start = at_speed(table, reference)
    ranked = np.argsort(start["real_per_s"])[::-1]
    real = np.full((len(speeds), ranked.size), np.nan)
    frequency = np.full_like(real, np.nan)
    real[k], frequency[k] = start["real_per_s"][ranked], start["frequency_hz"][ranked]
    start_share = start["wheelset_share"][ranked]
    for order in (range(k + 1, len(speeds)), range(k - 1, -1, -1)):
        # Each track's λ and wheelset share at the last speed it was matched at.
        last, share = real[k] + 2j * np.pi * frequency[k], start_share.copy()
        for i in order:
            rows = at_speed(table, speeds[i])
            candidates = rows["real_per_s"] + 2j * np.pi * rows["frequency_hz"]
            cost = (np.abs(last[:, None] - candidates[None, :])
                    + np.abs(last)[:, None] * np.abs(share[:, None] - rows["wheelset_share"][None, :]))
            track, match = linear_sum_assignment(cost)
            real[i, track], frequency[i, track] = rows["real_per_s"][match], rows["frequency_hz"][match]
            last[track], share[track] = candidates[match], rows["wheelset_share"][match]
    return real[:, :count], frequency[:, :count]


def speed_figure(root, speeds, real, frequency, reference):
    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    for j in range(real.shape[1]):
        label = f"{frequency[speeds.index(reference), j]:.0f} Hz at {reference:g} m/s"
        ax.plot(speeds, real[:, j], "o-", markersize=3, lw=0.9, label=label)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("speed (m/s)")
    ax.set_ylabel("real part of λ (1/s)")
    ax.set_title("the eigenvalues of the largest real parts, tracked over speed")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    save_png_and_pdf(fig, root)


def print_unstable(table):
    unstable = np.flatnonzero(table["unstable"])
    if unstable.size == 0:
        print("linear_stability: no unstable eigenvalue at any speed")
        return
    print(f"linear_stability: {unstable.size} unstable eigenvalues")
    print(" V (m/s)  growth (1/s)   f (Hz)   damping ratio  wheelset  left rail  right rail")
    order = sorted(unstable, key=lambda i: (table["speed_m_s"][i], -table["real_per_s"][i]))
    for i in order:
        print(f"{table['speed_m_s'][i]:8.3f}  {table['real_per_s'][i]:12.5g}  {table['frequency_hz'][i]:8.2f}  "
              f"{table['damping_ratio'][i]:13.3e}  {table['wheelset_share'][i]:8.3f}  "
              f"{table['left_rail_share'][i]:9.3f}  {table['right_rail_share'][i]:10.3f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", help="railmodal-linear stability output")
    parser.add_argument("-o", "--output", required=True, help="prefix of the figures")
    parser.add_argument("--speed", type=float, help="m/s, a speed of the table (default: the largest)")
    parser.add_argument("--tracks", type=int, default=6, help="eigenvalues followed over speed (default 6)")
    args = parser.parse_args()
    if not args.tracks >= 1:
        parser.error("--tracks must be ≥ 1")
    table = read_stability(args.csv)
    speeds = sorted(set(table["speed_m_s"].tolist()))
    reference = speeds[-1] if args.speed is None else args.speed
    if reference not in speeds:
        raise SystemExit(f"{args.csv}: no eigenvalues at {reference:g} m/s (speeds: "
                         + ", ".join(f"{v:g}" for v in speeds) + ")")
    eigenvalue_map(args.output + "_map", at_speed(table, reference), reference)
    real, frequency = tracks(table, speeds, reference, args.tracks)
    speed_figure(args.output + "_speed", speeds, real, frequency, reference)
    print(f"linear_stability: wrote {args.output}_map.png/.pdf and {args.output}_speed.png/.pdf "
          f"({len(speeds)} speeds, {table['speed_m_s'].size} eigenvalues)")
    print_unstable(table)


if __name__ == "__main__":
    main()
