// built as c++17: the ros 1 message headers use std::allocator<void>::rebind, gone in c++20
#include "engine/record/bag.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>

#include "engine/common/error.h"
#include "engine/record/bag_check.h"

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

// the length fields of a serialised message, checked against its bytes
enum class Body { kString, kJointState, kImage };

class BodyWalk {
 public:
  BodyWalk(const std::vector<std::uint8_t>& bytes, const std::string& file, const rosbag::MessageInstance& m)
      : b_(bytes), file_(file), m_(m) {}
  void Skip(std::uint64_t n) {
    if (n > b_.size() - at_) {
      throw FileError(file_, "not a readable ros bag: a " + m_.getDataType() + " message on " + m_.getTopic() +
                                 " holds a length beyond its " + std::to_string(b_.size()) + " bytes");
    }
    at_ += n;
  }
  std::uint64_t U32() {
    const std::uint64_t at = at_;
    Skip(4);
    std::uint32_t v;
    std::memcpy(&v, b_.data() + at, 4);
    return v;
  }
  void String() { Skip(U32()); }
  void Array(std::uint64_t element_bytes) { Skip(U32() * element_bytes); }
  void Strings() {
    const std::uint64_t n = U32();
    Skip(0);
    if (n > (b_.size() - at_) / 4) Skip(n * 4);  // each string has at least its length
    for (std::uint64_t k = 0; k < n; ++k) String();
  }
  void Header() {
    Skip(4 + 8);  // seq, stamp
    String();     // frame_id
  }

 private:
  const std::vector<std::uint8_t>& b_;
  const std::string& file_;
  const rosbag::MessageInstance& m_;
  std::uint64_t at_ = 0;
};

void CheckBody(const rosbag::MessageInstance& m, Body body, const std::string& file) {
  std::vector<std::uint8_t> bytes(m.size());
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  m.write(out);
  BodyWalk w(bytes, file, m);
  switch (body) {
    case Body::kString:
      w.String();
      break;
    case Body::kJointState:
      w.Header();
      w.Strings();  // name
      w.Array(8);   // position
      w.Array(8);   // velocity
      w.Array(8);   // effort
      break;
    case Body::kImage:
      w.Header();
      w.Skip(4 + 4);  // height, width
      w.String();     // encoding
      w.Skip(1 + 4);  // is_bigendian, step
      w.Array(1);     // data
      break;
  }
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
  // librosbag trusts the file's lengths and offsets: they are checked first
  {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) throw FileError(file, "cannot read the bag");
    CheckBagStructure(bytes, file);
  }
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
      // roscpp sizes a message's arrays from their length fields before it reads them: the
      // lengths are checked against the message's bytes first
      if (m.isType<std_msgs::String>()) {
        CheckBody(m, Body::kString, file);
        b.text = m.instantiate<std_msgs::String>()->data;
      } else if (m.isType<sensor_msgs::JointState>()) {
        CheckBody(m, Body::kJointState, file);
        const auto j = m.instantiate<sensor_msgs::JointState>();
        b.joint_names = j->name;
        b.joint_positions = j->position;
      } else if (m.isType<sensor_msgs::Image>()) {
        CheckBody(m, Body::kImage, file);
        const auto im = m.instantiate<sensor_msgs::Image>();
        b.rows = static_cast<int>(im->height);
        b.cols = static_cast<int>(im->width);
        b.encoding = im->encoding;
        b.pixels = im->data;
      }
      out.push_back(std::move(b));
    }
    bag.close();
  } catch (const Error&) {
    throw;  // already names the file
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
