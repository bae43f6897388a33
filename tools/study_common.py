"""What the study scripts of tools/ share: the evaluated motions, reading skiskill's CSV files into
numpy columns, and counting the orders a sweep cell stated wrongly."""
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


def confident_wrong_orders(cell, level=0.9):
    """A sweep cell's neighbour orders (cell.json `order_probability`, every preset) stated at
    `level` or more that the truth's scores order the other way: (how many, how many of them were
    on tracks all "ok", i.e. not marked `rests_on_weak_track`: a confidence that lied); None for a
    cell.json older than those fields."""
    if 'order_probability' not in cell:
        return None
    wrong, unmarked = 0, 0
    for orders in cell.get('order_probability', {}).values():
        for order in orders:
            if order['probability'] >= level and order['right_in_truth'] is False:
                wrong += 1
                unmarked += not order['rests_on_weak_track']
    return wrong, unmarked
