#pragma once

#include <filesystem>
#include <string>

#include <Eigen/Core>

namespace pushtamp::render {

// a linked vertex + fragment program. needs a current gl context.
class ShaderProgram {
 public:
  // files relative to pushtamp::ShaderRoot(), e.g. ("mesh.vert", "mesh.frag").
  // a compile or link error throws pushtamp::Error naming the file and the driver's log
  static ShaderProgram FromFiles(const std::string& vertex_file, const std::string& fragment_file);
  // sources given directly; names are used in error messages
  static ShaderProgram FromSource(const std::string& vertex_source, const std::string& vertex_name,
                                  const std::string& fragment_source, const std::string& fragment_name);
  ShaderProgram() = default;
  ~ShaderProgram();
  ShaderProgram(ShaderProgram&& other) noexcept;
  ShaderProgram& operator=(ShaderProgram&& other) noexcept;
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void Use() const;
  unsigned id() const { return program_; }
  // -1 if the uniform is absent or optimised out (setting it is then a no-op)
  int Location(const char* name) const;

  void Set(const char* name, const Eigen::Matrix4f& m) const;
  void Set(const char* name, const Eigen::Matrix3f& m) const;
  void Set(const char* name, const Eigen::Vector4f& v) const;
  void Set(const char* name, const Eigen::Vector3f& v) const;
  void Set(const char* name, float x) const;
  void SetUint(const char* name, unsigned x) const;
  void SetBool(const char* name, bool x) const;

 private:
  unsigned program_ = 0;
};

}  // namespace pushtamp::render
