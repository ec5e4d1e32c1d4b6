"""Shared by the mode-count studies (rail_study.py, wheelset_track_study.py): the discrepancy of formulation
§4, atomic CSV and JSON outputs, and the scheme-by-scheme log plots of the study's fig. 8."""
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def discrepancy(u, reference, what):
    """||u - u_ref||_2 / ||u_ref||_2 over the series (formulation §4); `what` names the script and the run."""
    if u.shape != reference.shape:
        raise SystemExit(f"{what}: {u.size} samples against the reference's {reference.size}")
    return float(np.linalg.norm(u - reference) / np.linalg.norm(reference))


def write_csv(path, rows):
    """The rows (dicts with the same keys) as a CSV, replaced at once so that a reader never sees half of it."""
    with open(path + ".tmp", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    os.replace(path + ".tmp", path)


def write_json(path, value):
    with open(path + ".tmp", "w") as f:
        json.dump(value, f, indent=2)
    os.replace(path + ".tmp", path)


def scheme_series(rows, schemes, x_key, y_key):
    """Per scheme the (x, y) of its rows in order of `modes`, leaving out the points a log axis cannot show
    (the reference run's discrepancy 0, an empty value)."""
    series = {}
    for scheme in schemes:
        kept = sorted((r for r in rows if r["scheme"] == scheme and isinstance(r[y_key], float) and r[y_key] > 0),
                      key=lambda r: r["modes"])
        series[scheme] = ([r[x_key] for r in kept], [r[y_key] for r in kept])
    return series


def log_figure(path, xlabel, ylabel, series, labels, styles, logx=False):
    """One line per scheme of `series` (scheme: (x, y)), y on a log axis; written under a temporary name and
    moved into place."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for scheme, (x, y) in series.items():
        ax.plot(x, y, styles[scheme], label=labels[scheme], markersize=4)
    ax.set_yscale("log")
    if logx:
        ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    save_figure(fig, path)


def time_series_panels(path, title, top_ylabel, bottom_ylabel, xlabel, draw):
    """Two stacked panels on one time axis (the study's fig. 7): `draw(top, bottom)` plots the schemes' lines,
    then the labels, grids and legends, and the figure is saved."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True)
    draw(top, bottom)
    top.set_ylabel(top_ylabel)
    top.set_title(title)
    bottom.set_ylabel(bottom_ylabel)
    bottom.set_xlabel(xlabel)
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


def save_figure(fig, path, close=True):
    root, extension = os.path.splitext(path)
    fig.savefig(root + ".tmp" + extension, dpi=120)
    if close:
        plt.close(fig)
    os.replace(root + ".tmp" + extension, path)


def save_png_and_pdf(fig, root):
    """The figure as root.png and root.pdf, then closed."""
    save_figure(fig, root + ".pdf", close=False)
    save_figure(fig, root + ".png")
