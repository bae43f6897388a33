#!/usr/bin/python3
"""The hand fit from a rough start, end to end: for each skier of a scenario folder, renders it,
starts `skiskill fit` headless from the true pelvis position moved OFFSET metres in a random
direction and the true heading turned DEGREES either way (joints in the ski stance), tracks from
the fitted pose, and prints how the fit went (silhouette IoU before and after) and how well the
track follows the truth: the worst and mean velocity correlation over the 11 evaluated motions,
the joint position RMSE, and the frames' statuses. Then ranks the skiers by `skiskill evaluate`.

  /usr/bin/python3 tools/rough_start_study.py --out /tmp/rough [--offset-m 0.07] [--heading-deg 8]
      [--seed 3] [--skiers scenarios/paper:expert_a,expert_b,intermediate,beginner]
"""
import argparse
import json
import math
import os
import random
import subprocess

import numpy as np

from study_common import EVALUATED, load, statuses

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))



def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--out', required=True, help='scratch folder (renders are reused)')
    parser.add_argument('--skiers', default='scenarios/paper:expert_a,expert_b,intermediate,beginner')
    parser.add_argument('--offset-m', type=float, default=0.07)
    parser.add_argument('--heading-deg', type=float, default=8)
    parser.add_argument('--seed', type=int, default=3)
    parser.add_argument('--skiskill', default=os.path.join(ROOT, 'build', 'skiskill'))
    args = parser.parse_args()
    folder, names = args.skiers.split(':')
    names = names.split(',')
    rng = random.Random(args.seed)
    os.makedirs(args.out, exist_ok=True)
    evaluate = []
    for name in names:
        frames = os.path.join(args.out, name)
        if not os.path.exists(os.path.join(frames, 'truth.csv')):
            subprocess.run([args.skiskill, 'render', os.path.join(ROOT, folder, name + '.yaml'),
                            '--out', frames, '--quiet'], check=True)
        truth = load(os.path.join(frames, 'truth.csv'))
        angle = rng.uniform(0, 2 * math.pi)
        x = truth['trunk.tx'][0] + args.offset_m * math.cos(angle)
        y = truth['trunk.ty'][0] + args.offset_m * math.sin(angle)
        heading = math.degrees(truth['trunk.rz'][0]) + rng.choice([-1, 1]) * args.heading_deg
        fit_dir, track_dir = f'{frames}_fit_{args.seed}', f'{frames}_track_{args.seed}'
        fit = subprocess.run([args.skiskill, 'fit', frames, '--out', fit_dir, '--rough',
                              f'{x},{y},{heading}'], capture_output=True, text=True)
        if fit.returncode:
            print(f'{name:13s} fit refused: {fit.stderr.strip()}')
            continue
        refinement = json.load(open(os.path.join(fit_dir, 'fit.json')))['refinement']
        track = subprocess.run([args.skiskill, 'track', frames, '--init',
                                os.path.join(fit_dir, 'init.csv'), '--out', track_dir, '--quiet'],
                               capture_output=True, text=True)
        counts = statuses(os.path.join(track_dir, 'diagnostics.csv'))
        line = (f'{name:13s} fit IoU {refinement["silhouette_iou_before"]:.2f} -> '
                f'{refinement["silhouette_iou_after"]:.2f}; ')
        if track.returncode:
            print(line + f'track lost {counts}')
            continue
        true_v, tracked_v = load(os.path.join(frames, 'velocity.csv')), load(os.path.join(track_dir, 'velocity.csv'))
        tracked_q = load(os.path.join(track_dir, 'track.csv'))
        corr = {k: np.corrcoef(true_v[k], tracked_v[k])[0, 1] for k in EVALUATED}
        joints = [math.degrees(np.sqrt(np.mean((truth[k] - tracked_q[k]) ** 2)))
                  for k in truth if k != 't' and not k.startswith('trunk.t')]
        worst = min(corr, key=corr.get)
        print(line + f'velocity corr worst {corr[worst]:.3f} ({worst}) mean '
              f'{np.mean(list(corr.values())):.3f}; joint RMSE mean {np.mean(joints):.2f} worst '
              f'{max(joints):.2f} deg; {counts}')
        evaluate += ['--velocity', os.path.join(track_dir, 'velocity.csv'), '--name', name]
    if len(evaluate) == 4 * len(names):
        report = json.loads(subprocess.run([args.skiskill, 'evaluate'] + evaluate, check=True,
                                           capture_output=True, text=True).stdout)
        for preset in ('similarity', 'smoothness', 'combined'):
            print(f'{preset:10s} ranking: {", ".join(report["ranking"][preset])}')
    else:
        print('not every skier was tracked to the end: no ranking')


if __name__ == '__main__':
    main()
