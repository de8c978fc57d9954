#include "engine/common/json_reader.h"

#include <algorithm>
#include <cmath>

#include "engine/common/assets.h"
#include "engine/common/error.h"

namespace pushtamp {

using nlohmann::json;

JsonReader::JsonReader(const json& object, std::string path, const std::string& source)
    : object_(object), path_(std::move(path)), source_(source) {
  if (!object_.is_object()) throw FieldError(source_, path_.empty() ? "<root>" : path_, "expected an object");
}

const json& JsonReader::Get(const std::string& key) const {
  auto it = object_.find(key);
  if (it == object_.end()) throw FieldError(source_, Child(key), "missing");
  return *it;
}

double JsonReader::Number(const std::string& key) const {
  const json& v = Get(key);
  if (!v.is_number()) throw FieldError(source_, Child(key), std::string("expected a number, got ") + v.type_name());
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw FieldError(source_, Child(key), "must be finite");
  return d;
}

double JsonReader::Positive(const std::string& key) const {
  const double d = Number(key);
  if (!(d > 0.0)) throw FieldError(source_, Child(key), "must be > 0");
  return d;
}

double JsonReader::NonNegative(const std::string& key) const {
  const double d = Number(key);
  if (d < 0.0) throw FieldError(source_, Child(key), "must be >= 0");
  return d;
}

long long JsonReader::Integer(const std::string& key) const {
  const json& v = Get(key);
  if (!v.is_number_integer()) throw FieldError(source_, Child(key), std::string("expected an integer, got ") + v.type_name());
  return v.get<long long>();
}

bool JsonReader::Bool(const std::string& key) const {
  const json& v = Get(key);
  if (!v.is_boolean()) throw FieldError(source_, Child(key), std::string("expected true or false, got ") + v.type_name());
  return v.get<bool>();
}

std::string JsonReader::String(const std::string& key) const {
  const json& v = Get(key);
  if (!v.is_string()) throw FieldError(source_, Child(key), std::string("expected a string, got ") + v.type_name());
  return v.get<std::string>();
}

Eigen::VectorXd JsonReader::Numbers(const std::string& key, int n) const {
  const json& v = Get(key);
  const std::string expected = "expected an array of " + std::to_string(n) + " numbers";
  if (!v.is_array() || static_cast<int>(v.size()) != n) throw FieldError(source_, Child(key), expected);
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) {
    if (!v[i].is_number()) throw FieldError(source_, Child(key), expected);
    out[i] = v[i].get<double>();
    if (!std::isfinite(out[i])) throw FieldError(source_, Child(key), "must be finite");
  }
  return out;
}

JsonReader JsonReader::Object(const std::string& key) const { return JsonReader(Get(key), Child(key), source_); }

const json& JsonReader::Array(const std::string& key) const {
  const json& v = Get(key);
  if (!v.is_array()) throw FieldError(source_, Child(key), std::string("expected an array, got ") + v.type_name());
  return v;
}

json ParseJsonFile(const std::string& path) {
  const std::string text = ReadTextFile(path);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // nlohmann reports a byte offset; turn it into a line number
    const size_t offset = std::min<size_t>(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
    throw FileError(path, std::string("invalid json: ") + e.what(), line);
  } catch (const json::exception& e) {
    // the parser's other complaints, e.g. a number too large for a double (out_of_range.406)
    throw FileError(path, std::string("invalid json: ") + e.what());
  }
}

Eigen::Isometry3d ReadPose(const JsonReader& r) {
  const Eigen::VectorXd p = r.Numbers("p_m", 3);
  const Eigen::VectorXd q = r.Numbers("q_wxyz", 4);
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= 1e-6)) {
    throw FieldError(r.source(), r.Child("q_wxyz"), "quaternion must have unit norm, has " + std::to_string(norm));
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

}  // namespace pushtamp
