#pragma once

// an installed tree's folders (cmake --install). AssetRoot() and ShaderRoot() (assets.h) take
// $PUSHTAMP_ASSETS / $PUSHTAMP_SHADERS first, then these, then the source tree's assets/ and
// shaders/. find_package(pushtamp) compiles a source into each program that links the engine
// which calls this before main with its install's share/pushtamp/{assets,shaders}
// (cmake/pushtamp-config.cmake.in); empty paths undo it.
#include <filesystem>

namespace pushtamp {

// returns true (so a static initialiser can call it)
bool SetInstalledRoots(const std::filesystem::path& assets, const std::filesystem::path& shaders);

}  // namespace pushtamp
