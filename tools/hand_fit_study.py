#!/usr/bin/python3
"""Hand-fit error, end to end: for each skier of a scenario folder, renders it, starts `skiskill
track --refine-hand-fit` from the truth's first pose with a Gaussian error of SIGMA degrees on every
rotation and 2 cm x SIGMA / 3 deg on each pelvis coordinate (seeded), and compares what the track
said of itself with the truth: the frames' statuses, whether it was lost or re-acquired, frame 0's
lower bound on the hand fit's error (the refinement's move of the angles the silhouette checks,
docs/tracker.md) and the joints more than 10 deg off the truth for more than 10 frames. A track
whose frames are all "ok" while some joint is that far off is HIDDEN: what issue #10's target
says must never happen. Ends with a table per sigma.

  /usr/bin/python3 tools/hand_fit_study.py --out /tmp/hand_fit [--sigmas 0,2,5,10] [--seeds 1,2,3]
      [--skiers scenarios/paper:expert_a,expert_b,intermediate,beginner] [--skiskill build/skiskill]
"""
import argparse
import csv
import math
import os
import random
import re
import subprocess

import numpy as np

from study_common import load

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TRANSLATIONS = ('trunk.tx', 'trunk.ty', 'trunk.tz')


def perturbed_first_pose(truth, sigma_deg, rng):
    pose = {}
    for name in truth:
        if name == 't':
            continue
        value = truth[name][0]
        if name in TRANSLATIONS:
            value += rng.gauss(0, 0.02 * sigma_deg / 3)
        else:
            value += rng.gauss(0, math.radians(sigma_deg))
        pose[name] = value
    return pose


def track_one(skiskill, frames, out, pose):
    os.makedirs(out, exist_ok=True)
    init = os.path.join(out, 'init.csv')
    with open(init, 'w') as f:
        f.write('t,' + ','.join(pose) + '\n0,' + ','.join('%.9g' % v for v in pose.values()) + '\n')
    run = subprocess.run([skiskill, 'track', frames, '--out', os.path.join(out, 'track'), '--init',
                          init, '--refine-hand-fit', '--quiet', '--force'],
                         capture_output=True, text=True)
    diagnostics = os.path.join(out, 'track', 'diagnostics.csv')
    if not os.path.exists(diagnostics):
        return {'refused': run.stderr.strip()}
    rows = list(csv.DictReader(open(diagnostics)))
    found = re.search(r'checks by ([0-9.]+) deg RMS', rows[0]['message'])
    truth = load(os.path.join(frames, 'truth.csv'))
    track = load(os.path.join(out, 'track', 'track.csv'))
    n = len(track['t'])
    off = [name for name in pose if name not in TRANSLATIONS and
           (np.degrees(np.abs(track[name] - truth[name][:n])) > 10).sum() > 10]
    return {'statuses': [r['status'] for r in rows],
            'reacquired': sum('re-acquired:' in r['message'] for r in rows),
            'estimate_deg': float(found.group(1)) if found else None,
            'off': off}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--out', required=True, help='scratch folder (renders are reused)')
    parser.add_argument('--skiers', default='scenarios/paper:expert_a,expert_b,intermediate,beginner')
    parser.add_argument('--sigmas', default='0,2,5,10')
    parser.add_argument('--seeds', default='1,2,3')
    parser.add_argument('--skiskill', default=os.path.join(ROOT, 'build', 'skiskill'))
    args = parser.parse_args()
    folder, names = args.skiers.split(':')
    sigmas = [float(s) for s in args.sigmas.split(',')]
    seeds = [int(s) for s in args.seeds.split(',')]
    table = []
    for name in names.split(','):
        frames = os.path.join(args.out, 'frames', name)
        if not os.path.exists(os.path.join(frames, 'truth.csv')):
            subprocess.run([args.skiskill, 'render', os.path.join(ROOT, folder, name + '.yaml'),
                            '--out', frames, '--quiet'], check=True)
    for sigma in sigmas:
        rows = []
        for seed in seeds:
            for name in names.split(','):
                frames = os.path.join(args.out, 'frames', name)
                rng = random.Random(seed * 1000 + sum(map(ord, name)))
                pose = perturbed_first_pose(load(os.path.join(frames, 'truth.csv')), sigma, rng)
                r = track_one(args.skiskill, frames,
                              os.path.join(args.out, 'sigma%g_seed%d_%s' % (sigma, seed, name)), pose)
                if 'refused' in r:
                    print('sigma %4.1f seed %d %-12s refused: %s' % (sigma, seed, name, r['refused']))
                    rows.append(r)
                    continue
                st = r['statuses']
                r['lost'] = st[-1] == 'lost'
                r['all_ok'] = all(s == 'ok' for s in st)
                r['hidden'] = r['all_ok'] and bool(r['off'])
                counts = {s: st.count(s) for s in sorted(set(st))}
                print('sigma %4.1f seed %d %-12s frame 0 %-4s moved %-5s %s re-acquired %d; '
                      'joints > 10 deg off > 10 frames: %d%s' % (
                          sigma, seed, name, st[0], r['estimate_deg'], counts, r['reacquired'],
                          len(r['off']), '  HIDDEN' if r['hidden'] else ''), flush=True)
                rows.append(r)
        done = [r for r in rows if 'refused' not in r]
        estimates = [r['estimate_deg'] for r in done if r['estimate_deg'] is not None]
        table.append((sigma, len(rows), len(rows) - len(done), sum(r['lost'] for r in done),
                      sum(r['reacquired'] > 0 for r in done), sum(r['statuses'][0] == 'weak' for r in done),
                      sum(bool(r['off']) for r in done), sum(r['hidden'] for r in done),
                      '%.1f-%.1f' % (min(estimates), max(estimates)) if estimates else '-'))
    print('\n| hand-fit error sigma (deg) | tracks | refused | lost | re-acquired | frame 0 weak '
          '(hand fit off) | a joint > 10 deg off > 10 frames | of them all "ok" (hidden) | '
          'refinement moved the checked angles (deg RMS) |')
    print('| --- | --- | --- | --- | --- | --- | --- | --- | --- |')
    for row in table:
        print('| %g | %d | %d | %d | %d | %d | %d | %d | %s |' % row)


if __name__ == '__main__':
    main()
