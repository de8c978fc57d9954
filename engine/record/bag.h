#pragma once

// ros 1 bags through debian's librosbag (rosbag_storage): no roscore to write or read. three
// message types: std_msgs/String (json text), sensor_msgs/JointState and sensor_msgs/Image
// (mono8). this header keeps the ros types out of the rest of the engine (their headers build as
// c++17 only, see CMakeLists.txt).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace pushtamp::record {

struct BagMessage {
  std::string topic;
  std::string type;       // "std_msgs/String", "sensor_msgs/JointState", "sensor_msgs/Image", or another
  double stamp_s = 0.0;   // the bag's receipt time, seconds since the epoch
  std::string text;       // std_msgs/String
  std::vector<std::string> joint_names;  // sensor_msgs/JointState
  std::vector<double> joint_positions;
  int rows = 0, cols = 0;                // sensor_msgs/Image
  std::string encoding;
  std::vector<std::uint8_t> pixels;      // rows * cols, row-major (mono8)
};

enum class BagCompression { kNone, kLz4, kBz2 };

// writes FILE.active and renames it to FILE when closed (as rosbag record does), so a bag that
// is there is whole. the destructor closes too: what was written is kept.
class BagWriter {
 public:
  explicit BagWriter(const std::filesystem::path& path, BagCompression compression = BagCompression::kLz4);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  void WriteText(const std::string& topic, double stamp_s, const std::string& text);
  void WriteJointState(const std::string& topic, double stamp_s, const std::vector<std::string>& names,
                       const std::vector<double>& positions);
  // a mono8 image: rows * cols bytes, row-major
  void WriteMono8(const std::string& topic, double stamp_s, int rows, int cols, const std::uint8_t* pixels,
                  const std::string& frame_id);
  void Close();
  const std::filesystem::path& path() const { return path_; }
  std::uint64_t messages() const { return messages_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
  std::uint64_t messages_ = 0;
  bool closed_ = false;
};

// every message of the bag in time order; throws pushtamp::Error naming the file for a missing
// file or one rosbag cannot read (not a bag, truncated, unindexed)
std::vector<BagMessage> ReadBag(const std::filesystem::path& path);

}  // namespace pushtamp::record
