#include "engine/common/png.h"

#include <png.h>

#include <cstring>
#include <system_error>

#include "engine/common/error.h"

namespace pushtamp {

namespace {

png_uint_32 SimplifiedFormat(PngFormat format) {
  switch (format) {
    case PngFormat::kGray8: return PNG_FORMAT_GRAY;
    case PngFormat::kRgb8: return PNG_FORMAT_RGB;
    case PngFormat::kGray16: return PNG_FORMAT_LINEAR_Y;
  }
  return PNG_FORMAT_GRAY;
}

int BytesPerPixel(PngFormat format) { return format == PngFormat::kRgb8 ? 3 : format == PngFormat::kGray16 ? 2 : 1; }

}  // namespace

void WritePng(const std::filesystem::path& path, int width_px, int height_px, PngFormat format, const void* pixels,
              int64_t stride_bytes) {
  if (width_px <= 0 || height_px <= 0) throw FileError(path.string(), "cannot write an empty png");
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width_px);
  image.height = static_cast<png_uint_32>(height_px);
  image.format = SimplifiedFormat(format);
  // libpng's row stride counts components (bytes, or 16-bit words for kGray16)
  const png_int_32 stride = static_cast<png_int_32>(stride_bytes / (format == PngFormat::kGray16 ? 2 : 1));
  const int ok = png_image_write_to_file(&image, tmp.c_str(), /*convert_to_8bit=*/0, pixels, stride, nullptr);
  if (!ok) {
    const std::string why = image.message;
    png_image_free(&image);
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw FileError(path.string(), "cannot write png: " + why);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw FileError(path.string(), "cannot replace file: " + ec.message());
  }
}

PngImage ReadPng(const std::filesystem::path& path, PngFormat format) {
  if (!std::filesystem::exists(path)) throw FileError(path.string(), "png not found");
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    const std::string why = image.message;
    png_image_free(&image);
    throw FileError(path.string(), "not a readable png: " + why);
  }
  image.format = SimplifiedFormat(format);
  PngImage out;
  out.width_px = static_cast<int>(image.width);
  out.height_px = static_cast<int>(image.height);
  out.format = format;
  out.bytes.resize(static_cast<size_t>(out.width_px) * out.height_px * BytesPerPixel(format));
  png_color black{0, 0, 0};
  if (!png_image_finish_read(&image, &black, out.bytes.data(), 0, nullptr)) {
    const std::string why = image.message;
    png_image_free(&image);
    throw FileError(path.string(), "not a readable png: " + why);
  }
  return out;
}

}  // namespace pushtamp
