#!/usr/bin/python3
"""Would tracks from perturbed hand fits tell a wrong track from a right one? For each skier of a
scenario folder, renders it and tracks it as tools/hand_fit_study.py does (`skiskill track
--refine-hand-fit` from the truth's first pose with a Gaussian error of SIGMA degrees on every
rotation and 2 cm x SIGMA / 3 deg on each pelvis coordinate, seeded): the MAIN track. Then tracks
it again from MEMBERS further starts, each the main track's hand fit plus a Gaussian error of
SPREAD degrees (and 2 cm x SPREAD / 3 deg): what a user who states "my hand fit is good to SPREAD
degrees" could run without the truth. Compares, per track:

  - hidden: the main track's frames are all "ok" while some joint is more than 10 deg off the
    truth for more than 10 frames (issue #10's target says this must never happen);
  - flagged at T: for more than 10 frames some joint of some member is more than T deg from the
    main track's (a confidence rule the ensemble would allow);
  - the scores (similarity, smoothness, combined, `skiskill evaluate`): the main track's error
    against the truth's, and the members' RMS spread about the main track's.

  /usr/bin/python3 tools/start_ensemble_study.py --out /tmp/start_ensemble [--sigmas 0,2,5]
      [--seeds 1,2,3] [--spread 3] [--members 2]
      [--skiers scenarios/paper:expert_a,expert_b,intermediate,beginner] [--skiskill build/skiskill]

Ends with a table per sigma; docs/tracker.md ("Tried and not kept: tracks from perturbed hand
fits") has the measurement and what it says.
"""
import argparse
import json
import os
import random
import subprocess

import numpy as np

from hand_fit_study import TRANSLATIONS, perturbed_first_pose, track_one
from study_common import load

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
THRESHOLDS_DEG = (5, 7, 10)


def member_start(pose, spread_deg, rng):
    """The hand fit `pose` with the hand-fit error model of hand_fit_study.py on top."""
    return perturbed_first_pose({name: [value] for name, value in pose.items()}, spread_deg, rng)


def scores(skiskill, flag, path):
    run = subprocess.run([skiskill, 'evaluate', flag, path], capture_output=True, text=True,
                         check=True)
    found = json.loads(run.stdout)['skiers'][0]['scores']
    return np.array([found['similarity'], found['smoothness'], found['combined']])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--out', required=True, help='scratch folder (renders are reused)')
    parser.add_argument('--skiers', default='scenarios/paper:expert_a,expert_b,intermediate,beginner')
    parser.add_argument('--sigmas', default='0,2,5')
    parser.add_argument('--seeds', default='1,2,3')
    parser.add_argument('--spread', type=float, default=3, help='members\' start error, deg')
    parser.add_argument('--members', type=int, default=2)
    parser.add_argument('--skiskill', default=os.path.join(ROOT, 'build', 'skiskill'))
    args = parser.parse_args()
    folder, names = args.skiers.split(':')
    names = names.split(',')
    for name in names:
        frames = os.path.join(args.out, 'frames', name)
        if not os.path.exists(os.path.join(frames, 'truth.csv')):
            subprocess.run([args.skiskill, 'render', os.path.join(ROOT, folder, name + '.yaml'),
                            '--out', frames, '--quiet'], check=True)
    table = []
    for sigma in [float(s) for s in args.sigmas.split(',')]:
        rows = []
        for seed in [int(s) for s in args.seeds.split(',')]:
            for name in names:
                frames = os.path.join(args.out, 'frames', name)
                truth = load(os.path.join(frames, 'truth.csv'))
                pose = perturbed_first_pose(truth, sigma,
                                            random.Random(seed * 1000 + sum(map(ord, name))))
                base = os.path.join(args.out, 'sigma%g_seed%d_%s' % (sigma, seed, name))
                r = track_one(args.skiskill, frames, base, pose)
                if 'refused' in r:
                    print('sigma %g seed %d %-12s refused' % (sigma, seed, name), flush=True)
                    continue
                main_track = load(os.path.join(base, 'track', 'track.csv'))
                joints = [j for j in pose if j not in TRANSLATIONS]
                rng = random.Random(seed * 7919 + sum(map(ord, name)) + 1)
                members = []
                for k in range(args.members):
                    out = base + '_member%d' % k
                    if 'refused' not in track_one(args.skiskill, frames, out,
                                                  member_start(pose, args.spread, rng)):
                        members.append(out)
                member_tracks = [load(os.path.join(m, 'track', 'track.csv')) for m in members]
                n = min([len(main_track['t'])] + [len(track['t']) for track in member_tracks])
                deviation = np.zeros(n)  # per frame: the largest member-to-main joint difference
                for track in member_tracks:
                    deviation = np.maximum(deviation, np.max(
                        [np.degrees(np.abs(track[j][:n] - main_track[j][:n])) for j in joints],
                        axis=0))
                flagged = [int((deviation > t).sum() > 10) for t in THRESHOLDS_DEG]
                truth_scores = scores(args.skiskill, '--trajectory',
                                      os.path.join(frames, 'truth.csv'))
                main_scores = scores(args.skiskill, '--velocity',
                                     os.path.join(base, 'track', 'velocity.csv'))
                member_scores = [scores(args.skiskill, '--velocity',
                                        os.path.join(m, 'track', 'velocity.csv')) for m in members]
                spread = (np.sqrt(np.mean([(s - main_scores) ** 2 for s in member_scores], axis=0))
                          if member_scores else np.full(3, np.nan))
                hidden = all(s == 'ok' for s in r['statuses']) and bool(r['off'])
                rows.append({'off': bool(r['off']), 'hidden': hidden, 'flagged': flagged,
                             'error': main_scores - truth_scores, 'spread': spread})
                print('sigma %g seed %d %-12s joints > 10 deg off > 10 frames %d%s | frames a '
                      'member is > 5/7/10 deg from it: %d/%d/%d | score error %s, members\' '
                      'spread %s' % (
                          sigma, seed, name, len(r['off']), ' HIDDEN' if hidden else '',
                          *((deviation > t).sum() for t in THRESHOLDS_DEG),
                          ' '.join('%+.3f' % e for e in rows[-1]['error']),
                          ' '.join('%.3f' % s for s in spread)), flush=True)
        if not rows:
            continue
        off = [r for r in rows if r['off']]
        right = [r for r in rows if not r['off']]
        error = np.abs([r['error'] for r in rows])
        spread = np.array([r['spread'] for r in rows])
        table.append((sigma, len(rows), len(off), sum(r['hidden'] for r in rows)) +
                     tuple('%d of %d / %d of %d' % (sum(r['flagged'][i] for r in off), len(off),
                                                    sum(r['flagged'][i] for r in right), len(right))
                           for i in range(len(THRESHOLDS_DEG))) +
                     tuple('%.3f / %.3f' % (error[:, i].mean(), np.nanmean(spread[:, i]))
                           for i in range(3)))
    print('\n| hand-fit error sigma (deg) | tracks | a joint > 10 deg off > 10 frames | of them all '
          '"ok" (hidden) | ' + ' | '.join('flagged at %d deg: wrong / right tracks' % t
                                          for t in THRESHOLDS_DEG) +
          ' | similarity: mean abs error / spread | smoothness | combined |')
    print('| --- ' * (7 + len(THRESHOLDS_DEG)) + '|')
    for row in table:
        print('| %g | %d | %d | %d | ' % row[:4] + ' | '.join(row[4:]) + ' |')


if __name__ == '__main__':
    main()
