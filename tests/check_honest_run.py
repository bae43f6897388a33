#!/usr/bin/python3
"""Runs a ladder whose frames look like a real camera's (scenarios/realistic/) and checks that the run
says where it may be wrong, whatever its ranking:

- `skiskill run` ends with 0 (rankings as expected), 3 (a checked ranking disagreed) or 1 (a track
  lost, the others ranked): never bad input, never a crash;
- no track whose status is `ok` has a joint more than 10 deg off the truth for more than 10 frames
  (`tracking[].joints_off_10deg_over_10_frames`, report.json);
- every neighbour order stated at 0.9 or more that the truth's scores order the other way is marked
  `rests_on_weak_track` (its probability was not calibrated there), and `run`'s summary says that
  each order stated as likely on a weak track may be wrong;
- with exit 0, the checked rankings also equal the truth's (`matches_truth_ranking`).

It prints whether the checked rankings came out right, which is measured, not required (under these
conditions they are right for some draws of the noise and the hand-fit error and not for others:
results/sensitivity/real_camera/README.md).

  /usr/bin/python3 tests/check_honest_run.py SKISKILL LADDER OUT
"""
import json
import shutil
import subprocess
import sys


def truth_scores(report):
    return {s['name']: s['scores'] for s in report['truth']['skiers']}


def main():
    skiskill, ladder, out = sys.argv[1:4]
    shutil.rmtree(out, ignore_errors=True)
    run = subprocess.run([skiskill, 'run', ladder, '--out', out, '--no-figures'],
                         stderr=subprocess.PIPE, text=True)
    rc, said = run.returncode, run.stderr
    problems = []
    if rc not in (0, 1, 3):
        print(f'skiskill run {ladder} exited with {rc} (0, 1 or 3 expected); its stderr ended:')
        print('\n'.join(said.splitlines()[-60:]))
        return 1
    report = json.load(open(f'{out}/report.json'))
    for track in report['tracking']:
        hidden = track.get('joints_off_10deg_over_10_frames') or []
        if track['status'] == 'ok' and hidden:
            problems.append(f'{track["name"]}: status ok, yet {", ".join(hidden)} more than 10 deg '
                            'off the truth for more than 10 frames')
    truth = truth_scores(report)
    for preset, orders in report.get('order_probability', {}).items():
        for order in orders:
            better, worse = truth[order['better']][preset], truth[order['worse']][preset]
            if order['probability'] >= 0.9 and better < worse and not order['rests_on_weak_track']:
                problems.append(f'{preset}: {order["better"]} before {order["worse"]} stated at '
                                f'{order["probability"]:.2f} on tracks all ok, and the truth has '
                                'them the other way')
            # run's summary names an order stated as likely on a weak track, or says that they
            # all are.
            named = f'{preset}: {order["better"]} before {order["worse"]} ('
            if (order['probability'] >= 0.9 and order['rests_on_weak_track'] and named not in said
                    and 'every order rests on weak tracks' not in said):
                problems.append(f'{preset}: {order["better"]} before {order["worse"]} stated at '
                                f'{order["probability"]:.2f} on a weak track, and run\'s summary '
                                'does not say it may be wrong')
    if rc == 0 and not report['matches_truth_ranking']:
        problems.append('exit 0, but the checked rankings differ from the truth\'s')
    right = rc == 0 and report['matches_truth_ranking']
    weak = report['rests_on_weak_tracks']
    print(f'{ladder}: checked rankings {"right" if right else "NOT right"} (exit {rc}); lost: '
          f'{report["lost"] or "none"}; on weak tracks: {weak or "none"}')
    for problem in problems:
        print('NOT SAID: ' + problem)
    shutil.rmtree(out, ignore_errors=True)
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
