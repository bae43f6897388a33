// The C++ half of the Python module `skiskill` (python/skiskill/__init__.py is the other half, and
// docs/python.md the guide): thin wrappers over the same functions the CLI calls, so that a score
// from Python is the score `skiskill evaluate` prints. Arrays cross as numpy float64 (frames x 22,
// columns in kDofNames order); InputError surfaces as skiskill.InputError (a ValueError), RunError
// as skiskill.RunError (a RuntimeError).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <tuple>
#include <vector>

#include "body/body_model.h"
#include "body/camera.h"
#include "common/data_dir.h"
#include "common/dof.h"
#include "common/error.h"
#include "common/trajectory.h"
#include "evaluator/evaluator.h"
#include "evaluator/weights_file.h"
#include "pipeline/evaluate.h"
#include "render/renderer.h"
#include "scenarios/generator.h"
#include "scenarios/scenario.h"

namespace py = pybind11;

namespace skiskill {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

EvaluationOptions Options(double period_s) {
  EvaluationOptions options;
  options.period_s = period_s;
  std::string why;
  if (!options.Check(&why)) throw InputError("", "period_s", why);
  return options;
}

// `skiskill evaluate` on files: inputs are (kind, path, name) with kind "velocity" or "trajectory"
// and name "" for the file's stem. JSON text (or CSV text), as the CLI prints it.
std::string EvaluateFiles(
    const std::vector<std::tuple<std::string, std::string, std::string>>& inputs,
    const std::string& ladder, const std::vector<std::string>& expected_order,
    const std::string& weights, double period_s, bool csv) {
  EvaluateRequest request;
  for (const auto& [kind, path, name] : inputs) {
    if (kind != "velocity" && kind != "trajectory")
      throw InputError(path, "", "kind must be 'velocity' or 'trajectory', not '" + kind + "'");
    request.inputs.push_back({path, kind == "trajectory", name});
  }
  request.ladder_path = ladder;
  request.expected_order = expected_order;
  request.weights_path = weights;
  request.options = Options(period_s);
  const EvaluationReport report = RunEvaluate(request);
  return csv ? ReportToCsv(report) : ReportToJson(report).dump(2) + "\n";
}

// The evaluator on arrays: skiers are (name, kind, t, values), values frames x 22 in kDofNames
// order, positions (kind "trajectory") or velocities (kind "velocity").
std::string EvaluateArrays(
    const std::vector<std::tuple<std::string, std::string, std::vector<double>, RowMatrix>>& skiers,
    const std::vector<std::string>& expected_order, const std::string& weights, double period_s,
    bool csv) {
  std::vector<SkierMotion> motions;
  for (const auto& [name, kind, t_s, values] : skiers) {
    const std::string source = "array '" + name + "'";
    if (kind == "trajectory") {
      motions.push_back(MotionFromTrajectory(t_s, values, name, source));
    } else if (kind == "velocity") {
      motions.push_back(MotionFromVelocity(t_s, values, name, source));
    } else {
      throw InputError(source, "", "kind must be 'velocity' or 'trajectory', not '" + kind + "'");
    }
  }
  std::optional<Weights> custom;
  if (!weights.empty()) custom = ReadWeightsFile(weights);
  const EvaluationReport report = Evaluate(motions, Options(period_s), expected_order, custom);
  return csv ? ReportToCsv(report) : ReportToJson(report).dump(2) + "\n";
}

std::tuple<std::vector<double>, RowMatrix> ReadTrajectory(const std::string& path) {
  const Trajectory trajectory = ReadTrajectoryCsv(path);
  return {trajectory.t_s, trajectory.values};
}

std::string BodyPath(const std::string& body) {
  return body.empty() ? DefaultBodyModelPath() : body;
}

py::dict GenerateMotion(const std::string& scenario_path, const std::string& body, bool force) {
  const Scenario scenario = LoadScenario(scenario_path, force);
  const BodyModel model = LoadBodyModel(BodyPath(body));
  const GeneratedMotion motion = Generate(scenario, model);
  py::dict result;
  result["t"] = motion.position.t_s;
  result["position"] = RowMatrix(motion.position.values);
  result["velocity"] = RowMatrix(motion.velocity.values);
  result["initial_pose"] = Eigen::VectorXd(motion.initial_pose);
  result["fps"] = scenario.EffectiveFps();
  return result;
}

py::array_t<uint8_t> MatToArray(const cv::Mat& mat) {
  py::array_t<uint8_t> array({mat.rows, mat.cols});
  for (int r = 0; r < mat.rows; ++r)
    std::memcpy(array.mutable_data(r, 0), mat.ptr<uint8_t>(r), static_cast<size_t>(mat.cols));
  return array;
}

py::object RenderPose(const Eigen::VectorXd& pose, const std::string& camera_path,
                      const std::string& body, const std::string& backend,
                      const std::string& background, bool ground_truth) {
  if (pose.size() != kNumDofs) {
    throw InputError("", "pose",
                     "expected " + std::to_string(kNumDofs) + " values in kDofNames order, found " +
                         std::to_string(pose.size()));
  }
  const BodyModel model = LoadBodyModel(BodyPath(body));
  const Camera camera = camera_path.empty() ? DefaultCamera() : ReadCameraJson(camera_path);
  RenderOptions options;
  options.backend = ParseGlBackend(backend);
  if (background == "uniform") {
    options.background = Background::kUniform;
  } else if (background != "snow") {
    throw InputError("", "background", "expected 'snow' or 'uniform', found '" + background + "'");
  }
  Renderer renderer(model, options);
  BodyData data;
  ForwardKinematics(model, DofVector(pose), &data);
  RenderedFrame frame;
  renderer.Render(camera, data, nullptr, ground_truth, &frame);
  if (!ground_truth) return MatToArray(frame.grey);
  py::array_t<float> depth({frame.depth_m.rows, frame.depth_m.cols});
  for (int r = 0; r < frame.depth_m.rows; ++r) {
    std::memcpy(depth.mutable_data(r, 0), frame.depth_m.ptr<float>(r),
                sizeof(float) * static_cast<size_t>(frame.depth_m.cols));
  }
  py::dict result;
  result["grey"] = MatToArray(frame.grey);
  result["part_id"] = MatToArray(frame.part_id);
  result["depth_m"] = depth;
  return result;
}

}  // namespace
}  // namespace skiskill

PYBIND11_MODULE(_skiskill, m) {
  using namespace skiskill;
  m.doc() = "skiskill's C++ core (use the skiskill package, docs/python.md)";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<RunError>(m, "RunError", PyExc_RuntimeError);
  std::vector<std::string> dofs(kDofNames.begin(), kDofNames.end());
  m.attr("DOF_NAMES") = dofs;
  std::vector<std::string> presets(kPresetNames.begin(), kPresetNames.end());
  m.attr("PRESET_NAMES") = presets;
  m.def("data_dir", [] { return DataDir().string(); });
  m.def("evaluate_files", &EvaluateFiles, py::arg("inputs"), py::arg("ladder"),
        py::arg("expected_order"), py::arg("weights"), py::arg("period_s"), py::arg("csv"));
  m.def("evaluate_arrays", &EvaluateArrays, py::arg("skiers"), py::arg("expected_order"),
        py::arg("weights"), py::arg("period_s"), py::arg("csv"));
  m.def("read_trajectory", &ReadTrajectory, py::arg("path"));
  m.def("generate", &GenerateMotion, py::arg("scenario"), py::arg("body"), py::arg("force"));
  m.def("render_pose", &RenderPose, py::arg("pose"), py::arg("camera"), py::arg("body"),
        py::arg("backend"), py::arg("background"), py::arg("ground_truth"));
}
