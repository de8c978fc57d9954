#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/render/camera.h"
#include "engine/render/mesh.h"
#include "engine/render/shader.h"

namespace pushtamp::render {

// body id 0 is "nothing drawn here"
inline constexpr std::uint32_t kNoBody = 0;

// one mesh instance to draw
struct DrawItem {
  int mesh = -1;  // a Renderer mesh handle
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  Eigen::Vector3f scale_M = Eigen::Vector3f::Ones();  // applied in M before X_WM
  Eigen::Vector4f rgba{0.8f, 0.8f, 0.8f, 1.0f};
  std::uint32_t body_id = kNoBody;
};

struct DrawOptions {
  bool shade = true;    // false: flat colours
  float ambient = 0.35f;
  Eigen::Vector3f light_direction_W{-0.35f, 0.25f, -1.0f};  // the way the light travels
};

// draws meshes into whatever framebuffer is bound, with whatever gl 3.3 core context is
// current (an EglContext for offscreen work, a glfw window for the workstation). it makes
// no context itself. all methods need that context current; destroy it before the context.
class Renderer {
 public:
  // loads shaders/mesh.vert + mesh.frag and the unit primitives; throws NoGlContextError
  // when no context is current and pushtamp::Error on a shader problem
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // uploads a mesh; returns its handle
  int AddMesh(const MeshData& mesh);
  // a mesh file through assimp, loaded once per (path, scale)
  int MeshFromFile(const std::filesystem::path& path, const Eigen::Vector3f& scale = Eigen::Vector3f::Ones());
  // unit primitives, sized by DrawItem::scale_M: a 1 m cube, a cylinder of radius 1 and
  // length 1 along z, a sphere of radius 1; all centred on the origin
  int unit_box() const { return unit_box_; }
  int unit_cylinder() const { return unit_cylinder_; }
  int unit_sphere() const { return unit_sphere_; }
  int num_meshes() const { return static_cast<int>(meshes_.size()); }

  // draws into the bound framebuffer over the current viewport; clears nothing
  void Draw(const std::vector<DrawItem>& items, const Camera& camera, const DrawOptions& options = {}) const;

  // for a window: clear the default framebuffer (colour and depth) and set the viewport
  static void ClearDefaultFramebuffer(int width_px, int height_px, const Eigen::Vector3f& rgb);

 private:
  struct GpuMesh {
    unsigned vao = 0, vbo = 0, ebo = 0;
    int num_indices = 0;
  };
  ShaderProgram program_;
  std::vector<GpuMesh> meshes_;
  std::map<std::string, int> file_meshes_;
  int unit_box_ = -1, unit_cylinder_ = -1, unit_sphere_ = -1;
};

// what one render read back. images are row-major, row 0 at the top.
struct Frame {
  int width_px = 0, height_px = 0;
  std::vector<std::uint8_t> rgb;       // 3 bytes a pixel; empty if not read
  std::vector<float> depth_m;          // z in the camera frame; 0 where nothing was drawn
  std::vector<std::uint32_t> body_id;  // kNoBody where nothing was drawn
};

struct FrameParts {
  bool rgb = true, depth = true, body_id = true;
};

// a framebuffer object: rgba8 colour, r32ui body ids, 32-bit float depth
class OffscreenTarget {
 public:
  OffscreenTarget(int width_px, int height_px);
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  // binds the fbo, sets the viewport, clears colour, ids and depth
  void BindAndClear(const Eigen::Vector3f& background_rgb);
  // reads what was drawn; depth is linearised with the camera's near and far
  Frame Read(const Camera& camera, const FrameParts& parts = {}) const;

 private:
  unsigned fbo_ = 0, color_ = 0, ids_ = 0, depth_ = 0;
  int width_px_ = 0, height_px_ = 0;
};

// render items with a camera into a target (recreated if its size differs) and read back
Frame RenderFrame(const Renderer& renderer, std::unique_ptr<OffscreenTarget>* target,
                  const std::vector<DrawItem>& items, const Camera& camera,
                  const Eigen::Vector3f& background_rgb, const DrawOptions& options = {},
                  const FrameParts& parts = {});

}  // namespace pushtamp::render
