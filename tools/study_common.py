"""What tools/condition_study.py and tools/rough_start_study.py share: the evaluated motions and
reading skiskill's CSV files into numpy columns."""
import csv

import numpy as np

# The 11 motions eq. 11 scores (common/dof.h's kSmoothnessMotions).
EVALUATED = ['r_upper_leg.rx', 'r_upper_leg.ry', 'r_upper_leg.rz', 'r_lower_leg.ry',
             'l_upper_leg.rx', 'l_upper_leg.ry', 'l_upper_leg.rz', 'l_lower_leg.ry',
             'trunk.ty', 'trunk.tz', 'trunk.rz']


def load(path):
    """A CSV with a header as {column: numpy array}."""
    rows = list(csv.DictReader(open(path)))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def statuses(diagnostics_csv):
    """How many frames of each status (ok, weak, lost) a diagnostics.csv holds."""
    counts = {}
    for row in csv.DictReader(open(diagnostics_csv)):
        counts[row['status']] = counts.get(row['status'], 0) + 1
    return counts
