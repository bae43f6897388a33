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
       condition_scores.py --check RUN [--skiskill PATH]

--check RUN lays a `skiskill run` folder out as a study (each skier's track and true velocity) and
checks that the errors printed are its report.json's de-biased score less the truth's, and that a
folder without tracks is refused (exit 2, nothing printed). Bad input: exit 2 with a message.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUFFIX = "_track_default"


def fail(message, status=2):
    print("condition_scores.py: " + message, file=sys.stderr)
    sys.exit(status)


def evaluate(skiskill, args):
    out = subprocess.run([skiskill, "evaluate"] + args, capture_output=True, text=True)
    if out.returncode != 0:
        fail("skiskill evaluate %s failed: %s" % (" ".join(args), out.stderr.strip()),
             out.returncode)
    return json.loads(out.stdout)["skiers"][0]


def study_skiers(study):
    """[(track folder, frames folder, skier name)] of a study; exits 2 when it holds none or a
    frames folder lacks its velocity.csv or scenario.resolved.yaml."""
    if not os.path.isdir(study):
        fail("%s: not a folder" % study)
    tracks = sorted(d for d in os.listdir(study) if d.endswith(SUFFIX))
    if not tracks:
        fail("%s: no condition_study track folders (*%s)" % (study, SUFFIX))
    skiers = []
    for track in tracks:
        frames = os.path.join(study, track[:-len(SUFFIX)])
        scenario = os.path.join(frames, "scenario.resolved.yaml")
        for needed in (scenario, os.path.join(frames, "velocity.csv")):
            if not os.path.isfile(needed):
                fail("%s: missing (the frames of %s)" % (needed, track))
        with open(scenario) as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("name:")]
        if not names:
            fail("%s: no name" % scenario)
        skiers.append((os.path.join(study, track), frames, names[0]))
    return skiers


def check(run, skiskill):
    """--check: 0 when the errors printed for a `skiskill run` folder are its report's."""
    with open(os.path.join(run, "report.json")) as f:
        report = json.load(f)
    truth = {s["name"]: s["scores"] for s in report["truth"]["skiers"]}
    expected = {s["name"]: s["debiased"]["scores"] for s in report["skiers"]}
    study = tempfile.mkdtemp(prefix="condition_scores_")
    try:
        for name in expected:
            skier = os.path.abspath(os.path.join(run, "skiers", name))
            os.symlink(skier, os.path.join(study, "ideal_%s%s" % (name, SUFFIX)))
            frames = os.path.join(study, "ideal_" + name)
            os.mkdir(frames)
            os.symlink(os.path.join(skier, "truth_velocity.csv"),
                       os.path.join(frames, "velocity.csv"))
            with open(os.path.join(frames, "scenario.resolved.yaml"), "w") as f:
                f.write("name: %s\n" % name)
        ok = True
        for preset in ("smoothness", "combined"):
            out = subprocess.run([sys.executable, os.path.abspath(__file__), study, "--preset",
                                  preset, "--skiskill", skiskill],
                                 capture_output=True, text=True)
            if out.returncode != 0:
                print("FAIL: %s exited %d: %s" % (preset, out.returncode, out.stderr))
                return 1
            for name in expected:
                line = next((l for l in out.stdout.splitlines()
                             if l.split() and l.split()[0] == "ideal_" + name), None)
                printed = float(line.split()[1].rstrip("!")) if line else float("nan")
                want = expected[name][preset] - truth[name][preset]
                good = abs(printed - want) <= 0.0006
                ok = ok and good
                print("%s %s %s: printed %+.3f, report %+.4f" %
                      ("ok  " if good else "FAIL", preset, name, printed, want))
        empty = os.path.join(study, "empty")
        os.mkdir(empty)
        out = subprocess.run([sys.executable, os.path.abspath(__file__), empty, "--skiskill",
                              skiskill], capture_output=True, text=True)
        refused = out.returncode == 2 and not out.stdout and empty in out.stderr
        print("%s a folder without tracks: exit %d, %r" %
              ("ok  " if refused else "FAIL", out.returncode, out.stderr.strip()))
        return 0 if ok and refused else 1
    finally:
        shutil.rmtree(study)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("studies", nargs="*", help="tools/condition_study.py --out folders")
    parser.add_argument("--sets", nargs="+", default=[""],
                        help="evaluate flag sets, each one quoted string ('' for the defaults)")
    parser.add_argument("--preset", default="smoothness",
                        choices=["similarity", "smoothness", "combined"])
    parser.add_argument("--skiskill", default=os.path.join(ROOT, "build", "skiskill"))
    parser.add_argument("--check", metavar="RUN", help="check the tool on a `skiskill run` folder")
    args = parser.parse_args()
    if args.check:
        return check(args.check, args.skiskill)
    if not args.studies:
        fail("give at least one study folder (or --check RUN)")
    sets = [flags.split() for flags in args.sets]
    studies = [(study, study_skiers(study)) for study in args.studies]
    print("%s, de-biased - truth; flag sets: %s" %
          (args.preset, " | ".join("'%s'" % f for f in args.sets)))
    for study, skiers in studies:
        total = [0.0] * len(sets)
        print("%s:" % study)
        for track, frames, skier in skiers:
            truth = evaluate(args.skiskill, ["--velocity", os.path.join(frames, "velocity.csv"),
                                             "--name", skier])["scores"][args.preset]
            cells, weak = [], False
            for i, flags in enumerate(sets):
                scored = evaluate(args.skiskill, ["--track", track, "--name", skier] + flags)
                interval = scored["intervals"]["scores"][args.preset]
                error = scored["debiased"]["scores"][args.preset] - truth
                total[i] += abs(error)
                covered = interval["lower"] <= truth <= interval["upper"]
                cells.append("%+.3f%s" % (error, "" if covered else "!"))
                weak = weak or any("weak frames" in w for w in scored["warnings"])
            print("%-30s %s%s" % (os.path.basename(frames),
                                  "  ".join("%8s" % c for c in cells), "  weak" if weak else ""))
        print("%-30s %s" % ("mean |error|", "  ".join("%8.4f" % (t / len(skiers))
                                                     for t in total)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
