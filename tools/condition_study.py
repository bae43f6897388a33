#!/usr/bin/python3
"""How well `skiskill track` follows skiers under one rendering condition: renders each skier of a
scenario folder with the condition added to its scenario, tracks it (with any extra track flags),
and prints, per skier, the worst and mean velocity correlation over the 11 evaluated motions, the
joint position RMSE (mean and worst, degrees), the worst pelvis error, and the frames' statuses.
The numbers of docs/tracker.md's tables come from it.

  /usr/bin/python3 tools/condition_study.py --condition lighting --out /tmp/study \\
      [--skiers scenarios/paper:expert_a,expert_b,intermediate,beginner] [-- --brightness]

Renders are kept in --out and reused; each track flag set gets its own track folder.
"""
import argparse
import csv
import math
import os
import subprocess
import sys

import numpy as np

from study_common import EVALUATED, load, statuses

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# What each condition adds to a scenario (scenarios/README.md's keys).
CONDITIONS = {
    'ideal': '',
    'lighting': 'render: {lighting: true}\n',
    'plain': 'render: {texture: {contrast_grey: 10, feature_size_m: 0.1}}\n',
    'lighting_plain': 'render: {lighting: true, texture: {contrast_grey: 20, feature_size_m: 0.06}}\n',
    # The real camera's sensor and lens (tools/make_realistic.py's degrade block), nothing else.
    'sensor': 'degrade: {blur_sigma_px: 0.7, motion_blur_samples: 8, shutter_fraction: 0.5, '
              'noise_sigma_grey: 3, poisson_gain: 20, jpeg_quality: 75}\n',
}


def silhouette_minima(path):
    """The smallest silhouette_iou and worst_part_foreground of a diagnostics.csv ('-' if none)."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    def smallest(column):
        values = [float(r[column]) for r in rows if r.get(column) not in (None, '', 'nan')]
        return f'{min(values):.3f}' if values else '-'
    return smallest('silhouette_iou'), smallest('worst_part_foreground')



def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--condition', choices=sorted(CONDITIONS), required=True)
    parser.add_argument('--out', required=True, help='scratch folder (renders are reused)')
    parser.add_argument('--skiers', default='scenarios/paper:expert_a,expert_b,intermediate,beginner',
                        help='FOLDER:NAME,NAME,... (scenario files FOLDER/NAME.yaml)')
    parser.add_argument('--skiskill', default=os.path.join(ROOT, 'build', 'skiskill'))
    parser.add_argument('track_flags', nargs='*', help='extra `skiskill track` flags (after --)')
    args = parser.parse_args()
    folder, names = args.skiers.split(':')
    os.makedirs(args.out, exist_ok=True)
    tag = '_'.join(f.strip('-') for f in args.track_flags) or 'default'
    for name in names.split(','):
        frames = os.path.join(args.out, f'{args.condition}_{name}')
        if not os.path.exists(os.path.join(frames, 'truth.csv')):
            scenario = frames + '.yaml'
            with open(os.path.join(ROOT, folder, name + '.yaml')) as f:
                text = f.read()
            with open(scenario, 'w') as f:
                f.write(text + '\n' + CONDITIONS[args.condition])
            subprocess.run([args.skiskill, 'render', scenario, '--out', frames, '--quiet'], check=True)
        track = f'{frames}_track_{tag}'
        run = subprocess.run([args.skiskill, 'track', frames, '--out', track, '--quiet'] +
                             args.track_flags, capture_output=True, text=True)
        if run.returncode == 2:
            sys.exit(run.stderr)
        counts = statuses(os.path.join(track, 'diagnostics.csv'))
        if not os.path.exists(os.path.join(track, 'velocity.csv')):
            print(f'{name:13s} no track {counts}')
            continue
        true_v, tracked_v = load(os.path.join(frames, 'velocity.csv')), load(os.path.join(track, 'velocity.csv'))
        true_q, tracked_q = load(os.path.join(frames, 'truth.csv')), load(os.path.join(track, 'track.csv'))
        n = min(len(true_v['t']), len(tracked_v['t']))
        corr = {k: np.corrcoef(true_v[k][:n], tracked_v[k][:n])[0, 1] for k in EVALUATED}
        joints = [math.degrees(np.sqrt(np.mean((true_q[k][:n] - tracked_q[k][:n]) ** 2)))
                  for k in true_q if k != 't' and not k.startswith('trunk.t')]
        pelvis = max(np.sqrt(sum((true_q[k][:n] - tracked_q[k][:n]) ** 2
                                 for k in ('trunk.tx', 'trunk.ty', 'trunk.tz'))))
        worst = min(corr, key=corr.get)
        print(f'{name:13s} velocity corr worst {corr[worst]:.3f} ({worst}) mean '
              f'{np.mean(list(corr.values())):.3f}; joint RMSE mean {np.mean(joints):.2f} worst '
              f'{max(joints):.2f} deg; pelvis worst {pelvis * 100:.1f} cm; IoU min %s, worst part '
              'min %s; ' % silhouette_minima(os.path.join(track, 'diagnostics.csv')) + f'{counts}'
              + ('' if run.returncode == 0 else ' (lost)'))


if __name__ == '__main__':
    main()
