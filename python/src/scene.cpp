// scenes: boxes, the scene with its blocks' poses, json load / save, the generators
#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/scene_json.h"
#include "engine/sim/dropped_scene.h"
#include "python/src/bindings.h"

namespace pushtamp::python {

namespace {

using scene::Box;
using scene::Scene;

Eigen::Quaterniond Quaternion(const py::handle& q_wxyz, const std::string& what) {
  const std::vector<double> q = Numbers(q_wxyz, 4, what);
  const Eigen::Quaterniond out(q[0], q[1], q[2], q[3]);
  if (!(std::abs(out.norm() - 1.0) < 1e-6)) throw Error(what + ": the quaternion must have unit norm");
  return out;
}

py::array_t<double> Wxyz(const Eigen::Quaterniond& q) {
  const double v[4] = {q.w(), q.x(), q.y(), q.z()};
  return Vector(v, 4);
}

// a block by index (negative from the end) or name; throws pushtamp::Error (IndexError-like) otherwise
Box& BlockOf(Scene& s, const py::handle& key) {
  if (py::isinstance<py::str>(key)) {
    const std::string name = key.cast<std::string>();
    if (Box* b = s.FindBlock(name)) return *b;
    throw py::key_error("no block named '" + name + "'");
  }
  long long i = key.cast<long long>();
  const long long n = static_cast<long long>(s.blocks.size());
  if (i < 0) i += n;
  if (i < 0 || i >= n) throw py::index_error("block index out of range (" + std::to_string(n) + " blocks)");
  return s.blocks[static_cast<size_t>(i)];
}

// the blocks' poses as (n, 7): x, y, z [m], qw, qx, qy, qz (world frame)
py::array_t<double> BlockPoses(const Scene& s) {
  py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(s.blocks.size()), 7});
  double* d = out.mutable_data();
  for (const Box& b : s.blocks) {
    const double row[7] = {b.p_WB.x(), b.p_WB.y(), b.p_WB.z(), b.q_WB.w(), b.q_WB.x(), b.q_WB.y(), b.q_WB.z()};
    std::copy(row, row + 7, d);
    d += 7;
  }
  return out;
}

scene::GeneratorConfig GeneratorConfigOf(const std::string& path) {
  return path.empty() ? scene::DefaultGeneratorConfig() : scene::LoadGeneratorConfig(path);
}

void BindBox(py::module_& m) {
  py::class_<Box>(m, "Box", "a rigid box (wall, block or plate); its pose is the box centre in world")
      .def(py::init<>())
      .def_readwrite("name", &Box::name)
      .def_property(
          "size_m", [](const Box& b) { return Vector3(b.size_m); },
          [](Box& b, const py::handle& v) {
            const std::vector<double> s = Numbers(v, 3, "Box.size_m");
            b.size_m = {s[0], s[1], s[2]};
          })
      .def_readwrite("mass_kg", &Box::mass_kg)
      .def_readwrite("friction", &Box::friction)
      .def_property(
          "p_m", [](const Box& b) { return Vector3(b.p_WB); },
          [](Box& b, const py::handle& v) {
            const std::vector<double> p = Numbers(v, 3, "Box.p_m");
            b.p_WB = {p[0], p[1], p[2]};
          },
          "the centre in world [m]")
      .def_property(
          "q_wxyz", [](const Box& b) { return Wxyz(b.q_WB); },
          [](Box& b, const py::handle& v) { b.q_WB = Quaternion(v, "Box.q_wxyz"); }, "the orientation in world, w x y z")
      .def_property_readonly("X_WB", [](const Box& b) { return Pose4x4(b.X_WB()); }, "the pose as a 4 x 4 matrix")
      .def("__repr__", [](const Box& b) {
        return "Box('" + b.name + "', p_m=(" + std::to_string(b.p_WB.x()) + ", " + std::to_string(b.p_WB.y()) + ", " +
               std::to_string(b.p_WB.z()) + "))";
      });
}

void BindSceneClass(py::module_& m) {
  py::class_<Scene>(m, "Scene",
                    "a bin with four movable walls, cubes, a plate and the robot's start. the lists (blocks, walls) "
                    "are copies: assign them back, or use set_block_pose")
      .def(py::init<>())
      .def_property(
          "blocks", [](const Scene& s) { return s.blocks; }, [](Scene& s, const std::vector<Box>& b) { s.blocks = b; })
      .def_property(
          "walls", [](const Scene& s) { return s.walls; }, [](Scene& s, const std::vector<Box>& w) { s.walls = w; })
      .def_property(
          "plate", [](const Scene& s) { return s.plate; }, [](Scene& s, const Box& p) { s.plate = p; })
      .def_property_readonly("num_blocks", [](const Scene& s) { return s.blocks.size(); })
      .def_property_readonly("block_names",
                             [](const Scene& s) {
                               std::vector<std::string> names;
                               for (const Box& b : s.blocks) names.push_back(b.name);
                               return names;
                             })
      .def("block_poses", &BlockPoses, "the blocks' poses, (n, 7) float64: x, y, z [m], qw, qx, qy, qz (world)")
      .def(
          "set_block_pose",
          [](Scene& s, const py::handle& block, const py::handle& p_m, const py::object& q_wxyz) {
            Box& b = BlockOf(s, block);
            const std::vector<double> p = Numbers(p_m, 3, "set_block_pose p_m");
            b.p_WB = {p[0], p[1], p[2]};
            if (!q_wxyz.is_none()) b.q_WB = Quaternion(q_wxyz, "set_block_pose q_wxyz");
          },
          py::arg("block"), py::arg("p_m"), py::arg("q_wxyz") = py::none(),
          "moves a block (index or name) to p_m, and turns it to q_wxyz when given")
      .def("block", [](Scene& s, const py::handle& key) { return BlockOf(s, key); }, py::arg("block"),
           "a copy of one block, by index or name")
      .def_property_readonly("bin_center_xy_m",
                             [](const Scene& s) { return Vector(s.bin.center_xy_m.data(), 2); })
      .def_property_readonly("bin_inner_size_m",
                             [](const Scene& s) { return Vector(s.bin.inner_size_m.data(), 2); })
      .def_property(
          "robot_q_rad", [](const Scene& s) { return Vector(s.robot.q_rad.data(), 7); },
          [](Scene& s, const py::handle& q) {
            const std::vector<double> v = Numbers(q, 7, "Scene.robot_q_rad");
            std::copy(v.begin(), v.end(), s.robot.q_rad.begin());
          },
          "the robot's start configuration (7 arm joints) [rad]")
      .def_property_readonly("generator", [](const Scene& s) { return s.provenance.generator; })
      .def_property_readonly("seed", [](const Scene& s) { return s.provenance.seed; })
      .def("to_json", [](const Scene& s) { return scene::ToJson(s).dump(1); }, "the scene as json text (schema v1)")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source, bool check_placement) {
            nlohmann::json j;
            try {
              j = nlohmann::json::parse(text);
            } catch (const nlohmann::json::parse_error& e) {
              throw FileError(source, std::string("not json: ") + e.what());
            }
            return scene::FromJson(j, source, check_placement);
          },
          py::arg("text"), py::arg("source") = "<string>", py::arg("check_placement") = true,
          "a scene from json text; errors name `source` and the field")
      .def(
          "validate", [](const Scene& s, const std::string& source, bool check) { scene::Validate(s, source, check); },
          py::arg("source") = "<scene>", py::arg("check_placement") = true,
          "raises pushtamp.Error naming the field when the scene is not one a file could hold")
      .def(
          "save", [](const Scene& s, const std::string& path, bool check) { scene::SaveScene(s, path, check); },
          py::arg("path"), py::arg("check_placement") = true, "writes the scene's json (atomically)")
      .def("copy", [](const Scene& s) { return s; })
      .def("__copy__", [](const Scene& s) { return s; })
      .def("__deepcopy__", [](const Scene& s, const py::dict&) { return s; })
      .def("__eq__", [](const Scene& a, const Scene& b) { return scene::ToJson(a) == scene::ToJson(b); })
      .def("__repr__", [](const Scene& s) {
        return "Scene(" + std::to_string(s.blocks.size()) + " blocks, generator '" + s.provenance.generator +
               "', seed " + std::to_string(s.provenance.seed) + ")";
      });
}

}  // namespace

void BindScene(py::module_& m) {
  BindBox(m);
  BindSceneClass(m);
  m.def(
      "load_scene", [](const std::string& path) { return scene::LoadScene(path); }, py::arg("path"),
      "a scene json file (strict: errors name the file and the field)");
  m.def(
      "save_scene", [](const Scene& s, const std::string& path, bool check) { scene::SaveScene(s, path, check); },
      py::arg("scene"), py::arg("path"), py::arg("check_placement") = true);
  m.def(
      "generate",
      [](const std::string& generator, int blocks, unsigned long long seed, const std::string& config) {
        const scene::GeneratorConfig c = GeneratorConfigOf(config);
        py::gil_scoped_release release;
        return sim::GenerateScene(generator, blocks, seed, c);
      },
      py::arg("generator") = "interlock", py::arg("blocks") = 5, py::arg("seed") = 0, py::arg("config") = "",
      "a scene from a generator: uniform, interlock, cluster, dropped or authors (the last two made in bullet); config: a "
      "scene_defaults.json-like file (default assets/config/scene_defaults.json)");
  m.attr("generators") = py::make_tuple("uniform", "interlock", "cluster", "dropped", "authors");
  m.def(
      "empty_scene", [](const std::string& config) { return scene::EmptyScene(GeneratorConfigOf(config)); },
      py::arg("config") = "", "walls at their nominal poses, the plate and the robot's start, no blocks");
  m.def(
      "asset_path", [](const std::string& relative) { return AssetPath(relative).string(); }, py::arg("relative"),
      "an asset's path (assets/, or $PUSHTAMP_ASSETS); raises pushtamp.Error when it is absent");
}

}  // namespace pushtamp::python
