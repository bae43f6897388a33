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
    joints = [name for name in pose if name not in TRANSLATIONS]
    off = [name for name in joints
           if (np.degrees(np.abs(track[name] - truth[name][:n])) > 10).sum() > 10]
    # The first pose's error, as hand-fitted and as refined (track_raw.csv's frame 0), and the
    # whole track's, per joint RMS over every rotation, in degrees.
    raw = load(os.path.join(out, 'track', 'track_raw.csv'))
    def rms_deg(names, value):
        return (math.degrees(math.sqrt(np.mean([(value(j) - truth[j][0]) ** 2 for j in names])))
                if names else float('nan'))
    fit_deg = rms_deg(joints, lambda j: pose[j])
    start_deg = rms_deg(joints, lambda j: raw[j][0])
    track_deg = math.degrees(math.sqrt(np.mean([np.mean((track[j] - truth[j][:n]) ** 2)
                                                for j in joints])))
    # The same split by what frame 0 says the silhouette determines ('±' marks an undetermined
    # DOF), and the pelvis across the line of sight (ty, tz) and along it (tx), in cm.
    undetermined = set(re.findall(r'([a-z_]+\.(?:r[xyz]|t[xyz])) ±', rows[0]['message']))
    split = {}
    for label, names in (('determined', [j for j in joints if j not in undetermined]),
                         ('undetermined', [j for j in joints if j in undetermined])):
        split[label] = (rms_deg(names, lambda j: pose[j]), rms_deg(names, lambda j: raw[j][0]))
    split['across_cm'] = tuple(100 * math.hypot(q['trunk.ty'] - truth['trunk.ty'][0],
                                                q['trunk.tz'] - truth['trunk.tz'][0])
                               for q in (pose, {k: raw[k][0] for k in TRANSLATIONS}))
    split['depth_cm'] = (100 * abs(pose['trunk.tx'] - truth['trunk.tx'][0]),
                         100 * abs(raw['trunk.tx'][0] - truth['trunk.tx'][0]))
    return {'split': split,
            'statuses': [r['status'] for r in rows],
            'reacquired': sum('re-acquired:' in r['message'] for r in rows),
            'estimate_deg': float(found.group(1)) if found else None,
            'off': off, 'fit_deg': fit_deg, 'start_deg': start_deg, 'track_deg': track_deg}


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
    table, splits = [], []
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
                      'joint error RMS: hand fit %.1f deg, refined %.1f deg, track %.1f deg; '
                      'joints > 10 deg off > 10 frames: %d%s' % (
                          sigma, seed, name, st[0], r['estimate_deg'], counts, r['reacquired'],
                          r['fit_deg'], r['start_deg'], r['track_deg'], len(r['off']),
                          '  HIDDEN' if r['hidden'] else ''), flush=True)
                rows.append(r)
        done = [r for r in rows if 'refused' not in r]
        splits.append((sigma, {key: tuple(np.nanmean([r['split'][key][i] for r in done])
                                          for i in (0, 1)) for key in done[0]['split']}
                       if done else None))
        estimates = [r['estimate_deg'] for r in done if r['estimate_deg'] is not None]
        table.append((sigma, len(rows), len(rows) - len(done), sum(r['lost'] for r in done),
                      sum(r['reacquired'] > 0 for r in done), sum(r['statuses'][0] == 'weak' for r in done),
                      sum(bool(r['off']) for r in done), sum(r['hidden'] for r in done),
                      '%.1f-%.1f' % (min(estimates), max(estimates)) if estimates else '-',
                      np.mean([r['fit_deg'] for r in done]) if done else float('nan'),
                      np.mean([r['start_deg'] for r in done]) if done else float('nan'),
                      np.mean([r['track_deg'] for r in done]) if done else float('nan')))
    print('\n| hand-fit error sigma (deg) | tracks | refused | lost | re-acquired | frame 0 weak '
          '(hand fit off) | a joint > 10 deg off > 10 frames | of them all "ok" (hidden) | '
          'refinement moved the checked angles (deg RMS) | joint error, deg RMS (mean): hand fit '
          '| refined start | track |')
    print('| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |')
    for row in table:
        print('| %g | %d | %d | %d | %d | %d | %d | %d | %s | %.2f | %.2f | %.2f |' % row)
    print('\nWhere the refinement moved the first pose: error against the truth, hand fit -> refined '
          '(mean over the tracks):\n')
    print('| hand-fit error sigma (deg) | joints the silhouette determines (deg RMS) | joints it does '
          'not (deg RMS) | pelvis across the line of sight (cm) | pelvis depth (cm) |')
    print('| --- | --- | --- | --- | --- |')
    for sigma, split in splits:
        if split:
            print('| %g | %s |' % (sigma, ' | '.join('%.2f -> %.2f' % split[key] for key in (
                'determined', 'undetermined', 'across_cm', 'depth_cm'))))


if __name__ == '__main__':
    main()
