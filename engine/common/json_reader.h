#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace pushtamp {

// reads the fields of one json object strictly; every error names the source file and the
// full field path, e.g. "s.json: field 'blocks[2].pose.p_m': expected an array of 3 numbers"
class JsonReader {
 public:
  JsonReader(const nlohmann::json& object, std::string path, const std::string& source);

  const nlohmann::json& Get(const std::string& key) const;
  bool Has(const std::string& key) const { return object_.contains(key); }

  double Number(const std::string& key) const;
  double Positive(const std::string& key) const;
  double NonNegative(const std::string& key) const;
  long long Integer(const std::string& key) const;
  bool Bool(const std::string& key) const;
  std::string String(const std::string& key) const;
  Eigen::VectorXd Numbers(const std::string& key, int n) const;
  JsonReader Object(const std::string& key) const;
  const nlohmann::json& Array(const std::string& key) const;

  // "path.key", the name used in errors
  std::string Child(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& source() const { return source_; }

 private:
  const nlohmann::json& object_;
  std::string path_;
  std::string source_;
};

// a pose as the project writes it, {"p_m": [x, y, z], "q_wxyz": [w, x, y, z]}: a quaternion off
// unit norm by more than 1e-6 is an error naming its field
Eigen::Isometry3d ReadPose(const JsonReader& r);

// parse a json file; a syntax error names the file and line
nlohmann::json ParseJsonFile(const std::string& path);

}  // namespace pushtamp
