#include "engine/render/renderer.h"

#include <algorithm>
#include <memory>
#include <sstream>

#include "engine/common/error.h"
#include "engine/render/egl_context.h"
#include "engine/render/gl.h"

namespace pushtamp::render {

Renderer::Renderer() {
  if (!HaveCurrentGlContext()) {
    throw NoGlContextError("renderer: no opengl context is current (make an EglContext or a window first)");
  }
  program_ = ShaderProgram::FromFiles("mesh.vert", "mesh.frag");
  unit_box_ = AddMesh(MakeBoxMesh(Eigen::Vector3f::Ones()));
  unit_cylinder_ = AddMesh(MakeCylinderMesh(1.0f, 1.0f, 48));
  unit_sphere_ = AddMesh(MakeSphereMesh(1.0f, 24, 48));
  CheckGlError("renderer setup");
}

Renderer::~Renderer() {
  for (const GpuMesh& m : meshes_) {
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ebo);
    glDeleteVertexArrays(1, &m.vao);
  }
}

int Renderer::AddMesh(const MeshData& mesh) {
  if (mesh.positions_M.size() != mesh.normals_M.size()) throw Error("mesh: positions and normals differ in count");
  for (std::uint32_t i : mesh.indices) {
    if (i >= mesh.positions_M.size()) throw Error("mesh: index out of range");
  }
  // interleaved position + normal
  std::vector<float> vertices;
  vertices.reserve(mesh.positions_M.size() * 6);
  for (size_t i = 0; i < mesh.positions_M.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertices.push_back(mesh.positions_M[i][k]);
    for (int k = 0; k < 3; ++k) vertices.push_back(mesh.normals_M[i][k]);
  }
  GpuMesh g;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &g.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  g.num_indices = static_cast<int>(mesh.indices.size());
  meshes_.push_back(g);
  CheckGlError("upload mesh");
  return static_cast<int>(meshes_.size()) - 1;
}

int Renderer::MeshFromFile(const std::filesystem::path& path, const Eigen::Vector3f& scale) {
  std::ostringstream key;
  key << path.string() << '|' << scale.x() << ',' << scale.y() << ',' << scale.z();
  if (auto it = file_meshes_.find(key.str()); it != file_meshes_.end()) return it->second;
  const int id = AddMesh(LoadMeshFile(path, scale));
  file_meshes_[key.str()] = id;
  return id;
}

void Renderer::Draw(const std::vector<DrawItem>& items, const Camera& camera, const DrawOptions& options) const {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);  // meshes from files are not always closed or consistently wound
  glDisable(GL_BLEND);
  program_.Use();
  program_.Set("u_view", camera.ViewMatrix());
  program_.Set("u_projection", camera.ProjectionMatrix());
  program_.Set("u_eye_W", Eigen::Vector3f(camera.X_WC.translation().cast<float>()));
  program_.Set("u_light_dir_W", options.light_direction_W);
  program_.Set("u_ambient", options.ambient);
  program_.SetBool("u_shade", options.shade);
  for (const DrawItem& item : items) {
    if (item.mesh < 0 || item.mesh >= num_meshes()) throw Error("renderer: draw item with unknown mesh handle");
    const GpuMesh& g = meshes_[item.mesh];
    Eigen::Matrix4f X_WM = item.X_WM.matrix().cast<float>();
    X_WM.block<3, 3>(0, 0) = X_WM.block<3, 3>(0, 0) * item.scale_M.asDiagonal();
    // normals go by the inverse transpose: R * diag(1 / s)
    const Eigen::Matrix3f normal_WM =
        item.X_WM.linear().cast<float>() * item.scale_M.cwiseInverse().asDiagonal();
    program_.Set("u_X_WM", X_WM);
    program_.Set("u_normal_WM", normal_WM);
    program_.Set("u_rgba", item.rgba);
    program_.SetUint("u_body_id", item.body_id);
    glBindVertexArray(g.vao);
    glDrawElements(GL_TRIANGLES, g.num_indices, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  CheckGlError("renderer draw");
}

void Renderer::ClearDefaultFramebuffer(int width_px, int height_px, const Eigen::Vector3f& rgb) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width_px, height_px);
  glClearColor(rgb.x(), rgb.y(), rgb.z(), 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

OffscreenTarget::OffscreenTarget(int width_px, int height_px) : width_px_(width_px), height_px_(height_px) {
  if (width_px <= 0 || height_px <= 0) throw Error("offscreen target: size must be positive");
  if (!HaveCurrentGlContext()) throw NoGlContextError("offscreen target: no opengl context is current");
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width_px > max_size || height_px > max_size) {
    throw Error("offscreen target: " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                " exceeds GL_MAX_RENDERBUFFER_SIZE " + std::to_string(max_size));
  }
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  auto make = [&](unsigned* rb, GLenum format, GLenum attachment) {
    glGenRenderbuffers(1, rb);
    glBindRenderbuffer(GL_RENDERBUFFER, *rb);
    glRenderbufferStorage(GL_RENDERBUFFER, format, width_px, height_px);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, *rb);
  };
  make(&color_, GL_RGBA8, GL_COLOR_ATTACHMENT0);
  make(&ids_, GL_R32UI, GL_COLOR_ATTACHMENT1);
  make(&depth_, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw Error("offscreen target: framebuffer incomplete (status " + std::to_string(status) + ")");
  }
  CheckGlError("offscreen target");
}

OffscreenTarget::~OffscreenTarget() {
  glDeleteRenderbuffers(1, &color_);
  glDeleteRenderbuffers(1, &ids_);
  glDeleteRenderbuffers(1, &depth_);
  glDeleteFramebuffers(1, &fbo_);
}

void OffscreenTarget::BindAndClear(const Eigen::Vector3f& background_rgb) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  glViewport(0, 0, width_px_, height_px_);
  const float rgba[] = {background_rgb.x(), background_rgb.y(), background_rgb.z(), 1.0f};
  const GLuint no_body[] = {kNoBody, 0, 0, 0};
  const float far_depth = 1.0f;
  glClearBufferfv(GL_COLOR, 0, rgba);
  glClearBufferuiv(GL_COLOR, 1, no_body);
  glClearBufferfv(GL_DEPTH, 0, &far_depth);
  CheckGlError("offscreen clear");
}

Frame OffscreenTarget::Read(const Camera& camera, const FrameParts& parts) const {
  Frame frame;
  frame.width_px = width_px_;
  frame.height_px = height_px_;
  const int W = width_px_, H = height_px_;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  // gl rows run bottom-up; every image here runs top-down
  auto flip_rows = [H](auto& data, size_t row_elems) {
    for (int r = 0; r < H / 2; ++r) {
      std::swap_ranges(data.begin() + r * row_elems, data.begin() + (r + 1) * row_elems,
                       data.begin() + (H - 1 - r) * row_elems);
    }
  };
  if (parts.rgb) {
    frame.rgb.resize(static_cast<size_t>(W) * H * 3);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, W, H, GL_RGB, GL_UNSIGNED_BYTE, frame.rgb.data());
    flip_rows(frame.rgb, static_cast<size_t>(W) * 3);
  }
  if (parts.body_id) {
    frame.body_id.resize(static_cast<size_t>(W) * H);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, W, H, GL_RED_INTEGER, GL_UNSIGNED_INT, frame.body_id.data());
    flip_rows(frame.body_id, static_cast<size_t>(W));
  }
  if (parts.depth) {
    frame.depth_m.resize(static_cast<size_t>(W) * H);
    glReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, frame.depth_m.data());
    flip_rows(frame.depth_m, static_cast<size_t>(W));
    for (float& d : frame.depth_m) d = d >= 1.0f ? 0.0f : static_cast<float>(camera.LinearizeDepth(d));
  }
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  CheckGlError("offscreen read");
  return frame;
}

Frame RenderFrame(const Renderer& renderer, std::unique_ptr<OffscreenTarget>* target,
                  const std::vector<DrawItem>& items, const Camera& camera,
                  const Eigen::Vector3f& background_rgb, const DrawOptions& options, const FrameParts& parts) {
  if (!*target || (*target)->width_px() != camera.width_px || (*target)->height_px() != camera.height_px) {
    target->reset();
    *target = std::make_unique<OffscreenTarget>(camera.width_px, camera.height_px);
  }
  (*target)->BindAndClear(background_rgb);
  renderer.Draw(items, camera, options);
  Frame frame = (*target)->Read(camera, parts);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return frame;
}

}  // namespace pushtamp::render
