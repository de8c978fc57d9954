#include "engine/render/shader.h"

#include <utility>
#include <vector>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/render/gl.h"

namespace pushtamp::render {

namespace {

std::string InfoLog(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program) glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  else glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(std::max(length, 1), '\0');
  if (is_program) glGetProgramInfoLog(object, length, nullptr, log.data());
  else glGetShaderInfoLog(object, length, nullptr, log.data());
  std::string text(log.data());
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

GLuint Compile(GLenum kind, const std::string& source, const std::string& name) {
  GLuint shader = glCreateShader(kind);
  if (!shader) throw Error(name + ": glCreateShader failed (is a gl context current?)");
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = InfoLog(shader, false);
    glDeleteShader(shader);
    // driver logs read "0:12(3): error: ..." : the file's line 12
    throw FileError(name, "glsl compile failed:\n" + log);
  }
  return shader;
}

}  // namespace

ShaderProgram ShaderProgram::FromFiles(const std::string& vertex_file, const std::string& fragment_file) {
  const auto vpath = ShaderRoot() / vertex_file;
  const auto fpath = ShaderRoot() / fragment_file;
  return FromSource(ReadTextFile(vpath), vpath.string(), ReadTextFile(fpath), fpath.string());
}

ShaderProgram ShaderProgram::FromSource(const std::string& vertex_source, const std::string& vertex_name,
                                        const std::string& fragment_source,
                                        const std::string& fragment_name) {
  GLuint vs = Compile(GL_VERTEX_SHADER, vertex_source, vertex_name);
  GLuint fs = 0;
  try {
    fs = Compile(GL_FRAGMENT_SHADER, fragment_source, fragment_name);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = InfoLog(program, true);
    glDeleteProgram(program);
    throw Error(vertex_name + " + " + fragment_name + ": glsl link failed:\n" + log);
  }
  ShaderProgram result;
  result.program_ = program;
  return result;
}

ShaderProgram::~ShaderProgram() {
  if (program_) glDeleteProgram(program_);
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept : program_(std::exchange(other.program_, 0)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
  if (this != &other) {
    if (program_) glDeleteProgram(program_);
    program_ = std::exchange(other.program_, 0);
  }
  return *this;
}

void ShaderProgram::Use() const { glUseProgram(program_); }

int ShaderProgram::Location(const char* name) const { return glGetUniformLocation(program_, name); }

void ShaderProgram::Set(const char* name, const Eigen::Matrix4f& m) const {
  glUniformMatrix4fv(Location(name), 1, GL_FALSE, m.data());  // eigen is column-major
}
void ShaderProgram::Set(const char* name, const Eigen::Matrix3f& m) const {
  glUniformMatrix3fv(Location(name), 1, GL_FALSE, m.data());
}
void ShaderProgram::Set(const char* name, const Eigen::Vector4f& v) const {
  glUniform4fv(Location(name), 1, v.data());
}
void ShaderProgram::Set(const char* name, const Eigen::Vector3f& v) const {
  glUniform3fv(Location(name), 1, v.data());
}
void ShaderProgram::Set(const char* name, float x) const { glUniform1f(Location(name), x); }
void ShaderProgram::SetUint(const char* name, unsigned x) const { glUniform1ui(Location(name), x); }
void ShaderProgram::SetBool(const char* name, bool x) const { glUniform1i(Location(name), x ? 1 : 0); }

}  // namespace pushtamp::render
