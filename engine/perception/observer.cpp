#include "engine/perception/observer.h"

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/perception/images.h"

namespace pushtamp::perception {

namespace {

const Eigen::Vector3f kBackground{1.0f, 1.0f, 1.0f};

// the frame's depth as an opencv header over its pixels (no copy)
cv::Mat DepthView(const render::Frame& frame) {
  return cv::Mat(frame.height_px, frame.width_px, CV_32F, const_cast<float*>(frame.depth_m.data()));
}

// pixel masks from the body ids in one pass: wall pixels, and (objects) pixels of anything
// but walls and robot links
struct PixelMasks {
  cv::Mat walls, objects;
};
PixelMasks MasksOf(const render::Frame& frame, const render::SceneDrawList& bodies) {
  enum : std::uint8_t { kOther = 0, kWall = 1, kRobot = 2 };
  std::vector<std::uint8_t> role(bodies.body_names.size(), kOther);
  for (std::uint32_t id : bodies.wall_ids) role.at(id) = kWall;
  for (std::uint32_t id : bodies.robot_ids) role.at(id) = kRobot;
  PixelMasks m;
  m.walls.create(frame.height_px, frame.width_px, CV_8U);
  m.objects.create(frame.height_px, frame.width_px, CV_8U);
  std::uint8_t* walls = m.walls.ptr<std::uint8_t>();
  std::uint8_t* objects = m.objects.ptr<std::uint8_t>();
  for (size_t i = 0; i < frame.body_id.size(); ++i) {
    const std::uint32_t id = frame.body_id[i];
    const std::uint8_t r = id < role.size() ? role[id] : std::uint8_t{kOther};
    walls[i] = r == kWall;
    objects[i] = r == kOther;
  }
  return m;
}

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
  // optional: files from before the grid cameras sample the grids with them too
  if (obs.Has("sampling")) {
    const std::string sampling = obs.String("sampling");
    if (sampling == "grid_cameras") {
      config.sampling = Sampling::kGridCameras;
    } else if (sampling == "depth_camera") {
      config.sampling = Sampling::kDepthCamera;
    } else {
      throw FieldError(source, obs.Child("sampling"), "expected \"grid_cameras\" or \"depth_camera\"");
    }
  }
  if (obs.Has("grid_camera")) {
    JsonReader grid = obs.Object("grid_camera");
    config.grid_camera.eye_z_m = grid.Number("eye_z_m");
    config.grid_camera.near_m = grid.Positive("near_m");
    config.grid_camera.far_m = grid.Positive("far_m");
    if (config.grid_camera.far_m <= config.grid_camera.near_m) {
      throw FieldError(source, grid.Child("far_m"), "must exceed near_m");
    }
    if (config.grid_camera.eye_z_m - config.grid_camera.near_m <= config.top_view.floor_z_m + config.top_view.max_height_m) {
      throw FieldError(source, grid.Child("eye_z_m"), "the near plane must lie above floor_z_m + max_height_m");
    }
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
  obs.object_grid = BinInteriorGrid(scene.bin, config_.rows, config_.cols);
  obs.bin_grid = BinOuterGrid(scene.bin, config_.bin_margin_m, config_.rows, config_.cols);
  const render::FrameParts parts{config_.read_rgb, true, true};
  auto render = [&](const render::Camera& camera, const render::FrameParts& what) {
    return render::RenderFrame(*renderer_, &target_, obs.bodies.items, camera, kBackground, {}, what);
  };
  // objects: over the bin interior, walls and robot ignored (unless configured otherwise);
  // bin: over the outer rectangle, wall pixels only (the wall tops)
  auto objects_of = [&](const render::Frame& frame, const render::Camera& camera, const PixelMasks& masks) {
    return BinaryTopView(DepthView(frame), camera, obs.object_grid, config_.top_view,
                         config_.objects_ignore_walls ? masks.objects : cv::Mat());
  };
  auto bin_of = [&](const render::Frame& frame, const render::Camera& camera, const PixelMasks& masks) {
    return BinaryTopView(DepthView(frame), camera, obs.bin_grid, config_.top_view, masks.walls);
  };
  if (config_.sampling == Sampling::kDepthCamera) {
    obs.object_camera = obs.bin_camera = config_.camera;
    obs.frame = render(config_.camera, parts);
    const PixelMasks masks = MasksOf(obs.frame, obs.bodies);
    obs.objects = objects_of(obs.frame, config_.camera, masks);
    obs.bin = bin_of(obs.frame, config_.camera, masks);
    return obs;
  }
  const GridCameraOptions& g = config_.grid_camera;
  obs.object_camera = TopDownGridCamera(obs.object_grid, g.eye_z_m, g.near_m, g.far_m);
  obs.bin_camera = TopDownGridCamera(obs.bin_grid, g.eye_z_m, g.near_m, g.far_m);
  obs.frame = render(obs.object_camera, parts);
  obs.objects = objects_of(obs.frame, obs.object_camera, MasksOf(obs.frame, obs.bodies));
  const render::Frame bin_frame = render(obs.bin_camera, render::FrameParts{false, true, true});
  obs.bin = bin_of(bin_frame, obs.bin_camera, MasksOf(bin_frame, obs.bodies));
  return obs;
}

render::Frame Observer::CameraFrame(const scene::Scene& scene, const robot::KinematicTree* robot,
                                    const Eigen::VectorXd& robot_q) {
  render::SceneDrawOptions options;
  options.plate = false;
  options.robot = robot;
  options.robot_q = robot_q;
  const render::SceneDrawList list = render::BuildSceneDrawList(*renderer_, scene, options);
  return render::RenderFrame(*renderer_, &view_target_, list.items, config_.camera, kBackground, {},
                             render::FrameParts{true, true, true});
}

render::Frame Observer::View(const scene::Scene& scene, const robot::KinematicTree* robot,
                             const Eigen::VectorXd& robot_q) {
  render::SceneDrawOptions options;
  options.robot = robot;
  options.robot_q = robot_q;
  options.floor_half_extent_m = 1.5;
  const render::SceneDrawList list = render::BuildSceneDrawList(*renderer_, scene, options);
  return render::RenderFrame(*renderer_, &view_target_, list.items, config_.view_camera, Eigen::Vector3f(0.92f, 0.94f, 0.97f),
                             {}, render::FrameParts{true, false, false});
}

}  // namespace pushtamp::perception
