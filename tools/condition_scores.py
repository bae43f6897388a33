#!/usr/bin/python3
"""The de-biased scores of tools/condition_study.py's tracks against the truth's, under sets of
`skiskill evaluate` flags: how an evaluator setting fares under one rendering condition.

For each CONDITION_NAME_track_default folder in each study folder, scores the true velocity
(CONDITION_NAME/velocity.csv, `evaluate --velocity`) and the track (`evaluate --track`) once per
flag set, and prints the de-biased score less the truth's ('!' where the interval with the model
error misses the truth; 'weak' where the track had weak frames, whose intervals claim no
coverage), then the mean |error| per flag set over the study's skiers.

  /usr/bin/python3 tools/condition_study.py --condition lighting --out /tmp/cond_lighting \\
      --skiers scenarios/long/paper_8s:expert_a,expert_b,intermediate,beginner
  /usr/bin/python3 tools/condition_scores.py /tmp/cond_lighting --sets "" "--pool-periods 2"

usage: condition_scores.py STUDY... [--sets FLAGS...] [--preset P] [--skiskill PATH]
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUFFIX = "_track_default"


def evaluate(skiskill, args):
    out = subprocess.run([skiskill, "evaluate"] + args, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("skiskill evaluate %s failed: %s" % (" ".join(args), out.stderr.strip()))
    return json.loads(out.stdout)["skiers"][0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("studies", nargs="+", help="tools/condition_study.py --out folders")
    parser.add_argument("--sets", nargs="+", default=[""],
                        help="evaluate flag sets, each one quoted string ('' for the defaults)")
    parser.add_argument("--preset", default="smoothness",
                        choices=["similarity", "smoothness", "combined"])
    parser.add_argument("--skiskill", default=os.path.join(ROOT, "build", "skiskill"))
    args = parser.parse_args()
    sets = [flags.split() for flags in args.sets]
    print("%s, de-biased - truth; flag sets: %s" %
          (args.preset, " | ".join("'%s'" % f for f in args.sets)))
    for study in args.studies:
        tracks = sorted(d for d in os.listdir(study) if d.endswith(SUFFIX))
        if not tracks:
            sys.exit("%s: no condition_study track folders (*%s)" % (study, SUFFIX))
        total = [0.0] * len(sets)
        print("%s:" % study)
        for track in tracks:
            base = track[:-len(SUFFIX)]
            frames = os.path.join(study, base)
            name = os.path.basename(frames)
            # condition_study names its folders CONDITION_NAME; the skier's name follows the
            # condition's, which may itself hold underscores (lighting_plain).
            with open(os.path.join(frames, "scenario.resolved.yaml")) as f:
                skier = next(line.split(":", 1)[1].strip() for line in f
                             if line.startswith("name:"))
            truth = evaluate(args.skiskill, ["--velocity", os.path.join(frames, "velocity.csv"),
                                             "--name", skier])["scores"][args.preset]
            cells, weak = [], False
            for i, flags in enumerate(sets):
                scored = evaluate(args.skiskill, ["--track", os.path.join(study, track),
                                                  "--name", skier] + flags)
                interval = scored["intervals"]["scores"][args.preset]
                error = scored["debiased"]["scores"][args.preset] - truth
                total[i] += abs(error)
                covered = interval["lower"] <= truth <= interval["upper"]
                cells.append("%+.3f%s" % (error, "" if covered else "!"))
                weak = weak or any("weak frames" in w for w in scored["warnings"])
            print("%-30s %s%s" % (name, "  ".join("%8s" % c for c in cells),
                                  "  weak" if weak else ""))
        print("%-30s %s" % ("mean |error|", "  ".join("%8.4f" % (t / len(tracks))
                                                     for t in total)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
