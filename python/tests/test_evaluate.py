"""skiskill.evaluate gives the numbers `skiskill evaluate` prints, from files and from arrays."""
import json
import subprocess

import numpy as np
import pytest

import skiskill

VELOCITY = "evaluator/testdata/expert_a_tracked_velocity.csv"
TRACK = "evaluator/testdata/expert_a_tracked_track.csv"
LADDER = "scenarios/knobs/pairs/smoothness.yaml"


def cli(exe, *args):
    return subprocess.run([exe, "evaluate", *args], check=True, capture_output=True,
                          text=True).stdout


def test_files_and_ladder_match_the_cli_json_and_csv(exe, source):
    order = ["smooth", "tracked", "jerky", "expert_a_tracked_track"]
    args = ["--ladder", str(source / LADDER), "--velocity", str(source / VELOCITY), "--name",
            "tracked", "--trajectory", str(source / TRACK), "--expected-order", *order]
    skiers = [{"name": "tracked", "velocity": source / VELOCITY},
              {"trajectory": str(source / TRACK)}]
    report = skiskill.evaluate(skiers, ladder=source / LADDER, expected_order=order)
    assert report == json.loads(cli(exe, *args))
    assert [s["name"] for s in report["skiers"]] == ["smooth", "jerky", "tracked",
                                                     "expert_a_tracked_track"]
    assert skiskill.evaluate(skiers, ladder=source / LADDER, expected_order=order,
                             csv=True) == cli(exe, *args, "--csv")


def test_expected_order_and_period_reach_the_evaluator(exe, source):
    args = ["--velocity", str(source / VELOCITY), "--name", "a", "--trajectory",
            str(source / TRACK), "--name", "b", "--expected-order", "b", "a", "--period", "2.2"]
    report = skiskill.evaluate([{"name": "a", "velocity": source / VELOCITY},
                                {"name": "b", "trajectory": source / TRACK}],
                               expected_order=["b", "a"], period_s=2.2)
    assert report == json.loads(cli(exe, *args))
    assert report["expected_order"] == ["b", "a"]
    assert all(s["period_s"] == pytest.approx(2.2, abs=1e-12) for s in report["skiers"])


@pytest.mark.parametrize("kind,path", [("velocity", VELOCITY), ("trajectory", TRACK)])
def test_arrays_score_as_their_files(source, kind, path):
    series = skiskill.read_trajectory(source / path)
    from_file = skiskill.evaluate([{"name": "x", kind: source / path}])
    from_arrays = skiskill.evaluate([{"name": "x", kind: series["values"], "t": series["t"]}])
    # The same doubles through the same code: equal, not merely close.
    assert from_arrays["skiers"] == from_file["skiers"]
    assert from_arrays["ranking"] == from_file["ranking"]


def test_bad_input_names_what_is_wrong(source, tmp_path):
    with pytest.raises(skiskill.InputError, match="missing.csv"):
        skiskill.evaluate([tmp_path / "missing.csv"])
    series = skiskill.read_trajectory(source / VELOCITY)
    with pytest.raises(ValueError, match="frames x 22"):
        skiskill.evaluate([{"name": "x", "velocity": series["values"][:, :5], "t": series["t"]}])
    bent = series["t"].copy()
    bent[10:] += 0.5  # a gap: not uniformly sampled
    with pytest.raises(skiskill.InputError, match="uniformly sampled"):
        skiskill.evaluate([{"name": "x", "velocity": series["values"], "t": bent}])
    with pytest.raises(ValueError, match="not both"):
        skiskill.evaluate([source / VELOCITY, {"name": "y", "velocity": series["values"],
                                               "t": series["t"]}])
    assert issubclass(skiskill.InputError, ValueError)
    assert np.isfinite(series["values"]).all()
