#!/usr/bin/python3
"""Table and figures of the coupled wheelset/track study (docs/validation.md, "The coupled wheelset/two-rail
model"; docs/usage.md, make wheelset-track-study).

Reads in --dir, for each pair k of --wheelset-modes and --rail-modes, w<wheelset>-r<rail>.<scheme>.coupled.h5
for the schemes decoupled-foh and newmark, each with its <run>.time (/usr/bin/time -f '%e %M': the tool's
whole wall time in s and its peak resident memory in KiB), and with --dormand-prince the Dormand–Prince run
at the largest pair (most modes in all: modes = wheelset + 2 rail). A run missing, of another schema or of
other mode counts than its name is an error naming the file.

The discrepancy of a run is ‖u − u_ref‖₂/‖u_ref‖₂ over the series (formulation §4) of the left wheel's vertical
contact-node displacement (left/wheel_displacement, z) against the run of the same scheme at the largest pair:
the truncation error (and the difference of the scheme's own error at the two mode counts).
`discrepancy_dp`, against the Dormand–Prince run at the largest pair (empty without it), holds at the largest
pair the scheme's own time-discretisation error alone.

Writes the CSV (-o; one row per run: scheme, modes_wheelset, modes_rail, modes, wall_s, setup_s, stepping_s,
steps, discrepancy, discrepancy_dp, peak_rss_mb) and the figures next to it: study_time_series.png (the study's
fig. 7: the left normal force and the left wheel's vertical displacement of the schemes at the largest pair),
study_modes_wall.png, study_modes_discrepancy.png and study_wall_discrepancy.png (its fig. 8 a–c).
"""
import argparse
import os

from mode_study import discrepancy, log_figure, scheme_series, time_series_panels, write_csv
from wheelset_track_summary import read_coupled

VERTICAL = 2  # wheel_displacement columns x, y, z
NORMAL = 0  # contact_forces columns: normal, longitudinal, lateral
SCHEMES = ["decoupled-foh", "newmark"]
REFERENCE = "dormand-prince"
LABELS = {"decoupled-foh": "decoupled FOH", "newmark": "Newmark",
          "dormand-prince": "Dormand–Prince (RelTol 1e-8, AbsTol 1e-14)"}
STYLES = {"decoupled-foh": "o-", "newmark": "^-"}


def run_name(pair, scheme):
    return f"w{pair[0]}-r{pair[1]}.{scheme}"


def read_time(path):
    """Elapsed seconds and peak resident MiB from /usr/bin/time -f '%e %M' (its last line)."""
    try:
        with open(path) as f:
            elapsed, peak_kib = f.read().strip().splitlines()[-1].split()
        return float(elapsed), float(peak_kib) / 1024
    except (OSError, IndexError, ValueError) as error:
        raise SystemExit(f"{path}: not an '/usr/bin/time -f \"%e %M\"' record ({error})")


def read_run(directory, pair, scheme):
    path = os.path.join(directory, run_name(pair, scheme) + ".coupled.h5")
    run = read_coupled(path)
    if (int(run["wheelset_modes"]), int(run["rail_modes"])) != pair:
        raise SystemExit(f"{path}: {run['wheelset_modes']} wheelset and {run['rail_modes']} rail modes, "
                         f"its name says {pair[0]} and {pair[1]}")
    run["wall_s"], run["peak_rss_mb"] = read_time(os.path.join(directory, run_name(pair, scheme) + ".time"))
    return run


def vertical(run):
    return run["left"]["wheel"][:, VERTICAL]


def row(scheme, pair, run, reference, dp_reference):
    what = f"wheelset_track_study: {run_name(pair, scheme)}"
    return {"scheme": scheme, "modes_wheelset": pair[0], "modes_rail": pair[1], "modes": pair[0] + 2 * pair[1],
            "wall_s": run["wall_s"], "setup_s": float(run["setup_seconds"]),
            "stepping_s": float(run["stepping_seconds"]), "steps": int(run["steps"]),
            "discrepancy": discrepancy(vertical(run), vertical(reference), what),
            "discrepancy_dp": "" if dp_reference is None else discrepancy(vertical(run), vertical(dp_reference), what),
            "peak_rss_mb": run["peak_rss_mb"]}


SHOWN_SECONDS = 0.05  # the time series' last 50 ms: the quick run whole, a readable stretch of the paper's 1 s


def time_series_figure(path, runs, largest):
    """The study's fig. 7: the schemes at the largest pair, the left contact's normal force and wheel, over
    the runs' last SHOWN_SECONDS."""
    def draw(top, bottom):
        for scheme, run in runs.items():
            style = {"ls": "--"} if scheme == REFERENCE else {}
            shown = run["time"] >= run["time"][-1] - SHOWN_SECONDS
            time = 1e3 * run["time"][shown]
            top.plot(time, 1e-3 * run["left"]["forces"][shown, NORMAL], label=LABELS[scheme], lw=0.8, **style)
            bottom.plot(time, 1e6 * vertical(run)[shown], label=LABELS[scheme], lw=0.8, **style)

    time_series_panels(path, f"{largest[0]} wheelset + 2 × {largest[1]} rail modes + static corrections",
                       "left normal force (kN)", "left wheel, vertical displacement (µm)", "time (ms)", draw)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dir", required=True)
    parser.add_argument("--wheelset-modes", type=int, nargs="+", required=True)
    parser.add_argument("--rail-modes", type=int, nargs="+", required=True)
    parser.add_argument("--dormand-prince", action="store_true", help="a Dormand–Prince run at the largest pair")
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args()
    if len(args.wheelset_modes) != len(args.rail_modes):
        parser.error("--wheelset-modes and --rail-modes pair up: as many of each")

    pairs = sorted(set(zip(args.wheelset_modes, args.rail_modes)), key=lambda p: (p[0] + 2 * p[1], p))
    largest = pairs[-1]
    runs = {(s, p): read_run(args.dir, p, s) for s in SCHEMES for p in pairs}
    dp_reference = read_run(args.dir, largest, REFERENCE) if args.dormand_prince else None
    rows = [row(s, p, runs[(s, p)], runs[(s, largest)], dp_reference) for s in SCHEMES for p in pairs]
    if dp_reference is not None:
        rows.append(row(REFERENCE, largest, dp_reference, dp_reference, dp_reference))
    write_csv(args.output, rows)

    def series(x_key, y_key):
        return scheme_series(rows, SCHEMES, x_key, y_key)

    d = args.dir
    reference = f"the scheme at {largest[0] + 2 * largest[1]} modes"
    log_figure(os.path.join(d, "study_modes_wall.png"), "number of modes (wheelset + 2 rails)",
               "wall time of the run (s)", series("modes", "wall_s"), LABELS, STYLES)
    log_figure(os.path.join(d, "study_modes_discrepancy.png"), "number of modes (wheelset + 2 rails)",
               f"discrepancy against {reference}", series("modes", "discrepancy"), LABELS, STYLES)
    log_figure(os.path.join(d, "study_wall_discrepancy.png"), "wall time of the run (s)",
               f"discrepancy against {reference}", series("wall_s", "discrepancy"), LABELS, STYLES, logx=True)
    at_largest = {s: runs[(s, largest)] for s in SCHEMES}
    if dp_reference is not None:
        at_largest[REFERENCE] = dp_reference
    time_series_figure(os.path.join(d, "study_time_series.png"), at_largest, largest)

    by = {(r["scheme"], r["modes"]): r for r in rows}
    modes = largest[0] + 2 * largest[1]
    print(f"wheelset_track_study: wrote {args.output} ({len(rows)} runs); at {modes} modes: " + ", ".join(
        f"{s} {by[(s, modes)]['wall_s']:.2f} s wall, {by[(s, modes)]['stepping_s']:.2f} s stepping" +
        (f", {by[(s, modes)]['discrepancy_dp']:.2e} against Dormand–Prince" if dp_reference is not None else "")
        for s in SCHEMES))


if __name__ == "__main__":
    main()
