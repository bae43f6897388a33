#include "tools/fit_command.h"

#include <httplib.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <functional>
#include <future>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "common/output_folder.h"
#include "pipeline/camera.h"
#include "tools/commands.h"
#include "tools/fit_page.h"

namespace skiskill {
namespace {

// Runs tasks one at a time on a thread of its own, each call waiting for its task's result (an
// exception thrown by the task is rethrown to the caller).
class SerialExecutor {
 public:
  SerialExecutor() : thread_([this] { Loop(); }) {}
  ~SerialExecutor() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void Run(const std::function<void()>& task) {
    std::packaged_task<void()> packaged(task);
    std::future<void> result = packaged.get_future();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      tasks_.push_back(std::move(packaged));
    }
    wake_.notify_all();
    result.get();
  }

 private:
  void Loop() {
    for (;;) {
      std::packaged_task<void()> task;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return done_ || !tasks_.empty(); });
        if (tasks_.empty()) return;
        task = std::move(tasks_.front());
        tasks_.pop_front();
      }
      task();
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::packaged_task<void()>> tasks_;
  bool done_ = false;
  std::thread thread_;
};

std::string PoseCsv(const DofVector& q) {
  std::ostringstream out;
  out.precision(17);
  for (int d = 0; d < kNumDofs; ++d) out << (d ? "," : "") << q[d];
  return out.str();
}

void Reply(httplib::Response& response, int status, const nlohmann::json& body) {
  response.status = status;
  response.set_content(body.dump(), "application/json");
}

// The JSON body of a POST, or an InputError saying why not.
nlohmann::json RequestJson(const httplib::Request& request) {
  try {
    nlohmann::json json = nlohmann::json::parse(request.body);
    if (!json.is_object()) throw InputError("", "request", "expected a JSON object");
    return json;
  } catch (const nlohmann::json::exception& e) {
    throw InputError("", "request", std::string("not valid JSON: ") + e.what());
  }
}

double Number(const nlohmann::json& json, const char* key) {
  if (!json.contains(key) || !json.at(key).is_number())
    throw InputError("", key, "expected a number");
  const double value = json.at(key).get<double>();
  if (!std::isfinite(value)) throw InputError("", key, "expected a finite number");
  return value;
}

std::string PoseField(const nlohmann::json& json) {
  if (!json.contains("pose") || !json.at("pose").is_string())
    throw InputError("", "pose", "expected \"pose\": 22 comma-separated numbers");
  return json.at("pose").get<std::string>();
}

}  // namespace

int RunFit(const FitRequest& request, std::ostream& log) {
  if (request.out_dir.empty()) throw InputError("", "--out", "an output folder is required");
  const BodyModel model = LoadBodyModel(request.body_model_path);
  FitSession session(model, OpenFrames(request.clip, request.camera_path), request.backend,
                     request.foreground);
  const std::string poor_camera = PoorCalibrationWarning(request.clip, request.camera_path);
  if (!poor_camera.empty()) std::cerr << "skiskill fit: warning: " << poor_camera << "\n";
  const DofVector start = FitStartPose(request, model);
  session.Frame(request.frame);  // the fitted frame exists
  CheckOutputPath(request.out_dir, {request.clip, request.camera_path, request.init_path});
  if (!request.serve) {
    if (!request.refine) {
      log << "wrote " << SaveFit(request, start, start) << "\n";
      return 0;
    }
    const PoseRefinement refined = session.Refine(request.frame, start);
    session.ReleaseRenderer();
    const double refuse = TrackerOptions().refuse_initial_iou;
    if (!refined.after.silhouette_measured || refined.after.silhouette_iou < refuse) {
      throw RunError("the refined pose does not agree with frame " + std::to_string(request.frame) +
                     "'s foreground (silhouette IoU " +
                     (refined.after.silhouette_measured
                          ? std::to_string(refined.after.silhouette_iou)
                          : std::string("not measured")) +
                     ", at least " + std::to_string(refuse) +
                     " needed): nothing written; start nearer the skier, or fit with --serve");
    }
    log << "refined against frame " << request.frame << "'s silhouette: IoU "
        << (refined.before.silhouette_measured ? std::to_string(refined.before.silhouette_iou)
                                               : std::string("-"))
        << " -> " << refined.after.silhouette_iou << "\n";
    if (!refined.after.undetermined_dofs.empty()) {
      log << "not determined by the silhouette (they keep the start's values; set them by eye with "
             "--serve where the clip shows them):"
          << UndeterminedDofsText(refined.after) << "\n";
    }
    if (refined.after.hand_fit_far_off) {
      log << "the refinement moved the joint angles the silhouette checks by "
          << refined.after.hand_fit_error_rms_rad * 180 / M_PI
          << " deg RMS, so the start was at least that far off: those it cannot check are likely "
             "off as far or further (fit.json: hand_fit_error_rms_deg)\n";
    }
    if (!refined.after.moved_unchecked_dofs.empty()) {
      log << "the refinement moved DOFs the silhouette cannot check by more than it can tell "
             "apart:"
          << MovedUncheckedText(refined.after, refined.moved)
          << ": their refined values are guesses; set them by eye with --serve, or fit again "
             "with --no-refine (fit.json: moved_unchecked)\n";
    }
    if (refined.after.hand_fit_unverified) {
      log << "the silhouette checks too few joint angles to tell how far off the start was: "
             "nothing vouches for this fit; check it by eye with --serve (fit.json: "
             "hand_fit_unverified)\n";
    }
    if (refined.after.texture_plain) {
      char texture[32];
      std::snprintf(texture, sizeof texture, "%.1f", refined.after.texture_std_grey);
      log << "the suit is too plain to track (its texture " << texture << " grey SD, under "
          << TrackerOptions().plain_texture_std_grey
          << "): what the silhouette does not determine may drift with every frame ok, so `track` "
             "will make frame 0 weak (fit.json: texture_plain; docs/tracker.md)\n";
    }
    log << "wrote " << SaveFit(request, start, refined.pose, &refined) << "\n";
    return 0;
  }

  httplib::Server server;
  // Keep-alive connections hold a worker, and Quit waits for them: short.
  server.set_keep_alive_timeout(1);
  // Every request's work runs on one thread, in order: the renderer's GL context lives there.
  SerialExecutor executor;
  auto guarded = [&](const std::function<void(const httplib::Request&, httplib::Response&)>& f) {
    return [&, f](const httplib::Request& req, httplib::Response& res) {
      try {
        executor.Run([&] { f(req, res); });
      } catch (const InputError& e) {
        Reply(res, 400, {{"error", e.what()}});
      } catch (const std::exception& e) {
        Reply(res, 500, {{"error", e.what()}});
      }
    };
  };
  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(kFitPageHtml, "text/html; charset=utf-8");
  });
  server.Get("/api/session", guarded([&](const httplib::Request&, httplib::Response& res) {
               nlohmann::ordered_json dofs = nlohmann::json::array();
               for (int d = 0; d < kNumDofs; ++d) {
                 dofs.push_back({{"name", kDofNames[d]},
                                 {"lower", model.limits[d].lower},
                                 {"upper", model.limits[d].upper},
                                 {"translation", IsTranslationDof(d)}});
               }
               Reply(res, 200,
                     {{"clip", request.clip},
                      {"frame", request.frame},
                      {"frames", session.frame_count()},
                      {"width", session.camera().width},
                      {"height", session.camera().height},
                      {"pose", PoseCsv(start)},
                      {"dofs", dofs}});
             }));
  server.Get("/api/overlay.png", guarded([&](const httplib::Request& req, httplib::Response& res) {
               if (!req.has_param("frame") || !req.has_param("pose"))
                 throw InputError("", "request", "expected ?frame=N&pose=22 numbers");
               const std::string frame_text = req.get_param_value("frame");
               size_t used = 0;
               int frame = -1;
               try {
                 frame = std::stoi(frame_text, &used);
               } catch (const std::exception&) {
                 used = 0;
               }
               if (used == 0 || used != frame_text.size())
                 throw InputError("", "frame", "expected a frame index");
               const DofVector pose = ParsePose(req.get_param_value("pose"), model);
               const std::vector<unsigned char> png = session.OverlayPng(frame, pose);
               res.set_content(reinterpret_cast<const char*>(png.data()), png.size(), "image/png");
             }));
  server.Post("/api/move", guarded([&](const httplib::Request& req, httplib::Response& res) {
                const nlohmann::json body = RequestJson(req);
                const DofVector pose = ParsePose(PoseField(body), model);
                const DofVector moved = session.MovePelvis(
                    pose, Number(body, "dx_px"), Number(body, "dy_px"), Number(body, "depth_m"));
                Reply(res, 200, {{"pose", PoseCsv(moved)}});
              }));
  // The last refinement, saved in fit.json while the pose is still the one it reached.
  std::optional<PoseRefinement> last_refinement;
  server.Post("/api/refine", guarded([&](const httplib::Request& req, httplib::Response& res) {
                const nlohmann::json body = RequestJson(req);
                const DofVector pose = ParsePose(PoseField(body), model);
                const int frame = static_cast<int>(Number(body, "frame"));
                if (frame != Number(body, "frame") || frame < 0)
                  throw InputError("", "frame", "expected a frame index");
                last_refinement = session.Refine(frame, pose);
                nlohmann::ordered_json reply = RefinementJson(*last_refinement);
                reply["pose"] = PoseCsv(last_refinement->pose);
                Reply(res, 200, reply);
              }));
  server.Post(
      "/api/save", guarded([&](const httplib::Request& req, httplib::Response& res) {
        const nlohmann::json body = RequestJson(req);
        const DofVector pose = ParsePose(PoseField(body), model);
        const bool refined = last_refinement && last_refinement->pose == pose;
        Reply(res, 200,
              {{"path", SaveFit(request, start, pose, refined ? &*last_refinement : nullptr)}});
      }));
  // Quit: the main thread, not a handler, stops the server (a handler's stop() leaves accept()
  // waiting), once the reply is on its way.
  std::mutex quit_mutex;
  std::condition_variable quit_signal;
  bool quit = false;
  server.Post("/api/quit", [&](const httplib::Request&, httplib::Response& res) {
    Reply(res, 200, {{"quit", true}});
    std::lock_guard<std::mutex> lock(quit_mutex);
    quit = true;
    quit_signal.notify_all();
  });
  const int port = request.port == 0
                       ? server.bind_to_any_port("127.0.0.1")
                       : (server.bind_to_port("127.0.0.1", request.port) ? request.port : -1);
  if (port < 0) {
    throw RunError("cannot listen on 127.0.0.1:" + std::to_string(request.port) +
                   " (in use? --port 0 picks a free one)");
  }
  log << "skiskill fit: serving http://127.0.0.1:" << port
      << "/ (the page's Quit, or Ctrl-C, stops it)" << std::endl;
  bool listened = true, listener_done = false;
  std::thread listener([&] {
    const bool ok = server.listen_after_bind();
    std::lock_guard<std::mutex> lock(quit_mutex);
    listened = ok;
    listener_done = true;
    quit_signal.notify_all();
  });
  {
    std::unique_lock<std::mutex> lock(quit_mutex);
    quit_signal.wait(lock, [&] { return quit || listener_done; });
  }
  server.stop();
  listener.join();
  executor.Run([&] { session.ReleaseRenderer(); });  // on the thread its GL context is current on
  if (!quit && !listened) throw RunError("the page's server stopped unexpectedly");
  log << "skiskill fit: stopped" << std::endl;
  return 0;
}

std::function<int()> DefineFitCommand(CLI::App* app) {
  auto request = std::make_shared<FitRequest>();
  auto rough = std::make_shared<std::vector<double>>();
  auto backend = std::make_shared<std::string>(std::string(GlBackendName(DefaultGlBackend())));
  app->add_option("clip", request->clip, "a frames folder or a video file")->required();
  app->add_option("--camera", request->camera_path, "camera.json for a video file");
  app->add_option("--out", request->out_dir, "output folder: init.csv and fit.json")->required();
  app->add_option("--init", request->init_path, "a starting pose (trajectory CSV, first row)");
  CLI::Option* rough_option =
      app->add_option(
             "--rough", *rough,
             "a rough start X,Y,HEADING: pelvis on the snow at (X, Y) in W, metres, facing "
             "HEADING degrees from +x toward +y")
          ->delimiter(',')
          ->expected(3);
  app->add_option("--stance", request->stance,
                  "the rough start's joints: ski (the basic slalom stance) or upright (every "
                  "joint 0)")
      ->capture_default_str()
      ->needs(rough_option);
  app->add_option("--frame", request->frame, "the frame to fit on")->capture_default_str();
  CLI::Option* serve =
      app->add_flag("--serve", request->serve, "serve the fitting page on 127.0.0.1");
  app->add_flag("!--no-refine", request->refine,
                "headless: write the start pose as given, without refining it against the "
                "frame's silhouette")
      ->excludes(serve);
  app->add_option("--port", request->port, "the page's port (0: any free one)")
      ->check(CLI::Range(0, 65535))
      ->needs(serve);
  app->add_option("--body", request->body_model_path, "body model file");
  app->add_option("--shadow-ratio", request->foreground.shadow_ratio, kShadowRatioHelp)
      ->capture_default_str();
  app->add_option("--backend", *backend, "GL backend: egl or osmesa")->capture_default_str();
  app->add_flag("--force", request->force,
                "write into an --out folder holding files skiskill did not write (kept)");
  return [=] {
    request->backend = ParseGlBackend(*backend);
    if (!rough->empty()) request->rough = Eigen::Vector3d((*rough)[0], (*rough)[1], (*rough)[2]);
    return RunFit(*request, std::cout);
  };
}

}  // namespace skiskill
