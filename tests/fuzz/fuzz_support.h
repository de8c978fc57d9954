#pragma once

// helpers of the fuzz targets. the contract every loader must keep on any input: return, or
// throw pushtamp::Error (a clear message naming the file, line or field). any other exception
// escaping is a bug: it aborts, and libfuzzer (or the replay) reports it as a crash.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "engine/common/error.h"

namespace pushtamp::fuzz {

template <class F>
void Load(F&& load) {
  try {
    load();
  } catch (const pushtamp::Error& e) {
    // the loader's clear rejection (PUSHTAMP_FUZZ_VERBOSE=1 prints it: to see how far a seed gets)
    static const bool verbose = std::getenv("PUSHTAMP_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "fuzz: rejected: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: a %s escaped the loader: %s\n", typeid(e).name(), e.what());
    std::abort();
  }
}

// Load, and the rejection must also name the file (a path or anything printed as one)
template <class F>
void LoadNamed(const std::string& path, F&& load) {
  Load([&] {
    try {
      load();
    } catch (const pushtamp::Error& e) {
      if (std::string(e.what()).find(path) == std::string::npos) {
        std::fprintf(stderr, "fuzz: an error does not name the file %s: %s\n", path.c_str(), e.what());
        std::abort();
      }
      throw;
    }
  });
}

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// the loaders that take a path read the input from a file of this process's own (in /dev/shm
// where there is one: no disk traffic per execution)
inline std::filesystem::path WriteInput(const std::string& text, const std::string& ext) {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path shm = "/dev/shm";
    const std::filesystem::path base = std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
    const std::filesystem::path d = base / ("pushtamp_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path path = dir / ("input" + ext);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

}  // namespace pushtamp::fuzz
