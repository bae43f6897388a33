#!/usr/bin/python3
"""A table of a real-camera sweep (results/sensitivity/real_camera.yaml and
real_camera_smoothness.yaml): per draw of the hand-fit error and the noise, whether the ladder's
checked rankings came out right, how its tracks did against the truth, what they said of themselves,
and the neighbour orders stated at 0.9 or more that the truth orders the other way (and of those,
how many were not marked as resting on a weak track: a confidence that lied). A second table
gives the scores themselves: the paper's and the de-biased against the truth's, and how many 95%
intervals hold the truth.

  ./build/skiskill sweep results/sensitivity/real_camera.yaml --out DIR
  /usr/bin/python3 tools/real_camera_study.py DIR [DIR...] [--figure PNG] > table.md

With --figure, each skier's smoothness from pixels against the truth's, per draw, for every folder
given: how far the real camera moves the scores, and in which direction.
"""
import argparse
import glob
import json
import os

from study_common import confident_wrong_orders, format_score_summary, score_rows, score_summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('folders', nargs='+')
    parser.add_argument('--figure', help='PNG to write (matplotlib)')
    args = parser.parse_args()
    points = {}
    for folder in args.folders:
        print(f'\n{folder}:\n')
        points[folder] = table(folder)
    if args.figure:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 6))
        for (folder, pairs), marker in zip(points.items(), 'os^d'):
            ax.plot([p[0] for p in pairs], [p[1] for p in pairs], marker, alpha=0.7,
                    label=os.path.basename(os.path.normpath(folder)))
        ax.plot([0, 1], [0, 1], color='grey', lw=0.8)
        ax.set_xlabel('smoothness (eq. 11), from the truth')
        ax.set_ylabel('smoothness (eq. 11), from pixels')
        ax.set_xlim(0, 1.02)
        ax.set_ylim(0, 1.02)
        ax.legend(loc='upper left')
        ax.set_title('Real camera: each skier, each draw (tracks reaching the end)')
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(args.figure)), exist_ok=True)
        fig.savefig(args.figure, dpi=90)


def table(folder):
    """Prints one folder's table; returns (true, tracked) smoothness of every tracked skier."""
    points = []
    scores = []
    print('| cell (hand-fit seed / noise seed) | checked rankings right | tracks lost / weak | worst velocity '
          'corr. | mean joint RMSE, worst skier (deg) | pelvis RMSE, worst (cm) | smoothness error, '
          'worst (tracked − true) | wrong orders stated ≥ 0.9 (not marked weak) |')
    print('| --- | --- | --- | --- | --- | --- | --- | --- |')
    for path in sorted(glob.glob(os.path.join(folder, 'cells', '*', 'cell.json'))):
        cell = json.load(open(path))
        values = cell['values']
        if set(values) == {'init_error_seed', 'degrade_seed'}:
            seeds = '%d / %d' % (values['init_error_seed'], values['degrade_seed'])
        else:  # another sweep over the same ladders: the cell's factors by name
            seeds = ', '.join('%s %g' % (k, v) for k, v in values.items())
        if cell.get('failed'):
            print(f'| {seeds} | failed: {cell.get("message", "?")} | | | | | | |')
            continue
        tracked = [s for s in cell['skiers'] if not s.get('lost')]
        points += [(s['smoothness_truth'], s['smoothness_tracked']) for s in tracked]
        # Both ladders check smoothness and combined (their ladder.yaml).
        right = all(a['agrees'] and a['matches_truth'] for p, a in cell['agreement'].items()
                    if p in ('smoothness', 'combined'))
        wrong, unmarked = confident_wrong_orders(cell) or (0, 0)
        worst_corr = min((min(v for v in s['velocity_correlation'].values() if v is not None)
                          for s in tracked), default=float('nan'))
        joint = max((s['mean_joint_rmse_deg'] for s in tracked), default=float('nan'))
        pelvis = max((100 * s['pelvis_rmse_m'] for s in tracked), default=float('nan'))
        smooth = max((s['smoothness_tracked'] - s['smoothness_truth'] for s in tracked),
                     key=abs, default=float('nan'))
        lost = len(cell['skiers']) - len(tracked)
        weak = sum(s['status'] != 'ok' for s in tracked)
        print(f'| {seeds} | {"yes" if right and not lost else "no"} | {lost} / {weak} | '
              f'{worst_corr:.3f} | {joint:.1f} | {pelvis:.1f} | {smooth:+.3f} | '
              f'{wrong} ({unmarked}) |')
        scores.append((seeds, score_rows(cell)))
    # The scores themselves (issue #14's 0.05 under the real camera): the paper's and the de-biased
    # against the truth's, over the tracked skiers and the three interval presets.
    print('\n| cell (hand-fit seed / noise seed) | paper score − truth, worst | de-biased − truth, worst | '
          'de-biased within 0.02 / 0.05 of the truth | intervals holding the truth, tracks '
          'without weak frames | the same, weak tracks (no coverage claimed) |')
    print('| --- | --- | --- | --- | --- | --- |')
    every = []
    for seeds, rows in scores:
        every += rows
        print(f'| {seeds} | {format_score_summary(score_summary(rows))} |')
    print(f'| all | {format_score_summary(score_summary(every))} |')
    for preset in ('similarity', 'smoothness', 'combined'):
        some = [r for r in every if r['preset'] == preset]
        print(f'| all, {preset} | {format_score_summary(score_summary(some))} |')
    return points


if __name__ == '__main__':
    main()
