// conversions between the engine's images, vectors and poses and numpy arrays: every array
// handed to python is a new copy (the engine's buffers are not shared)
#include <cstring>

#include "engine/common/error.h"
#include "python/src/bindings.h"

namespace pushtamp::python {

py::array_t<uint8_t> BinaryImage(const cv::Mat& image, bool with_channel) {
  if (!image.empty() && image.type() != CV_8U) throw Error("python: a binary image must be CV_8U");
  const cv::Mat c = image.isContinuous() ? image : image.clone();
  std::vector<py::ssize_t> shape = {c.rows, c.cols};
  if (with_channel) shape.insert(shape.begin(), 1);
  py::array_t<uint8_t> out(shape);
  if (!c.empty()) std::memcpy(out.mutable_data(), c.data, c.total());
  return out;
}

cv::Mat BinaryMat(const py::array& image, const std::string& what) {
  const py::array_t<uint8_t, py::array::c_style | py::array::forcecast> a(image);
  int rows = 0, cols = 0;
  if (a.ndim() == 2) {
    rows = static_cast<int>(a.shape(0));
    cols = static_cast<int>(a.shape(1));
  } else if (a.ndim() == 3 && a.shape(0) == 1) {
    rows = static_cast<int>(a.shape(1));
    cols = static_cast<int>(a.shape(2));
  } else {
    throw Error(what + ": expected a (rows, cols) or (1, rows, cols) image of 0 / 1 values");
  }
  cv::Mat m(rows, cols, CV_8U);
  const uint8_t* src = a.data();
  for (int i = 0; i < rows * cols; ++i) m.data[i] = src[i] ? 1 : 0;
  return m;
}

py::array_t<uint8_t> RgbBytes(const uint8_t* data, int rows, int cols) {
  py::array_t<uint8_t> out(std::vector<py::ssize_t>{rows, cols, 3});
  std::memcpy(out.mutable_data(), data, static_cast<size_t>(rows) * cols * 3);
  return out;
}

py::array_t<uint8_t> RgbImage(const cv::Mat& rgb) {
  if (rgb.type() != CV_8UC3) throw Error("python: an rgb image must be CV_8UC3");
  const cv::Mat c = rgb.isContinuous() ? rgb : rgb.clone();
  return RgbBytes(c.data, c.rows, c.cols);
}

py::array_t<double> Vector(const double* data, size_t n) {
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  std::memcpy(out.mutable_data(), data, n * sizeof(double));
  return out;
}

py::array_t<double> Vector3(const Eigen::Vector3d& v) { return Vector(v.data(), 3); }

py::array_t<double> Pose4x4(const Eigen::Isometry3d& X) {
  py::array_t<double> out(std::vector<py::ssize_t>{4, 4});
  double* d = out.mutable_data();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) d[r * 4 + c] = X.matrix()(r, c);
  }
  return out;
}

std::vector<double> Numbers(const py::handle& values, size_t n, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  } catch (const py::error_already_set&) {
    throw Error(what + ": expected " + std::to_string(n) + " numbers");
  }
  if (!a || static_cast<size_t>(a.size()) != n) throw Error(what + ": expected " + std::to_string(n) + " numbers");
  return std::vector<double>(a.data(), a.data() + n);
}

push::PushAction Action(const py::handle& action) {
  const std::vector<double> v = Numbers(action, 4, "push action (sx, sy, ex, ey)");
  int cells[4];
  for (int i = 0; i < 4; ++i) {
    cells[i] = static_cast<int>(v[i]);
    if (cells[i] != v[i]) throw Error("push action (sx, sy, ex, ey): entry " + std::to_string(i) + " is not an integer");
  }
  return {cells[0], cells[1], cells[2], cells[3]};
}

py::tuple ActionTuple(const push::PushAction& a) { return py::make_tuple(a.sx, a.sy, a.ex, a.ey); }

py::object FromJson(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

nlohmann::json ToJson(const py::handle& object) {
  const std::string text = py::str(py::module_::import("json").attr("dumps")(object));
  return nlohmann::json::parse(text);
}

}  // namespace pushtamp::python
