#include "render/renderer.h"

#include <chrono>
#include <cmath>

#include "common/elapsed.h"
#include "common/error.h"
#include "common/world.h"

namespace skiskill {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position_in_part;
layout(location = 1) in vec3 normal_in_part;
layout(location = 2) in vec2 uv;
uniform mat4 cam_from_part;
uniform mat4 next_cam_from_part;
uniform vec4 intrinsics;  // fx, fy, cx, cy (pixels)
uniform vec2 image_size;  // pixels
uniform vec2 near_far;    // metres
out vec3 point_in_cam;
out vec3 next_point_in_cam;
out vec3 normal_in_cam;
out vec2 tex_uv;
void main() {
  vec4 p = cam_from_part * vec4(position_in_part, 1.0);
  point_in_cam = p.xyz;
  next_point_in_cam = (next_cam_from_part * vec4(position_in_part, 1.0)).xyz;
  normal_in_cam = mat3(cam_from_part) * normal_in_part;
  tex_uv = uv;
  float n = near_far.x, f = near_far.y;
  // OpenCV pixel (u, v) with centres at integers maps to window (u + 0.5, v + 0.5): row 0 of the
  // read-back image is the image top.
  gl_Position = vec4(2.0 * intrinsics.x / image_size.x * p.x + (2.0 * (intrinsics.z + 0.5) / image_size.x - 1.0) * p.z,
                     2.0 * intrinsics.y / image_size.y * p.y + (2.0 * (intrinsics.w + 0.5) / image_size.y - 1.0) * p.z,
                     (f + n) / (f - n) * p.z - 2.0 * f * n / (f - n), p.z);
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 point_in_cam;
in vec3 next_point_in_cam;
in vec3 normal_in_cam;
in vec2 tex_uv;
uniform sampler2D surface_texture;
uniform float part_id;
uniform int lighting;
uniform vec3 light_in_cam;
uniform float ambient;
uniform vec4 intrinsics;
uniform int colour_wanted;  // 0: only the geometry is read back (RenderGeometry)
layout(location = 0) out vec4 colour;
layout(location = 1) out vec4 geometry;
void main() {
  float grey = 0.0;
  if (colour_wanted != 0) {
    grey = texture(surface_texture, tex_uv).r;
    if (lighting != 0) {
      float lambert = abs(dot(normalize(normal_in_cam), light_in_cam));
      grey *= ambient + (1.0 - ambient) * lambert;
    }
  }
  colour = vec4(grey, grey, grey, 1.0);
  vec2 pixel = intrinsics.xy * point_in_cam.xy / point_in_cam.z + intrinsics.zw;
  vec2 next_pixel = intrinsics.xy * next_point_in_cam.xy / next_point_in_cam.z + intrinsics.zw;
  geometry = vec4(part_id, point_in_cam.z, next_pixel - pixel);
}
)";

void ToGl(const Eigen::Isometry3d& transform, float out[16]) {
  const Eigen::Matrix4f m = transform.matrix().cast<float>();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) out[c * 4 + r] = m(r, c);  // column-major
  }
}

// The slope: a plane at z = 0 from x = -80 m to just before the camera, 40 m wide, UVs in
// metres / tile.
Mesh SnowPlane(double x_max, double tile_m) {
  Mesh mesh;
  const double x0 = kSlopeFarX_m, x1 = x_max, y0 = -kSlopeHalfWidth_m, y1 = kSlopeHalfWidth_m;
  const int nx = 24, ny = 8;  // tessellated so perspective clipping stays well conditioned
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const double x = x0 + (x1 - x0) * i / nx, y = y0 + (y1 - y0) * j / ny;
      mesh.positions_in_part.emplace_back(float(x), float(y), 0.f);
      mesh.normals_in_part.emplace_back(0.f, 0.f, 1.f);
      mesh.uvs.emplace_back(float(x / tile_m), float(y / tile_m));
    }
  }
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const std::uint32_t a = i * (ny + 1) + j, b = a + 1, c = a + ny + 1, d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
    }
  }
  return mesh;
}

// Slalom markers: cones at (x, 0, 0).
Mesh Gates(double spacing_m, double height_m, double x_max) {
  Mesh mesh;
  if (height_m <= 0 || spacing_m <= 0) return mesh;
  const int segments = 12;
  const double radius = 0.12;
  for (double x = std::floor(kSlopeFarX_m / spacing_m) * spacing_m; x < x_max - 1.0;
       x += spacing_m) {
    const auto apex = static_cast<std::uint32_t>(mesh.positions_in_part.size());
    mesh.positions_in_part.emplace_back(float(x), 0.f, float(height_m));
    mesh.normals_in_part.emplace_back(0.f, 0.f, 1.f);
    mesh.uvs.emplace_back(0.5f, 0.5f);
    for (int s = 0; s <= segments; ++s) {
      const double a = 2 * M_PI * s / segments;
      mesh.positions_in_part.emplace_back(float(x + radius * std::cos(a)),
                                          float(radius * std::sin(a)), 0.f);
      mesh.normals_in_part.emplace_back(float(std::cos(a)), float(std::sin(a)), 0.5f);
      mesh.uvs.emplace_back(float(s) / segments, 0.f);
    }
    for (int s = 0; s < segments; ++s)
      mesh.indices.insert(mesh.indices.end(), {apex, apex + 1 + s, apex + 2 + s});
  }
  return mesh;
}

}  // namespace

struct Renderer::GpuMesh {
  unsigned vao = 0, vbo = 0, ebo = 0, texture = 0;
  int index_count = 0;
};

bool RenderOptions::Check(std::string* why) const {
  if (!(ambient >= 0 && ambient <= 1)) return *why = "ambient must be in [0, 1]", false;
  if (!(background_grey >= 0 && background_grey <= 255))
    return *why = "background_grey must be in [0, 255]", false;
  if (!(near_m > 0 && far_m > near_m)) return *why = "need 0 < near_m < far_m", false;
  if (light_in_world.norm() < 1e-9) return *why = "light_in_world must not be zero", false;
  if (!body_texture.Check(why)) return *why = "body_texture: " + *why, false;
  if (!snow_texture.Check(why)) return *why = "snow_texture: " + *why, false;
  return true;
}

Renderer::Renderer(const BodyModel& model, const RenderOptions& options)
    : model_(model), options_(options) {
  std::string why;
  if (!options_.Check(&why)) throw InputError("", "render options", why);
  context_ = GlContext::Create(options_.backend);
  std::unique_lock<std::shared_mutex> setup(GlLifetimeMutex());  // gl_context.h
  const GlFunctions& gl = context_->gl();

  auto compile = [&](GLenum type, const char* source) {
    const GLuint shader = gl.CreateShader(type);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048];
      gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
      throw RunError(std::string("shader compilation failed: ") + log);
    }
    return shader;
  };
  const GLuint vertex = compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fragment = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  program_ = gl.CreateProgram();
  gl.AttachShader(program_, vertex);
  gl.AttachShader(program_, fragment);
  gl.LinkProgram(program_);
  GLint linked = 0;
  gl.GetProgramiv(program_, GL_LINK_STATUS, &linked);
  gl.DeleteShader(vertex);
  gl.DeleteShader(fragment);
  if (!linked) throw RunError("shader program failed to link");

  const cv::Mat image = options_.body_texture.image_path.empty()
                            ? cv::Mat()
                            : LoadTextureImage(options_.body_texture.image_path);
  part_meshes_.resize(kNumParts);
  for (int i = 0; i < kNumParts; ++i) {
    const Mesh& mesh = model_.meshes[i];
    TextureOptions texture = options_.body_texture;
    // Parts differ a little in mean brightness, as clothes do; the noise is what the tracker uses.
    static constexpr double kMeanOffset[kNumParts] = {12, -8, 4, -8, 4, -16, 0, -16, 0};
    texture.mean_grey = std::clamp(texture.mean_grey + kMeanOffset[i], 0.0, 255.0);
    UploadMesh(mesh,
               image.empty() ? MakeNoiseTexture(texture, mesh.uv_extent_m.x(), mesh.uv_extent_m.y(),
                                                texture.seed + 17u * i)
                             : image,
               &part_meshes_[i]);
  }
  if (options_.background == Background::kSnow) {
    const double x_max = kSlopeNearX_m;  // the slope ends just before the default camera
    const double tile_m = 8.0;
    scene_meshes_.resize(2);
    UploadMesh(SnowPlane(x_max, tile_m),
               MakeNoiseTexture(options_.snow_texture, tile_m, tile_m, options_.snow_texture.seed),
               &scene_meshes_[0]);
    UploadMesh(Gates(options_.gate_spacing_m, options_.gate_height_m, x_max - 6.0),
               cv::Mat(1, 1, CV_8U, cv::Scalar(60)), &scene_meshes_[1]);
  }
}

Renderer::~Renderer() {
  if (!context_) return;
  // Then context_'s destructor takes the lock again, on its own.
  std::unique_lock<std::shared_mutex> teardown(GlLifetimeMutex());  // gl_context.h
  context_->MakeCurrent();
  const GlFunctions& gl = context_->gl();
  for (auto* meshes : {&part_meshes_, &scene_meshes_}) {
    for (GpuMesh& mesh : *meshes) {
      gl.DeleteVertexArrays(1, &mesh.vao);
      gl.DeleteBuffers(1, &mesh.vbo);
      gl.DeleteBuffers(1, &mesh.ebo);
      gl.DeleteTextures(1, &mesh.texture);
    }
  }
  if (framebuffer_ != 0) {
    gl.DeleteFramebuffers(1, &framebuffer_);
    gl.DeleteRenderbuffers(1, &colour_buffer_);
    gl.DeleteRenderbuffers(1, &geometry_buffer_);
    gl.DeleteRenderbuffers(1, &depth_buffer_);
  }
  gl.DeleteProgram(program_);
}

void Renderer::UploadMesh(const Mesh& mesh, const cv::Mat& texture, GpuMesh* gpu) {
  const GlFunctions& gl = context_->gl();
  std::vector<float> interleaved;
  interleaved.reserve(mesh.positions_in_part.size() * 8);
  for (size_t v = 0; v < mesh.positions_in_part.size(); ++v) {
    const auto& p = mesh.positions_in_part[v];
    const auto& n = mesh.normals_in_part[v];
    const auto& uv = mesh.uvs[v];
    interleaved.insert(interleaved.end(),
                       {p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), uv.x(), uv.y()});
  }
  gl.GenVertexArrays(1, &gpu->vao);
  gl.BindVertexArray(gpu->vao);
  gl.GenBuffers(1, &gpu->vbo);
  gl.BindBuffer(GL_ARRAY_BUFFER, gpu->vbo);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
                interleaved.data(), GL_STATIC_DRAW);
  gl.GenBuffers(1, &gpu->ebo);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu->ebo);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                mesh.indices.data(), GL_STATIC_DRAW);
  const GLsizei stride = 8 * sizeof(float);
  for (int attribute = 0; attribute < 3; ++attribute) {
    gl.EnableVertexAttribArray(attribute);
    gl.VertexAttribPointer(
        attribute, attribute == 2 ? 2 : 3, GL_FLOAT, GL_FALSE, stride,
        reinterpret_cast<const void*>(static_cast<std::uintptr_t>(attribute * 3 * sizeof(float))));
  }
  gl.BindVertexArray(0);
  gpu->index_count = static_cast<int>(mesh.indices.size());

  cv::Mat pixels = texture.isContinuous() ? texture : texture.clone();
  gl.GenTextures(1, &gpu->texture);
  gl.BindTexture(GL_TEXTURE_2D, gpu->texture);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, pixels.cols, pixels.rows, 0, GL_RED, GL_UNSIGNED_BYTE,
                pixels.data);
  gl.GenerateMipmap(GL_TEXTURE_2D);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
}

void Renderer::EnsureFramebuffer(int width, int height) {
  if (width == width_ && height == height_) return;
  const GlFunctions& gl = context_->gl();
  if (framebuffer_ == 0) {
    gl.GenFramebuffers(1, &framebuffer_);
    gl.GenRenderbuffers(1, &colour_buffer_);
    gl.GenRenderbuffers(1, &geometry_buffer_);
    gl.GenRenderbuffers(1, &depth_buffer_);
  }
  gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  const struct {
    unsigned buffer;
    GLenum format, attachment;
  } attachments[] = {{colour_buffer_, GL_R8, GL_COLOR_ATTACHMENT0},
                     {geometry_buffer_, GL_RGBA32F, GL_COLOR_ATTACHMENT1},
                     {depth_buffer_, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT}};
  for (const auto& a : attachments) {
    gl.BindRenderbuffer(GL_RENDERBUFFER, a.buffer);
    gl.RenderbufferStorage(GL_RENDERBUFFER, a.format, width, height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, a.attachment, GL_RENDERBUFFER, a.buffer);
  }
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw RunError("the off-screen framebuffer is incomplete (" + std::to_string(width) + "x" +
                   std::to_string(height) + ")");
  }
  width_ = width;
  height_ = height;
  geometry_pixels_.resize(static_cast<size_t>(width) * height * 4);
}

void Renderer::Render(const Camera& camera, const BodyData& pose, const BodyData* next_pose,
                      bool ground_truth, RenderedFrame* frame, std::uint32_t parts) {
  std::unique_lock<std::shared_mutex> drawing(GlLifetimeMutex());  // gl_context.h
  const auto start = std::chrono::steady_clock::now();
  Draw(camera, pose, next_pose, /*colour=*/true, ground_truth, parts);
  timings_.draw_ms = MsSince(start);

  const GlFunctions& gl = context_->gl();
  const auto read_start = std::chrono::steady_clock::now();
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  frame->grey.create(camera.height, camera.width, CV_8UC1);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.ReadPixels(0, 0, camera.width, camera.height, GL_RED, GL_UNSIGNED_BYTE, frame->grey.data);
  timings_.read_grey_ms = MsSince(read_start);
  timings_.read_truth_ms = 0;
  if (!ground_truth) return;

  const auto truth_start = std::chrono::steady_clock::now();
  ReadGeometry(camera, /*with_flow=*/true, frame);
  timings_.read_truth_ms = MsSince(truth_start);
}

void Renderer::RenderGeometry(const Camera& camera, const BodyData& pose, RenderedFrame* frame,
                              std::uint32_t parts) {
  std::unique_lock<std::shared_mutex> drawing(GlLifetimeMutex());  // gl_context.h
  const auto start = std::chrono::steady_clock::now();
  Draw(camera, pose, nullptr, /*colour=*/false, /*geometry=*/true, parts);
  timings_.draw_ms = MsSince(start);
  timings_.read_grey_ms = 0;
  frame->grey.release();
  frame->flow_px.release();
  const auto truth_start = std::chrono::steady_clock::now();
  ReadGeometry(camera, /*with_flow=*/false, frame);
  timings_.read_truth_ms = MsSince(truth_start);
}

void Renderer::Draw(const Camera& camera, const BodyData& pose, const BodyData* next_pose,
                    bool colour, bool geometry, std::uint32_t parts) {
  context_->MakeCurrent();
  const GlFunctions& gl = context_->gl();
  EnsureFramebuffer(camera.width, camera.height);
  gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  gl.Viewport(0, 0, camera.width, camera.height);
  const GLenum buffers[] = {colour ? GLenum(GL_COLOR_ATTACHMENT0) : GLenum(GL_NONE),
                            GL_COLOR_ATTACHMENT1};
  gl.DrawBuffers(geometry ? 2 : 1, buffers);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  const float background[4] = {float(options_.background_grey / 255.0), 0, 0, 1};
  const float zeros[4] = {0, 0, 0, 0};
  const float far_depth = 1.0f;
  if (colour) gl.ClearBufferfv(GL_COLOR, 0, background);
  if (geometry) gl.ClearBufferfv(GL_COLOR, 1, zeros);
  gl.ClearBufferfv(GL_DEPTH, 0, &far_depth);

  gl.UseProgram(program_);
  auto location = [&](const char* name) { return gl.GetUniformLocation(program_, name); };
  gl.Uniform4f(location("intrinsics"), float(camera.fx), float(camera.fy), float(camera.cx),
               float(camera.cy));
  gl.Uniform2f(location("image_size"), float(camera.width), float(camera.height));
  gl.Uniform2f(location("near_far"), float(options_.near_m), float(options_.far_m));
  gl.Uniform1i(location("lighting"), options_.lighting ? 1 : 0);
  gl.Uniform1i(location("colour_wanted"), colour ? 1 : 0);
  const Eigen::Vector3d light_in_cam =
      (camera.cam_from_world.linear() * options_.light_in_world).normalized();
  gl.Uniform3f(location("light_in_cam"), float(light_in_cam.x()), float(light_in_cam.y()),
               float(light_in_cam.z()));
  gl.Uniform1f(location("ambient"), float(options_.ambient));
  gl.Uniform1i(location("surface_texture"), 0);
  gl.ActiveTexture(GL_TEXTURE0);
  const GLint cam_from_part_location = location("cam_from_part");
  const GLint next_location = location("next_cam_from_part");
  const GLint part_id_location = location("part_id");

  auto draw = [&](const GpuMesh& mesh, const Eigen::Isometry3d& cam_from_part,
                  const Eigen::Isometry3d& next_cam_from_part, float part_id) {
    if (mesh.index_count == 0) return;
    float matrix[16];
    ToGl(cam_from_part, matrix);
    gl.UniformMatrix4fv(cam_from_part_location, 1, GL_FALSE, matrix);
    ToGl(next_cam_from_part, matrix);
    gl.UniformMatrix4fv(next_location, 1, GL_FALSE, matrix);
    gl.Uniform1f(part_id_location, part_id);
    gl.BindTexture(GL_TEXTURE_2D, mesh.texture);
    gl.BindVertexArray(mesh.vao);
    gl.DrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
  };
  const BodyData& next = next_pose != nullptr ? *next_pose : pose;
  for (int i = 0; i < kNumParts; ++i) {
    if (!(parts >> i & 1u)) continue;
    draw(part_meshes_[i], camera.cam_from_world * pose.world_from_part[i],
         camera.cam_from_world * next.world_from_part[i], float(i + 1));
  }
  for (const GpuMesh& mesh : scene_meshes_)
    draw(mesh, camera.cam_from_world, camera.cam_from_world, 0.f);
  gl.BindVertexArray(0);
  gl.Finish();
}

void Renderer::ReadGeometry(const Camera& camera, bool with_flow, RenderedFrame* frame) {
  const GlFunctions& gl = context_->gl();
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
  // Without the flow, the id and depth channels alone (half the pixels' bytes to convert).
  const int channels = with_flow ? 4 : 2;
  gl.ReadPixels(0, 0, camera.width, camera.height, with_flow ? GL_RGBA : GL_RG, GL_FLOAT,
                geometry_pixels_.data());
  frame->part_id.create(camera.height, camera.width, CV_8UC1);
  frame->depth_m.create(camera.height, camera.width, CV_32FC1);
  if (with_flow) frame->flow_px.create(camera.height, camera.width, CV_32FC2);
  const float* g = geometry_pixels_.data();
  for (int r = 0; r < camera.height; ++r) {
    auto* ids = frame->part_id.ptr<std::uint8_t>(r);
    auto* depth = frame->depth_m.ptr<float>(r);
    auto* flow = with_flow ? frame->flow_px.ptr<cv::Vec2f>(r) : nullptr;
    for (int c = 0; c < camera.width; ++c, g += channels) {
      ids[c] = static_cast<std::uint8_t>(g[0] + 0.5f);  // ids are whole and >= 0
      depth[c] = ids[c] != 0 ? g[1] : 0.f;
      if (flow) flow[c] = ids[c] != 0 ? cv::Vec2f(g[2], g[3]) : cv::Vec2f(0.f, 0.f);
    }
  }
}

}  // namespace skiskill
