"""Reading the CSVs of railmodal-linear (docs/usage.md, "The linearised model"): the receptance table of
`railmodal-linear receptance` and the eigenvalue table of `railmodal-linear stability`. A missing file or
column, a value that is not a finite number, or a table without rows is a SystemExit naming the file."""
import csv

import numpy as np

# The receptance NAMEs of the table (model frame: y lateral to the left, z up; "yz" = force along z,
# response along y; "left_right" = force at the left contact node, response at the right one).
WHEELSET = ["wheelset.left.zz", "wheelset.left.yy", "wheelset.left.yz", "wheelset.left_right.zz"]
TRACK = ["track.left.zz", "track.left.yy", "track.left.yz"]
COUPLED_WHEEL = ["coupled.wheel.left.zz", "coupled.wheel.left.yy", "coupled.wheel.left.yz",
                 "coupled.wheel.left_right.zz"]
COUPLED_RAIL = ["coupled.rail.left.zz", "coupled.rail.left.yy", "coupled.rail.left.yz"]
RECEPTANCES = WHEELSET + TRACK + COUPLED_WHEEL + COUPLED_RAIL

STABILITY_COLUMNS = ["speed_m_s", "real_per_s", "frequency_hz", "damping_ratio", "wheelset_share",
                     "left_rail_share", "right_rail_share", "unstable"]


def read_columns(path, columns):
    """{column: float array} of the named columns of the CSV at `path`, every value finite."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in columns if c not in (reader.fieldnames or [])]
            if missing:
                raise SystemExit(f"{path}: missing columns {', '.join(missing)}")
            rows = list(reader)
    except OSError as error:
        raise SystemExit(f"{path}: not readable ({error})")
    if not rows:
        raise SystemExit(f"{path}: no rows")
    table = {}
    for c in columns:
        try:
            values = np.array([float(row[c]) for row in rows])
        except (TypeError, ValueError) as error:
            raise SystemExit(f"{path}: column {c}: not a number ({error})")
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise SystemExit(f"{path}: column {c}: non-finite value {values[bad[0]]} on data row {bad[0] + 1}")
        table[c] = values
    return table


def read_receptances(path, names=RECEPTANCES):
    """(frequencies in Hz, {NAME: complex receptance H = magnitude e^{i phase}, m/N}) of a receptance CSV."""
    columns = ["frequency_hz"] + [f"{n}.{part}" for n in names for part in ("magnitude", "phase")]
    table = read_columns(path, columns)
    frequency = table["frequency_hz"]
    if not np.all(np.diff(frequency) > 0):
        raise SystemExit(f"{path}: frequency_hz does not increase strictly")
    return frequency, {n: table[n + ".magnitude"] * np.exp(1j * table[n + ".phase"]) for n in names}


def read_stability(path):
    """{column: array} of a stability CSV; `unstable` as booleans."""
    table = read_columns(path, STABILITY_COLUMNS)
    flags = table["unstable"]
    if not np.all((flags == 0) | (flags == 1)):
        raise SystemExit(f"{path}: column unstable: values other than 0 and 1")
    table["unstable"] = flags == 1
    return table
