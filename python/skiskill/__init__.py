"""skiskill from Python: scores and rankings, the output files as numpy arrays, a scenario's
motion, one rendered pose. docs/python.md is the guide; the numbers are those of the `skiskill`
program (the same C++ code, in skiskill._skiskill)."""

import csv
import json
import os

import numpy as np

from skiskill import _skiskill
from skiskill._skiskill import InputError, RunError  # noqa: F401  (ValueError, RuntimeError)

__all__ = ["DOF_NAMES", "PRESET_NAMES", "InputError", "RunError", "data_dir", "evaluate",
           "read_trajectory", "read_track", "read_truth", "read_diagnostics", "read_report",
           "read_sweep", "generate", "render_pose"]

#: The 22 DOF names in canonical order: the columns of every array this module returns.
DOF_NAMES = tuple(_skiskill.DOF_NAMES)
#: The presets every evaluation ranks by.
PRESET_NAMES = tuple(_skiskill.PRESET_NAMES)


def data_dir():
    """The folder holding the body model, scenarios and plot scripts (installed, build tree, or
    $SKISKILL_DATA_DIR)."""
    return _skiskill.data_dir()


def _is_path(value):
    return isinstance(value, (str, os.PathLike))


def evaluate(skiers=(), *, ladder=None, expected_order=(), weights=None, period_s=0.0, csv=False):
    """Scores and ranks skiers, as `skiskill evaluate` does; returns its JSON report as a dict (or
    its CSV table as text with csv=True).

    skiers: a list, each either
      - a path to a velocity CSV (named after the file's stem),
      - a dict {"name": N, "velocity": V} or {"name": N, "trajectory": T}, V or T a path, or an
        array (frames x 22, DOF_NAMES order) with "t" (seconds, uniform) beside it.
    Paths and arrays are not mixed in one call. ladder: a ladder file whose skiers' true motion is
    ranked first (as --ladder). expected_order: names, best first. weights: a weights file.
    """
    inputs, arrays = [], []
    for skier in skiers:
        if _is_path(skier):
            skier = {"velocity": skier}
        if not isinstance(skier, dict):
            raise TypeError("each skier is a path or a dict, not %r" % type(skier).__name__)
        kinds = [k for k in ("velocity", "trajectory") if k in skier]
        if len(kinds) != 1:
            raise ValueError("each skier needs exactly one of 'velocity' or 'trajectory'")
        kind = kinds[0]
        value = skier[kind]
        name = str(skier.get("name", ""))
        if _is_path(value):
            inputs.append((kind, os.fspath(value), name))
        else:
            if "t" not in skier or not name:
                raise ValueError("a skier given as an array needs 'name' and 't'")
            values = np.ascontiguousarray(value, dtype=np.float64)
            if values.ndim != 2 or values.shape[1] != len(DOF_NAMES):
                raise ValueError("skier %r: expected an array of frames x %d, found shape %s"
                                 % (name, len(DOF_NAMES), values.shape))
            t = [float(x) for x in np.asarray(skier["t"], dtype=np.float64).ravel()]
            arrays.append((name, kind, t, values))
    if inputs and arrays:
        raise ValueError("give skiers as paths or as arrays, not both in one call")
    weights = os.fspath(weights) if weights is not None else ""
    expected = [str(name) for name in expected_order]
    if arrays:
        if ladder is not None:
            raise ValueError("ladder= goes with file inputs, not arrays")
        text = _skiskill.evaluate_arrays(arrays, expected, weights, float(period_s), csv)
    else:
        text = _skiskill.evaluate_files(inputs, os.fspath(ladder) if ladder else "", expected,
                                        weights, float(period_s), csv)
    return text if csv else json.loads(text)


def read_trajectory(path):
    """A trajectory or velocity CSV (validated as the program does): a dict with "t" (frames,),
    "values" (frames x 22, DOF_NAMES order), "dofs" (the names) and one array per DOF name."""
    t, values = _skiskill.read_trajectory(os.fspath(path))
    result = {"t": np.asarray(t), "values": values, "dofs": list(DOF_NAMES)}
    for i, name in enumerate(DOF_NAMES):
        result[name] = values[:, i]
    return result


def _read_pair(folder, position_file):
    folder = os.fspath(folder)
    result = {"position": read_trajectory(os.path.join(folder, position_file))}
    velocity = os.path.join(folder, "velocity.csv")
    if os.path.exists(velocity):
        result["velocity"] = read_trajectory(velocity)
    return result


def read_track(folder):
    """A `skiskill track` output folder: {"position": track.csv, "velocity": velocity.csv,
    "diagnostics": diagnostics.csv}, each as read_trajectory / read_diagnostics return them."""
    result = _read_pair(folder, "track.csv")
    diagnostics = os.path.join(os.fspath(folder), "diagnostics.csv")
    if os.path.exists(diagnostics):
        result["diagnostics"] = read_diagnostics(diagnostics)
    return result


def read_truth(folder):
    """A rendered frames folder's ground truth: {"position": truth.csv, "velocity": velocity.csv}."""
    return _read_pair(folder, "truth.csv")


def read_diagnostics(path):
    """A CSV table with a header (diagnostics.csv, accuracy.csv, scores.csv, sweep.csv): a dict of
    column name -> numpy array (float where every value is a number or empty, else str)."""
    with open(os.fspath(path), newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise InputError("%s: empty, expected a header line" % os.fspath(path))
    header, body = rows[0], rows[1:]
    table = {}
    for i, name in enumerate(header):
        column = [row[i] if i < len(row) else "" for row in body]
        try:
            table[name] = np.array([float(x) if x != "" else np.nan for x in column])
        except ValueError:
            table[name] = np.array(column, dtype=object)
    return table


#: A sweep's sweep.csv reads as any other table.
read_sweep = read_diagnostics


def read_report(path):
    """report.json (of `run`), summary.json (of `sweep`) or a cell.json, as a dict; a folder reads
    its report.json."""
    path = os.fspath(path)
    if os.path.isdir(path):
        path = os.path.join(path, "report.json")
    with open(path) as f:
        return json.load(f)


def generate(scenario, *, body=None, force=False):
    """A scenario's exact motion: {"t", "position", "velocity" (frames x 22), "initial_pose" (22,),
    "fps", "dofs"}. body: a body model file (default: the installed skier.yaml); force: past the
    work budget."""
    result = _skiskill.generate(os.fspath(scenario), os.fspath(body) if body else "", force)
    result["t"] = np.asarray(result["t"])
    result["dofs"] = list(DOF_NAMES)
    return result


def render_pose(pose, *, camera=None, body=None, backend="osmesa", background="snow",
                ground_truth=False):
    """Renders one pose (22 values, DOF_NAMES order, or a dict name -> value with the others 0) as
    the camera (a camera.json path; default: docs/contracts.md's camera) sees it. Returns the grey
    image (height x width, uint8), or with ground_truth=True a dict with "grey", "part_id" (uint8)
    and "depth_m" (float32). Raises RunError when no GL context of `backend` can be made."""
    if isinstance(pose, dict):
        unknown = set(pose) - set(DOF_NAMES)
        if unknown:
            raise ValueError("unknown DOF names: %s" % ", ".join(sorted(unknown)))
        pose = [float(pose.get(name, 0.0)) for name in DOF_NAMES]
    pose = np.asarray(pose, dtype=np.float64).ravel()
    return _skiskill.render_pose(pose, os.fspath(camera) if camera else "",
                                 os.fspath(body) if body else "", backend, background,
                                 ground_truth)
