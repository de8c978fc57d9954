#include "engine/perception/observer.h"

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/perception/images.h"

namespace pushtamp::perception {

namespace {

const Eigen::Vector3f kBackground{1.0f, 1.0f, 1.0f};

}  // namespace

ObservationConfig LoadObservationConfig(const std::filesystem::path& path) {
  const std::string source = path.string();
  const nlohmann::json j = ParseJsonFile(source);
  JsonReader root(j, "", source);
  ObservationConfig config;
  config.camera = render::CameraFromJson(root.Get("camera"), "camera", source);
  config.view_camera = render::CameraFromJson(root.Get("view_camera"), "view_camera", source);
  JsonReader obs = root.Object("observation");
  const Eigen::VectorXd size = obs.Numbers("size_px", 2);
  if (size[0] < 1 || size[1] < 1 || size[0] > 4096 || size[1] > 4096 || size[0] != std::floor(size[0]) ||
      size[1] != std::floor(size[1])) {
    throw FieldError(source, obs.Child("size_px"), "expected [rows, cols], whole numbers in 1..4096");
  }
  config.rows = static_cast<int>(size[0]);
  config.cols = static_cast<int>(size[1]);
  config.bin_margin_m = obs.NonNegative("bin_margin_m");
  config.epsilon = obs.NonNegative("epsilon");
  config.objects_ignore_walls = obs.Bool("objects_ignore_walls");
  config.top_view.floor_z_m = obs.Number("floor_z_m");
  config.top_view.min_height_m = obs.Positive("min_height_m");
  config.top_view.max_height_m = obs.Positive("max_height_m");
  config.top_view.step_m = obs.Positive("step_m");
  config.top_view.tolerance_m = obs.Positive("tolerance_m");
  if (config.top_view.max_height_m <= config.top_view.min_height_m) {
    throw FieldError(source, obs.Child("max_height_m"), "must exceed min_height_m");
  }
  return config;
}

ObservationConfig DefaultObservationConfig() { return LoadObservationConfig(AssetPath("config/camera.json")); }

bool ImagesDiffer(const cv::Mat& before, const cv::Mat& after, double epsilon) {
  return ImageDifferenceL2(before, after) > epsilon;
}

Observer::Observer(const ObservationConfig& config)
    : config_(config), renderer_(std::make_unique<render::Renderer>()) {}

Observer::~Observer() = default;

Observation Observer::Observe(const scene::Scene& scene, const robot::KinematicTree* robot,
                              const Eigen::VectorXd& robot_q) {
  render::SceneDrawOptions options;
  options.plate = false;  // outside the bin camera's concern
  options.robot = robot;
  options.robot_q = robot_q;
  Observation obs;
  obs.bodies = render::BuildSceneDrawList(*renderer_, scene, options);
  obs.frame = render::RenderFrame(*renderer_, &target_, obs.bodies.items, config_.camera, kBackground, {},
                                  render::FrameParts{config_.read_rgb, true, true});
  obs.object_grid = BinInteriorGrid(scene.bin, config_.rows, config_.cols);
  obs.bin_grid = BinOuterGrid(scene.bin, config_.bin_margin_m, config_.rows, config_.cols);

  const cv::Mat depth = DepthImage(obs.frame);
  const cv::Mat ids = BodyIdImage(obs.frame);
  // masks from the body ids: wall pixels, and (for objects) everything but walls and robot
  cv::Mat wall_mask = cv::Mat::zeros(ids.size(), CV_8U);
  cv::Mat object_mask;
  for (std::uint32_t id : obs.bodies.wall_ids) wall_mask |= (ids == static_cast<int>(id));
  if (config_.objects_ignore_walls) {
    cv::Mat ignore = wall_mask.clone();
    for (std::uint32_t id : obs.bodies.robot_ids) ignore |= (ids == static_cast<int>(id));
    object_mask = ignore == 0;
  }
  obs.objects = BinaryTopView(depth, config_.camera, obs.object_grid, config_.top_view, object_mask);
  obs.bin = BinaryTopView(depth, config_.camera, obs.bin_grid, config_.top_view, wall_mask);
  return obs;
}

render::Frame Observer::View(const scene::Scene& scene, const robot::KinematicTree* robot,
                             const Eigen::VectorXd& robot_q) {
  render::SceneDrawOptions options;
  options.robot = robot;
  options.robot_q = robot_q;
  options.floor_half_extent_m = 1.5;
  const render::SceneDrawList list = render::BuildSceneDrawList(*renderer_, scene, options);
  return render::RenderFrame(*renderer_, &target_, list.items, config_.view_camera, Eigen::Vector3f(0.92f, 0.94f, 0.97f),
                             {}, render::FrameParts{true, false, false});
}

}  // namespace pushtamp::perception
