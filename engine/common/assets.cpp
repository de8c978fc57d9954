#include "engine/common/assets.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/common/error.h"
#include "engine/common/installed_roots.h"

namespace pushtamp {

namespace fs = std::filesystem;

namespace {

// set before main by an installed tree's registration; a function's static, so that registration
// may run before this file's own static initialisation
struct InstalledRoots {
  fs::path assets, shaders;
};
InstalledRoots& Installed() {
  static InstalledRoots roots;
  return roots;
}

}  // namespace

bool SetInstalledRoots(const fs::path& assets, const fs::path& shaders) {
  Installed() = InstalledRoots{assets, shaders};
  return true;
}

fs::path AssetRoot() {
  if (const char* env = std::getenv("PUSHTAMP_ASSETS"); env && *env) return fs::path(env);
  if (!Installed().assets.empty()) return Installed().assets;
  return fs::path(PUSHTAMP_ASSET_DIR);
}

fs::path AssetPath(const std::string& relative) {
  fs::path path = AssetRoot() / relative;
  if (!fs::exists(path)) {
    throw Error("asset not found: " + path.string() + " (set PUSHTAMP_ASSETS to the assets/ folder)");
  }
  return path;
}

fs::path ShaderRoot() {
  if (const char* env = std::getenv("PUSHTAMP_SHADERS"); env && *env) return fs::path(env);
  if (!Installed().shaders.empty()) return Installed().shaders;
  return fs::path(PUSHTAMP_SHADER_DIR);
}

std::string ReadTextFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path.string(), "cannot open file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw FileError(path.string(), "read failed");
  return text.str();
}

void WriteTextFileAtomic(const fs::path& path, const std::string& text) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw FileError(path.string(), "cannot open file for writing");
    out << text;
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw FileError(path.string(), "write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw FileError(path.string(), "cannot replace file: " + ec.message());
  }
}

}  // namespace pushtamp
