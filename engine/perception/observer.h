#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "engine/perception/observation.h"
#include "engine/render/renderer.h"
#include "engine/render/scene_draw.h"

namespace pushtamp::perception {

// everything that shapes an observation; assets/config/camera.json holds the defaults
struct ObservationConfig {
  render::Camera camera;       // the depth camera over the bin
  render::Camera view_camera;  // the perspective overview (view.png)
  int rows = 100, cols = 100;  // binary image size
  double bin_margin_m = 0.02;  // the bin image covers the outer walls plus this on every side
  double epsilon = 3.0;        // "no change": ||o - o'||_2 <= epsilon (paper eqs. 5-6)
  // object image: ignore pixels of the walls and the robot (needs the body-id image)
  bool objects_ignore_walls = true;
  // read the rgb image back too (depth and body ids are always read); off saves a readback
  bool read_rgb = true;
  TopViewOptions top_view;
};

// parse a camera config json; errors name the file and the field
ObservationConfig LoadObservationConfig(const std::filesystem::path& path);
// assets/config/camera.json
ObservationConfig DefaultObservationConfig();

struct Observation {
  render::Frame frame;   // rgb, depth (metres) and body ids of the depth camera
  cv::Mat objects;       // CV_8U 0 / 1 over the bin interior (1 = object)
  cv::Mat bin;           // CV_8U 0 / 1 over the bin's outer rectangle: wall tops
  GridSpec object_grid, bin_grid;
  render::SceneDrawList bodies;  // body ids in frame.body_id -> names
};

// "did the push change this image?" per eqs. 5-6: L2 of the difference above epsilon
bool ImagesDiffer(const cv::Mat& before, const cv::Mat& after, double epsilon);

// renders the scene with the bin camera and reduces it to the two binary images.
// needs a current gl context for its whole life (see render::EglContext).
class Observer {
 public:
  explicit Observer(const ObservationConfig& config);
  ~Observer();

  // the robot is drawn only if given (by default it is out of the camera's way)
  Observation Observe(const scene::Scene& scene, const robot::KinematicTree* robot = nullptr,
                      const Eigen::VectorXd& robot_q = Eigen::VectorXd()) ;
  // the perspective overview of the whole scene
  render::Frame View(const scene::Scene& scene, const robot::KinematicTree* robot = nullptr,
                     const Eigen::VectorXd& robot_q = Eigen::VectorXd());

  const ObservationConfig& config() const { return config_; }
  render::Renderer& renderer() { return *renderer_; }

 private:
  ObservationConfig config_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<render::OffscreenTarget> target_;
};

}  // namespace pushtamp::perception
