// Off-screen rendering of the body model (and, optionally, a snow slope with gates) with exact
// ground truth beside each frame: part id, depth and the optical flow to the next pose, all
// computed from the geometry, never estimated.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "body/body_model.h"
#include "body/camera.h"
#include "render/gl_context.h"
#include "render/texture.h"

namespace skiskill {

enum class Background { kUniform, kSnow };

struct RenderOptions {
  GlBackend backend = DefaultGlBackend();
  bool lighting = false;  // Lambert + ambient; off keeps brightness constant
  double ambient = 0.35;  // share of light that is ambient when lighting is on, 0..1
  Eigen::Vector3d light_in_world = Eigen::Vector3d(0.6, 0.3, 1.0);  // direction toward the light
  TextureOptions body_texture;  // every part; part i uses seed + i and its own mean
  Background background = Background::kSnow;
  double background_grey = 90;  // kUniform: the grey level of the background, 0..255
  TextureOptions snow_texture = {200, 12, 0.25, 101, ""};
  double gate_spacing_m = 6.0;  // markers along the slalom line (y = 0), every this many m
  double gate_height_m = 0.04;  // flat marker cones, metres; 0 for none (taller ones hide feet)
  double near_m = 0.3, far_m = 300;  // clipping planes, metres

  bool Check(std::string* why) const;
};

// Renderer::Render's `parts` for the whole body.
constexpr std::uint32_t kAllParts = ~std::uint32_t{0};

// One rendered frame. Rows run from the image top; pixel (c, r) has its centre at (c, r) in
// Camera::Project coordinates.
struct RenderedFrame {
  cv::Mat grey;     // CV_8UC1, the colour frame
  cv::Mat part_id;  // CV_8UC1, 0 background, 1 + index in kPartNames
  cv::Mat depth_m;  // CV_32FC1, z of the surface in the camera frame, metres; 0 background
  cv::Mat flow_px;  // CV_32FC2, pixel motion to the next pose (dx, dy); 0 background
};

struct RenderTimings {
  double draw_ms = 0;        // uploading uniforms, drawing, glFinish
  double read_grey_ms = 0;   // reading back the colour frame
  double read_truth_ms = 0;  // reading back ids, depth and flow and splitting them
};

class Renderer {
 public:
  // Makes a GL context of options.backend, uploads meshes and textures. Throws RunError when no
  // GL context can be made, InputError for bad options or an unreadable texture image.
  Renderer(const BodyModel& model, const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws `pose` as seen by `camera`. With ground_truth, also fills part_id, depth_m and flow_px,
  // the flow toward next_pose (nullptr: the same pose, zero flow). `parts`: which body parts to
  // draw, bit i for part i of kPartNames (the others are left out, as if absent; the scene is
  // drawn as always).
  void Render(const Camera& camera, const BodyData& pose, const BodyData* next_pose,
              bool ground_truth, RenderedFrame* frame, std::uint32_t parts = kAllParts);
  // Draws only what says where the body is: part_id and depth_m, the same pixels as Render's
  // (grey and flow_px are left empty). No texture is sampled and half the bytes are read back:
  // for the tracker's visibility renders and the limb search's candidates.
  void RenderGeometry(const Camera& camera, const BodyData& pose, RenderedFrame* frame,
                      std::uint32_t parts = kAllParts);

  const RenderTimings& last_timings() const { return timings_; }
  std::string Description() const { return context_->Description(); }
  GlBackend backend() const { return context_->backend(); }

 private:
  struct GpuMesh;
  void EnsureFramebuffer(int width, int height);
  // Binds the framebuffer, clears it and draws: colour into attachment 0, geometry (id, depth,
  // flow) into attachment 1, each only when asked; returns after glFinish.
  void Draw(const Camera& camera, const BodyData& pose, const BodyData* next_pose, bool colour,
            bool geometry, std::uint32_t parts);
  // Reads attachment 1 into frame's part_id, depth_m and (with_flow) flow_px.
  void ReadGeometry(const Camera& camera, bool with_flow, RenderedFrame* frame);
  void UploadMesh(const Mesh& mesh, const cv::Mat& texture, GpuMesh* gpu);

  const BodyModel& model_;
  RenderOptions options_;
  std::unique_ptr<GlContext> context_;
  std::vector<GpuMesh> part_meshes_;
  std::vector<GpuMesh> scene_meshes_;  // snow plane, gates
  unsigned program_ = 0;
  unsigned framebuffer_ = 0, colour_buffer_ = 0, geometry_buffer_ = 0, depth_buffer_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<float> geometry_pixels_;
  RenderTimings timings_;
};

}  // namespace skiskill
