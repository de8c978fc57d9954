#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "engine/perception/observation.h"
#include "engine/render/renderer.h"
#include "engine/render/scene_draw.h"

namespace pushtamp::perception {

// how the binary images are made
enum class Sampling {
  // each grid rendered by its own top-down orthographic camera with one pixel over each cell
  // centre (TopDownGridCamera): two renders of rows x cols pixels
  kGridCameras,
  // the depth camera's image, searched along the vertical line over each cell centre
  kDepthCamera,
};

// the top-down grid cameras of Sampling::kGridCameras (heights are world z)
struct GridCameraOptions {
  double eye_z_m = 1.0;
  double near_m = 0.05;
  double far_m = 2.0;
};

// everything that shapes an observation; assets/config/camera.json holds the defaults
struct ObservationConfig {
  render::Camera camera;       // the depth camera over the bin (the paper's 640 x 480)
  render::Camera view_camera;  // the perspective overview (view.png)
  int rows = 100, cols = 100;  // binary image size
  double bin_margin_m = 0.02;  // the bin image covers the outer walls plus this on every side
  double epsilon = 3.0;        // "no change": ||o - o'||_2 <= epsilon (paper eqs. 5-6)
  // object image: ignore pixels of the walls and the robot (needs the body-id image)
  bool objects_ignore_walls = true;
  // read the rgb image back too (depth and body ids are always read); off saves a readback
  bool read_rgb = true;
  TopViewOptions top_view;
  Sampling sampling = Sampling::kGridCameras;
  GridCameraOptions grid_camera;
};

// parse a camera config json; errors name the file and the field
ObservationConfig LoadObservationConfig(const std::filesystem::path& path);
// assets/config/camera.json
ObservationConfig DefaultObservationConfig();

struct Observation {
  // rgb, depth (metres) and body ids of the render the object image was made from: the depth
  // camera's (Sampling::kDepthCamera) or the object grid camera's (kGridCameras)
  render::Frame frame;
  render::Camera object_camera, bin_camera;  // the cameras the two images were made from
  cv::Mat objects;       // CV_8U 0 / 1 over the bin interior (1 = object)
  cv::Mat bin;           // CV_8U 0 / 1 over the bin's outer rectangle: wall tops
  GridSpec object_grid, bin_grid;
  render::SceneDrawList bodies;  // body ids in frame.body_id -> names
};

// "did the push change this image?" per eqs. 5-6: L2 of the difference above epsilon
bool ImagesDiffer(const cv::Mat& before, const cv::Mat& after, double epsilon);

// renders the scene (the grid cameras or the depth camera, per the config) and reduces it to
// the two binary images. needs a current gl context for its whole life (see render::EglContext).
class Observer {
 public:
  explicit Observer(const ObservationConfig& config);
  ~Observer();

  // the robot is drawn only if given (by default it is out of the camera's way)
  Observation Observe(const scene::Scene& scene, const robot::KinematicTree* robot = nullptr,
                      const Eigen::VectorXd& robot_q = Eigen::VectorXd());
  // the depth camera's rgb, depth and body ids (pushtamp render's rgb.png and depth.png)
  render::Frame CameraFrame(const scene::Scene& scene, const robot::KinematicTree* robot = nullptr,
                            const Eigen::VectorXd& robot_q = Eigen::VectorXd());
  // the perspective overview of the whole scene
  render::Frame View(const scene::Scene& scene, const robot::KinematicTree* robot = nullptr,
                     const Eigen::VectorXd& robot_q = Eigen::VectorXd());

  const ObservationConfig& config() const { return config_; }
  render::Renderer& renderer() { return *renderer_; }

 private:
  ObservationConfig config_;
  std::unique_ptr<render::Renderer> renderer_;
  // one target for the observation renders, one for the camera and overview frames, so
  // alternating calls do not reallocate framebuffers
  std::unique_ptr<render::OffscreenTarget> target_, view_target_;
};

}  // namespace pushtamp::perception
