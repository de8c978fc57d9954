#pragma once

#include <filesystem>
#include <string>

namespace pushtamp {

// root of the asset tree: $PUSHTAMP_ASSETS if set, else the source tree's assets/
std::filesystem::path AssetRoot();

// an asset by path relative to AssetRoot(); throws Error naming the full path if absent
std::filesystem::path AssetPath(const std::string& relative);

// root of the glsl shaders: $PUSHTAMP_SHADERS if set, else the source tree's shaders/
std::filesystem::path ShaderRoot();

// whole file as a string; throws Error naming the file if it cannot be read
std::string ReadTextFile(const std::filesystem::path& path);

// write through a temporary file and rename, so a failed write never clobbers the old file
void WriteTextFileAtomic(const std::filesystem::path& path, const std::string& text);

}  // namespace pushtamp
