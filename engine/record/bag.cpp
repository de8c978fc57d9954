// built as c++17: the ros 1 message headers use std::allocator<void>::rebind, gone in c++20
#include "engine/record/bag.h"

#include <system_error>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>

#include "engine/common/error.h"

namespace pushtamp::record {

namespace {

ros::Time Stamp(double stamp_s) {
  if (!(stamp_s > 0.0)) throw Error("bag: a stamp must be > 0 s, got " + std::to_string(stamp_s));
  ros::Time t;
  t.fromSec(stamp_s);
  return t;
}

std::filesystem::path ActivePath(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  p += ".active";
  return p;
}

}  // namespace

struct BagWriter::Impl {
  rosbag::Bag bag;
};

BagWriter::BagWriter(const std::filesystem::path& path, BagCompression compression)
    : impl_(std::make_unique<Impl>()), path_(path) {
  try {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    impl_->bag.open(ActivePath(path).string(), rosbag::bagmode::Write);
    switch (compression) {
      case BagCompression::kNone: impl_->bag.setCompression(rosbag::compression::Uncompressed); break;
      case BagCompression::kLz4: impl_->bag.setCompression(rosbag::compression::LZ4); break;
      case BagCompression::kBz2: impl_->bag.setCompression(rosbag::compression::BZ2); break;
    }
  } catch (const std::exception& e) {
    throw FileError(path.string(), std::string("cannot write the bag: ") + e.what());
  }
}

BagWriter::~BagWriter() {
  try {
    Close();
  } catch (...) {
    // the .active file stays for the user to inspect
  }
}

void BagWriter::WriteText(const std::string& topic, double stamp_s, const std::string& text) {
  std_msgs::String m;
  m.data = text;
  try {
    impl_->bag.write(topic, Stamp(stamp_s), m);
  } catch (const rosbag::BagException& e) {
    throw FileError(path_.string(), std::string("cannot write to the bag: ") + e.what());
  }
  ++messages_;
}

void BagWriter::WriteJointState(const std::string& topic, double stamp_s, const std::vector<std::string>& names,
                                const std::vector<double>& positions) {
  sensor_msgs::JointState m;
  m.header.stamp = Stamp(stamp_s);
  m.header.seq = static_cast<std::uint32_t>(messages_);
  m.name = names;
  m.position = positions;
  try {
    impl_->bag.write(topic, m.header.stamp, m);
  } catch (const rosbag::BagException& e) {
    throw FileError(path_.string(), std::string("cannot write to the bag: ") + e.what());
  }
  ++messages_;
}

void BagWriter::WriteMono8(const std::string& topic, double stamp_s, int rows, int cols, const std::uint8_t* pixels,
                           const std::string& frame_id) {
  sensor_msgs::Image m;
  m.header.stamp = Stamp(stamp_s);
  m.header.seq = static_cast<std::uint32_t>(messages_);
  m.header.frame_id = frame_id;
  m.height = static_cast<std::uint32_t>(rows);
  m.width = static_cast<std::uint32_t>(cols);
  m.encoding = "mono8";
  m.is_bigendian = 0;
  m.step = static_cast<std::uint32_t>(cols);
  m.data.assign(pixels, pixels + static_cast<size_t>(rows) * static_cast<size_t>(cols));
  try {
    impl_->bag.write(topic, m.header.stamp, m);
  } catch (const rosbag::BagException& e) {
    throw FileError(path_.string(), std::string("cannot write to the bag: ") + e.what());
  }
  ++messages_;
}

void BagWriter::Close() {
  if (closed_) return;
  closed_ = true;
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    throw FileError(path_.string(), std::string("cannot close the bag: ") + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(ActivePath(path_), path_, ec);
  if (ec) throw FileError(path_.string(), "cannot rename " + ActivePath(path_).string() + ": " + ec.message());
}

std::vector<BagMessage> ReadBag(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw FileError(file, "no such bag file");
  std::vector<BagMessage> out;
  try {
    rosbag::Bag bag;
    bag.open(file, rosbag::bagmode::Read);
    rosbag::View view(bag);
    for (const rosbag::MessageInstance& m : view) {
      BagMessage b;
      b.topic = m.getTopic();
      b.type = m.getDataType();
      b.stamp_s = m.getTime().toSec();
      if (const auto s = m.instantiate<std_msgs::String>()) {
        b.text = s->data;
      } else if (const auto j = m.instantiate<sensor_msgs::JointState>()) {
        b.joint_names = j->name;
        b.joint_positions = j->position;
      } else if (const auto im = m.instantiate<sensor_msgs::Image>()) {
        b.rows = static_cast<int>(im->height);
        b.cols = static_cast<int>(im->width);
        b.encoding = im->encoding;
        b.pixels = im->data;
      }
      out.push_back(std::move(b));
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw FileError(file, std::string("not a readable ros bag: ") + e.what());
  } catch (const ros::Exception& e) {
    throw FileError(file, std::string("not a readable ros bag: ") + e.what());
  } catch (const std::exception& e) {
    // a truncated message body surfaces as a serialization or allocation error
    throw FileError(file, std::string("not a readable ros bag: ") + e.what());
  }
  return out;
}

}  // namespace pushtamp::record
