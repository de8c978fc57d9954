#include "engine/record/bag.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/record/record_support.h"
#include "tests/support/test_support.h"

namespace pushtamp::record {
namespace {

using testing::ErrorOf;

std::filesystem::path Temp(const std::string& name) { return testing_support::TestTempDir() / name; }


void WriteSmallBag(const std::filesystem::path& path) {
  BagWriter w(path);
  w.WriteText("/a", 10.0, "{\"x\": 1}");
  w.WriteJointState("/joint_states", 10.5, {"j1", "j2"}, {0.25, -1.5});
  const std::uint8_t px[6] = {0, 255, 0, 255, 255, 0};
  w.WriteMono8("/img", 11.0, 2, 3, px, "frame");
  EXPECT_EQ(w.messages(), 3u);
  EXPECT_TRUE(std::filesystem::exists(path.string() + ".active"));
  EXPECT_FALSE(std::filesystem::exists(path));
  w.Close();
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".active"));
}

TEST(Bag, WritesAndReadsTheThreeMessageTypes) {
  const auto path = Temp("pushtamp_bag_small.bag");
  WriteSmallBag(path);
  const std::vector<BagMessage> m = ReadBag(path);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].topic, "/a");
  EXPECT_EQ(m[0].type, "std_msgs/String");
  EXPECT_EQ(m[0].text, "{\"x\": 1}");
  EXPECT_DOUBLE_EQ(m[0].stamp_s, 10.0);
  EXPECT_EQ(m[1].type, "sensor_msgs/JointState");
  EXPECT_EQ(m[1].joint_names, (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(m[1].joint_positions, (std::vector<double>{0.25, -1.5}));
  EXPECT_EQ(m[2].type, "sensor_msgs/Image");
  EXPECT_EQ(m[2].encoding, "mono8");
  EXPECT_EQ(m[2].rows, 2);
  EXPECT_EQ(m[2].cols, 3);
  EXPECT_EQ(m[2].pixels, (std::vector<std::uint8_t>{0, 255, 0, 255, 255, 0}));
  std::filesystem::remove(path);
}

TEST(Bag, TheDestructorKeepsWhatWasWritten) {
  const auto path = Temp("pushtamp_bag_unclosed.bag");
  {
    BagWriter w(path, BagCompression::kNone);
    w.WriteText("/a", 1.0, "kept");
  }
  const std::vector<BagMessage> m = ReadBag(path);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].text, "kept");
  std::filesystem::remove(path);
}

TEST(Bag, BadInputNamesTheFile) {
  const auto missing = Temp("pushtamp_no_such.bag");
  std::string e = ErrorOf([&] { ReadBag(missing); });
  EXPECT_NE(e.find(missing.string()), std::string::npos) << e;
  EXPECT_NE(e.find("no such"), std::string::npos) << e;

  const auto junk = Temp("pushtamp_junk.bag");
  std::ofstream(junk) << "this is not a bag\n";
  e = ErrorOf([&] { ReadBag(junk); });
  EXPECT_NE(e.find(junk.string()), std::string::npos) << e;
  EXPECT_NE(e.find("not a readable ros bag"), std::string::npos) << e;

  // a real bag cut in half loses its index: rosbag refuses it, and so do we
  const auto whole = Temp("pushtamp_bag_whole.bag");
  WriteSmallBag(whole);
  const auto cut = Temp("pushtamp_bag_cut.bag");
  {
    std::ifstream in(whole, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  e = ErrorOf([&] { ReadBag(cut); });
  EXPECT_NE(e.find(cut.string()), std::string::npos) << e;
  EXPECT_NE(e.find("not a readable ros bag"), std::string::npos) << e;

  const std::uint8_t px = 0;
  BagWriter w(Temp("pushtamp_bag_stamp.bag"));
  EXPECT_THROW(w.WriteMono8("/img", 0.0, 1, 1, &px, ""), Error);  // stamps must be > 0
  w.Close();
  for (const auto& p : {junk, whole, cut, Temp("pushtamp_bag_stamp.bag")}) std::filesystem::remove(p);
}

TEST(Bag, AnUnwritableFolderIsNamed) {
  const std::string e = ErrorOf([&] { BagWriter w("/proc/pushtamp_cannot/x.bag"); });
  EXPECT_NE(e.find("/proc/pushtamp_cannot/x.bag"), std::string::npos) << e;
}

}  // namespace
}  // namespace pushtamp::record
