"""The readers, the generator and the renderer against what the program writes."""
import os

import matplotlib.image
import numpy as np
import pytest

import skiskill


def test_dof_names_are_the_contract():
    assert len(skiskill.DOF_NAMES) == 22
    assert skiskill.DOF_NAMES[:3] == ("trunk.tx", "trunk.ty", "trunk.tz")
    assert "l_lower_leg.ry" in skiskill.DOF_NAMES
    assert os.path.isfile(os.path.join(skiskill.data_dir(), "body/model/skier.yaml"))


def test_generate_is_the_rendered_truth(source, rendered):
    motion = skiskill.generate(source / "scenarios/knobs/smoothness/jerk0.yaml")
    truth = skiskill.read_truth(rendered)
    assert motion["position"].shape == (91, 22)  # 3 s at 30 fps, both ends
    assert motion["fps"] == 30
    np.testing.assert_array_equal(motion["t"], truth["position"]["t"])
    # truth.csv holds each double's shortest round-trip text: equal, not merely close.
    np.testing.assert_array_equal(motion["position"], truth["position"]["values"])
    np.testing.assert_array_equal(motion["velocity"], truth["velocity"]["values"])
    np.testing.assert_array_equal(truth["position"]["trunk.ty"], motion["position"][:, 1])
    assert truth["position"]["dofs"] == list(skiskill.DOF_NAMES)


def test_render_pose_draws_the_programs_first_frame(rendered):
    truth = skiskill.read_truth(rendered)
    pose = truth["position"]["values"][0]
    try:
        frame = skiskill.render_pose(pose, camera=rendered / "camera.json", backend="osmesa",
                                     ground_truth=True)
    except skiskill.RunError as error:  # no GL context on this machine
        pytest.skip(str(error))
    png = matplotlib.image.imread(str(rendered / "frames/000000.png"))
    program_grey = np.rint(png * 255).astype(np.uint8)
    if program_grey.ndim == 3:
        program_grey = program_grey[:, :, 0]
    assert frame["grey"].shape == program_grey.shape == (480, 640)
    np.testing.assert_array_equal(frame["grey"], program_grey)
    ids = frame["part_id"]
    assert set(np.unique(ids)) <= set(range(10)) and (ids > 0).sum() > 1000
    assert (frame["depth_m"][ids > 0] > 1).all() and (frame["depth_m"][ids == 0] == 0).all()
    by_name = skiskill.render_pose(dict(zip(skiskill.DOF_NAMES, pose)),
                                   camera=rendered / "camera.json", backend="osmesa")
    np.testing.assert_array_equal(by_name, frame["grey"])
    with pytest.raises(ValueError, match="unknown DOF"):
        skiskill.render_pose({"trunk.nope": 0.0})


def test_tables_and_reports_read_as_dicts(source, tmp_path):
    sweep = skiskill.read_sweep(source / "results/sensitivity/init_error/sweep.csv")
    assert list(sweep)[:2] == ["cell", "init_error_rad"]
    assert sweep["init_error_rad"].dtype == np.float64
    assert sweep["metric"].dtype == object and "failed" in set(sweep["metric"])
    (tmp_path / "report.json").write_text('{"skiers": [{"name": "a"}], "ranking": {}}')
    assert skiskill.read_report(tmp_path)["skiers"][0]["name"] == "a"
    (tmp_path / "empty.csv").write_text("")
    with pytest.raises(skiskill.InputError, match="empty.csv"):
        skiskill.read_diagnostics(tmp_path / "empty.csv")


def test_the_example_redraws_a_sensitivity_figure(source, tmp_path):
    import subprocess
    import sys
    out = tmp_path / "curve.png"
    run = subprocess.run([sys.executable, str(source / "examples/sensitivity_init_error.py"),
                          str(source / "results/sensitivity/init_error/sweep.csv"), str(out)],
                         check=True, capture_output=True, text=True)
    assert "kendall tau, combined:" in run.stdout
    image = matplotlib.image.imread(str(out))
    assert image.shape[:2] == (288, 800)  # 10 x 3.6 inches at 80 dpi


def test_read_track_reads_what_track_writes(exe, rendered, tmp_path):
    import subprocess
    out = tmp_path / "track"
    subprocess.run([exe, "track", str(rendered), "--out", str(out), "--backend", "osmesa",
                    "--quiet"], check=True)
    track = skiskill.read_track(out)
    truth = skiskill.read_truth(rendered)
    assert track["position"]["values"].shape == truth["position"]["values"].shape
    # (track.csv's t is i / fps, truth.csv's the generator's: they may differ in the last bit)
    np.testing.assert_allclose(track["position"]["t"], truth["position"]["t"], rtol=0, atol=1e-12)
    # Tracked from noise-free frames with the true first pose: close to the truth.
    error = np.abs(track["position"]["trunk.ty"] - truth["position"]["trunk.ty"])
    assert error.max() < 0.05  # metres
    diagnostics = track["diagnostics"]
    assert len(diagnostics["frame"]) == len(track["position"]["t"])
    # The scores from the track's velocities equal `skiskill evaluate --velocity` on the file.
    from_file = skiskill.evaluate([out / "velocity.csv"])
    velocity = track["velocity"]
    from_arrays = skiskill.evaluate([{"name": "velocity", "velocity": velocity["values"],
                                      "t": velocity["t"]}])
    assert from_arrays["skiers"] == from_file["skiers"]
