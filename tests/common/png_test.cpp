#include "engine/common/png.h"

#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp {
namespace {

namespace fs = std::filesystem;

fs::path Dir() {
  const fs::path dir = testing_support::TestTempDir() / "pushtamp_png";
  fs::create_directories(dir);
  return dir;
}

TEST(Png, Gray8RoundTripsExactlyAndHonoursTheStride) {
  // 3 x 2 pixels in rows of 4 bytes (one byte of padding per row)
  const uint8_t rows[] = {0, 1, 255, 99, 7, 128, 200, 99};
  const fs::path path = Dir() / "g8.png";
  WritePng(path, 3, 2, PngFormat::kGray8, rows, 4);
  const PngImage back = ReadPng(path, PngFormat::kGray8);
  ASSERT_EQ(back.width_px, 3);
  ASSERT_EQ(back.height_px, 2);
  EXPECT_EQ(back.bytes, (std::vector<uint8_t>{0, 1, 255, 7, 128, 200}));
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
}

TEST(Png, Gray16KeepsEveryValue) {
  // depth in millimetres: the full range, host byte order
  const std::vector<uint16_t> mm = {0, 1, 255, 256, 1234, 65535};
  const fs::path path = Dir() / "g16.png";
  WritePng(path, 3, 2, PngFormat::kGray16, mm.data(), 3 * 2);
  const PngImage back = ReadPng(path, PngFormat::kGray16);
  ASSERT_EQ(back.bytes.size(), mm.size() * 2);
  std::vector<uint16_t> got(mm.size());
  std::memcpy(got.data(), back.bytes.data(), back.bytes.size());
  EXPECT_EQ(got, mm);
}

TEST(Png, RgbReadsBackAsRgbAndAsGray) {
  const uint8_t rgb[] = {255, 0, 0, 0, 0, 0};  // red, black
  const fs::path path = Dir() / "rgb.png";
  WritePng(path, 2, 1, PngFormat::kRgb8, rgb, 6);
  const PngImage back = ReadPng(path, PngFormat::kRgb8);
  EXPECT_EQ(back.bytes, (std::vector<uint8_t>{255, 0, 0, 0, 0, 0}));
  const PngImage gray = ReadPng(path, PngFormat::kGray8);
  ASSERT_EQ(gray.bytes.size(), 2u);
  EXPECT_GT(gray.bytes[0], 0);
  EXPECT_EQ(gray.bytes[1], 0);
}

TEST(Png, BadFilesNameThePath) {
  const fs::path missing = Dir() / "missing.png";
  try {
    ReadPng(missing, PngFormat::kGray8);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos) << e.what();
  }
  const fs::path text = Dir() / "text.png";
  std::ofstream(text) << "not a png";
  try {
    ReadPng(text, PngFormat::kRgb8);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("text.png"), std::string::npos) << e.what();
  }
  // an unwritable place: a file where the directory should be
  const uint8_t px = 0;
  EXPECT_THROW(WritePng(text / "x.png", 1, 1, PngFormat::kGray8, &px, 1), Error);
}

}  // namespace
}  // namespace pushtamp
