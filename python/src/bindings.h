#pragma once

// the pushtamp python module (pushtamp._core): one Bind* per part of the api, each in its own
// translation unit so they compile in parallel; conversions between the engine's types and numpy
// live in convert.cpp. a thin layer over the engine's public headers, like the apps in app/
#include <array>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
// every translation unit converts lists the same way (pybind11 asks for one stl.h everywhere)
#include <pybind11/stl.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "engine/push/push_config.h"

namespace pushtamp::pusher {
class Pusher;
class PushOracle;
}  // namespace pushtamp::pusher

namespace pushtamp::python {

namespace py = pybind11;

void BindScene(py::module_& m);
void BindSolver(py::module_& m);
void BindPush(py::module_& m);
void BindPushers(py::module_& m);
void BindPushEnv(py::module_& m);
void BindHybrid(py::module_& m);
void BindPolicy(py::module_& m);

// the engine objects behind python ones (push.cpp's World, pushers.cpp's Pusher; None: null pusher)
pusher::PushOracle& EngineOracle(const py::handle& world);
pusher::Pusher* EnginePusher(const py::handle& pusher);

// a binary image (CV_8U 0 / 1) as a new uint8 array: (1, rows, cols) with a channel, else (rows, cols)
py::array_t<uint8_t> BinaryImage(const cv::Mat& image, bool with_channel = true);
// an array of 0 / 1 values, (rows, cols) or (1, rows, cols), any numeric dtype, as CV_8U 0 / 1;
// throws pushtamp::Error naming `what` for another shape
cv::Mat BinaryMat(const py::array& image, const std::string& what);
// a CV_8UC3 rgb image as a new (rows, cols, 3) uint8 array
py::array_t<uint8_t> RgbImage(const cv::Mat& rgb);
// rows x cols x 3 bytes (render::Frame's rgb) as a new array
py::array_t<uint8_t> RgbBytes(const uint8_t* data, int rows, int cols);

py::array_t<double> Vector(const double* data, size_t n);
py::array_t<double> Vector3(const Eigen::Vector3d& v);
py::array_t<double> Pose4x4(const Eigen::Isometry3d& X);
// exactly n numbers from any sequence or array; throws pushtamp::Error naming `what`
std::vector<double> Numbers(const py::handle& values, size_t n, const std::string& what);

// a push action from any sequence of four integers (sx, sy, ex, ey)
push::PushAction Action(const py::handle& action);
py::tuple ActionTuple(const push::PushAction& a);

// json <-> python objects (through python's json module)
py::object FromJson(const nlohmann::json& j);
nlohmann::json ToJson(const py::handle& object);

}  // namespace pushtamp::python
