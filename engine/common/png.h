#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace pushtamp {

// png files through libpng. (opencv's imgcodecs would do, but in debian it pulls ~120 shared
// libraries, gdal among them, into every program's start-up; see docs/DEPENDENCIES.md)
enum class PngFormat {
  kGray8,   // 1 byte per pixel
  kRgb8,    // 3 bytes per pixel, r g b
  kGray16,  // 2 bytes per pixel, host byte order
};

struct PngImage {
  int width_px = 0, height_px = 0;
  PngFormat format = PngFormat::kGray8;
  std::vector<uint8_t> bytes;  // rows top to bottom, no padding
};

// writes pixels (rows top to bottom, `stride_bytes` apart) to path.tmp, then renames it over
// path (whose folder must exist). throws pushtamp::Error naming the file when it cannot be written
void WritePng(const std::filesystem::path& path, int width_px, int height_px, PngFormat format, const void* pixels,
              int64_t stride_bytes);
// reads any png, converted to `format` (colour to grey, grey to colour, alpha dropped over black,
// 16 to 8 bits and back). throws pushtamp::Error naming the file when it is missing or not a png
PngImage ReadPng(const std::filesystem::path& path, PngFormat format);

}  // namespace pushtamp
