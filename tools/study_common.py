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


def score_rows(cell):
    """A sweep cell's scores per tracked skier and interval preset (cell.json `skiers[].scores`):
    dicts with skier, preset, tracked, truth, debiased, lower, upper (numbers or None) and weak (the
    track's weak_track: its interval claims no coverage). Empty for a cell.json older than those
    fields, or a failed cell."""
    rows = []
    for skier in cell.get('skiers', []):
        if skier.get('lost') or 'scores' not in skier:
            continue
        for preset, s in skier['scores'].items():
            rows.append(dict(s, skier=skier['name'], preset=preset, weak=skier['weak_track']))
    return rows


def score_summary(rows):
    """What score_rows say together: the worst error of the paper's score and of the de-biased one
    against the truth's, how many de-biased scores are within 0.02 and 0.05 of it, and how many
    intervals hold it, on tracks without weak frames (where coverage is claimed) and on weak ones.
    None when there are no rows."""
    if not rows:
        return None
    have = [r for r in rows if r['tracked'] is not None and r['truth'] is not None]
    debiased = [r for r in have if r['debiased'] is not None]
    out = {'n': len(have), 'n_debiased': len(debiased)}
    out['paper_worst'] = max((r['tracked'] - r['truth'] for r in have), key=abs, default=None)
    out['debiased_worst'] = max((r['debiased'] - r['truth'] for r in debiased), key=abs,
                                default=None)
    out['within_002'] = sum(abs(r['debiased'] - r['truth']) <= 0.02 for r in debiased)
    out['within_005'] = sum(abs(r['debiased'] - r['truth']) <= 0.05 for r in debiased)
    for kind, weak in (('ok', False), ('weak', True)):
        some = [r for r in debiased if r['weak'] == weak and r['lower'] is not None]
        out[f'n_{kind}'] = len(some)
        out[f'covered_{kind}'] = sum(r['lower'] <= r['truth'] <= r['upper'] for r in some)
    return out


def format_score_summary(summary):
    """Markdown cells: paper error, de-biased error, within 0.02 / 0.05, coverage ok, coverage weak."""
    if summary is None:
        return '– | – | – | – | –'
    signed = lambda v: '–' if v is None else f'{v:+.3f}'
    return (f'{signed(summary["paper_worst"])} | {signed(summary["debiased_worst"])} | '
            f'{summary["within_002"]} / {summary["within_005"]} of {summary["n_debiased"]} | '
            f'{summary["covered_ok"]} of {summary["n_ok"]} | '
            f'{summary["covered_weak"]} of {summary["n_weak"]}')
