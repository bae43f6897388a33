#!/usr/bin/python3
"""Tables and a figure of the realism sweep (results/sensitivity/realism.yaml): for each factor
level, the region term on and off, how the paper ladder tracked (rankings, worst velocity
correlation, joint and pelvis errors, lost and weak tracks) and whether any track hid a joint
more than 10 deg off for more than 10 frames behind statuses that were all "ok" (and, if so,
whether the frame-0 silhouette had said it could not check that joint), and the neighbour orders
stated at 0.9 or more that the truth orders the other way (of them, how many were not marked as
resting on a weak track: a confidence that lied). A second table gives the scores themselves: the
paper's and the de-biased against the truth's, and how many 95% intervals hold the truth.

  ./build/skiskill sweep results/sensitivity/realism.yaml --out DIR
  /usr/bin/python3 tools/realism_study.py DIR [--figure DIR/figures/realism.png] > table.md
"""
import argparse
import glob
import json
import os

from study_common import confident_wrong_orders, format_score_summary, score_rows, score_summary

FACTORS = [('init_error_rad', 'hand-fit error σ (deg)', lambda v: round(v * 180 / 3.14159265)),
           ('texture_contrast_grey', 'texture contrast (grey)', lambda v: round(v)),
           ('lighting', 'lighting', lambda v: 'on' if v else 'off'),
           ('image_scale', 'image scale', lambda v: v),
           ('fps', 'frame rate (fps)', lambda v: round(v)),
           ('jpeg_quality', 'JPEG quality (0 = none)', lambda v: round(v))]
BASELINE = {'init_error_rad': 0, 'texture_contrast_grey': 40, 'lighting': 0, 'image_scale': 1,
            'fps': 30, 'jpeg_quality': 0}


def load_cells(folder):
    cells = []
    for path in sorted(glob.glob(os.path.join(folder, 'cells', '*', 'cell.json'))):
        cells.append(json.load(open(path)))
    return cells


def varied(cell):
    """(factor, value) of the one factor the cell moves off the baseline; None for a baseline."""
    moved = [(f, v) for f, v in cell['values'].items() if f in BASELINE and v != BASELINE[f]]
    return moved[0] if moved else None


def variant(cell):
    """How the tracker ran: the region term on or off, the hand fit refined or not."""
    values = cell['values']
    on = values.get('region_weight', 1) > 0
    return ('on' if on else 'off') + (', hand fit refined' if values.get('refine_hand_fit') else '')


def summarise(cell):
    if cell.get('failed'):
        return {'failed': cell.get('message', '?')}
    skiers = cell.get('skiers', [])
    tracked = [s for s in skiers if not s.get('lost')]
    lost = len(skiers) - len(tracked)
    row = {'combined': cell.get('agreement', {}).get('combined', {}).get('agrees', False),
           'smoothness': cell.get('agreement', {}).get('smoothness', {}).get('agrees', False),
           'lost': lost, 'weak': sum(s['frames_weak'] > 0 for s in tracked)}
    if tracked:
        row['min_corr'] = min(min(v for v in s['velocity_correlation'].values() if v is not None)
                              for s in tracked)
        row['mean_joint'] = max(s['mean_joint_rmse_deg'] for s in tracked)
        row['max_joint'] = max(s['max_joint_rmse_deg'] for s in tracked)
        row['pelvis_cm'] = max(100 * s['pelvis_rmse_m'] for s in tracked)
    # A track that hides a joint 10 deg off for more than 10 frames behind all-"ok" frames.
    row['hidden'], row['hidden_said'] = 0, 0
    for s in tracked:
        if s['status'] == 'ok' and s['joints_off_10deg_over_10_frames']:
            row['hidden'] += 1
            if set(s['joints_off_10deg_over_10_frames']) <= set(s['undetermined_by_silhouette'] or []):
                row['hidden_said'] += 1
    orders = confident_wrong_orders(cell)
    row['wrong_orders'] = '%d (%d)' % orders if orders else '–'
    row['scores'] = score_summary(score_rows(cell))
    return row


def in_order(groups):
    """(condition name, tracker variant, row) of every group: the ideal case, then each factor's
    levels in FACTORS order; within a level the region term on before off."""
    order = [('baseline', 0)] + [(f, v) for f, _, _ in FACTORS
                                 for (g, v) in sorted(k for k in groups if k[0] == f)]
    labels = {f: (name, show) for f, name, show in FACTORS}
    for key in order:
        if key not in groups:
            continue
        name = 'ideal' if key[0] == 'baseline' else f'{labels[key[0]][0]} {labels[key[0]][1](key[1])}'
        for how in sorted(groups[key], key=lambda h: (h.startswith('off'), len(h))):
            yield name, how, groups[key][how]


def fmt(row, key, spec):
    return format(row[key], spec) if key in row else '–'


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('folder')
    parser.add_argument('--figure', help='PNG to write (matplotlib)')
    args = parser.parse_args()
    cells = load_cells(args.folder)
    groups = {}
    for cell in cells:
        key = varied(cell) or ('baseline', 0)
        groups.setdefault(key, {})[variant(cell)] = summarise(cell)
    print('| condition | region term | combined / smoothness rank right | tracks lost / with weak '
          'frames | worst velocity corr. | mean joint RMSE, worst skier (deg) | worst joint RMSE '
          '(deg) | pelvis RMSE, worst (cm) | all-"ok" tracks hiding a joint > 10 deg off > 10 '
          'frames (of them, named undetermined at frame 0) | wrong orders stated ≥ 0.9 (of them, '
          'not marked as on a weak track) |')
    print('| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |')
    for name, how, r in in_order(groups):
        if 'failed' in r:
            print(f'| {name} | {how} | refused: {r["failed"]} | | | | | | | |')
            continue
        print(f'| {name} | {how} | '
              f'{"yes" if r["combined"] else "no"} / {"yes" if r["smoothness"] else "no"} | '
              f'{r["lost"]} / {r["weak"]} | {fmt(r, "min_corr", ".3f")} | '
              f'{fmt(r, "mean_joint", ".2f")} | {fmt(r, "max_joint", ".1f")} | '
              f'{fmt(r, "pelvis_cm", ".1f")} | {r["hidden"]} ({r["hidden_said"]}) | '
              f'{r["wrong_orders"]} |')
    # The scores themselves (issue #14): the paper's and the de-biased against the truth's, over
    # the four skiers and the three interval presets, and the 95% intervals' coverage.
    print('\nScores (similarity, smoothness, combined; four skiers):\n')
    print('| condition | region term | paper score − truth, worst | de-biased − truth, worst | '
          'de-biased within 0.02 / 0.05 of the truth | intervals holding the truth, tracks '
          'without weak frames | the same, weak tracks (no coverage claimed) |')
    print('| --- | --- | --- | --- | --- | --- | --- |')
    for name, how, r in in_order(groups):
        if 'failed' not in r:
            print(f'| {name} | {how} | {format_score_summary(r["scores"])} |')
    if args.figure:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(2, 3, figsize=(12, 7))
        for ax, (factor, title, show) in zip(axes.flat, FACTORS):
            for how, style in (('on', 'o-'), ('off', 's--'), ('on, hand fit refined', 'd:')):
                xs, ys = [], []
                points = [(BASELINE[factor], groups.get(('baseline', 0), {}).get(how))]
                points += [(v, groups[(f, v)].get(how)) for (f, v) in groups if f == factor]
                for x, r in sorted(points, key=lambda p: p[0]):
                    if r is not None:
                        xs.append(x * 180 / 3.14159265 if factor == 'init_error_rad' else x)
                        usable = 'failed' not in r and r['lost'] == 0
                        ys.append(r.get('min_corr', float('nan')) if usable else float('nan'))
                if any(y == y for y in ys):
                    ax.plot(xs, ys, style, label=f'region term {how}')
            ax.set_title(title)
            ax.set_ylim(-0.3, 1.02)
            ax.axhline(0.95, color='grey', lw=0.5)
            ax.set_ylabel('worst velocity correlation')
            ax.set_xlabel('(no point: a track lost or the hand fit refused)', fontsize=8)
        axes.flat[0].legend(loc='lower left')
        fig.suptitle('Paper ladder, one factor at a time away from the ideal case')
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(args.figure)), exist_ok=True)
        fig.savefig(args.figure, dpi=90)


if __name__ == '__main__':
    main()
