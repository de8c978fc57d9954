// the world a push runs in: the default robot, solver and push oracle (hybrid::HybridWorld); its
// observation (the binary object image as numpy), renders, one push with its validity flags and
// images, and the push's reward as the solver's verdict
#include "engine/hybrid/hybrid_world.h"
#include "engine/pusher/push_oracle.h"
#include "python/src/bindings.h"

namespace pushtamp::python {

namespace {

using pusher::PushOracle;

// everything a python World holds; the oracle references the solver, so they live together
struct World {
  hybrid::HybridWorld world;
  std::string observe;
  PushOracle& oracle() { return *world.oracle; }
};

pusher::RewardConfig Reward(double tau_work, double tau_s) {
  pusher::RewardConfig r;
  if (tau_work > 0) r.tau_work = tau_work;
  if (tau_s > 0) r.tau_s = tau_s;
  return r;
}

py::dict PushResultDict(const push::PushResult& r) {
  py::dict d;
  d["action"] = ActionTuple(r.action);
  d["valid"] = r.valid();
  d["valid_i"] = r.valid_i;
  d["valid_e"] = r.valid_e;
  d["valid_c"] = r.valid_c;
  d["reason_i"] = r.reason_i;
  d["reason_e"] = r.reason_e;
  d["reason_c"] = r.reason_c;
  d["objects_l2"] = r.objects_l2;
  d["bin_l2"] = r.bin_l2;
  d["epsilon"] = r.epsilon;
  d["scene_reset"] = r.scene_reset;
  d["force_limited"] = r.force_limited;
  d["transit_wall_capped"] = r.transit_wall_capped;
  d["simulated_s"] = r.simulated_s;
  return d;
}

void BindPushResult(py::module_& m) {
  py::class_<push::PushResult>(m, "PushResult",
                               "one push executed in bullet and judged by Valid_i (a motion plan), Valid_e (the "
                               "objects moved) and Valid_c (the walls did not); images are (1, rows, cols) uint8 "
                               "0 / 1 copies")
      .def_property_readonly("action", [](const push::PushResult& r) { return ActionTuple(r.action); })
      .def_property_readonly("valid", &push::PushResult::valid)
      .def_readonly("valid_i", &push::PushResult::valid_i)
      .def_readonly("valid_e", &push::PushResult::valid_e)
      .def_readonly("valid_c", &push::PushResult::valid_c)
      .def_readonly("reason_i", &push::PushResult::reason_i)
      .def_readonly("reason_e", &push::PushResult::reason_e)
      .def_readonly("reason_c", &push::PushResult::reason_c)
      .def_readonly("objects_l2", &push::PushResult::objects_l2)
      .def_readonly("bin_l2", &push::PushResult::bin_l2)
      .def_readonly("epsilon", &push::PushResult::epsilon)
      .def_readonly("scene_reset", &push::PushResult::scene_reset, "a wall was hit and the scene was put back")
      .def_readonly("force_limited", &push::PushResult::force_limited)
      .def_readonly("transit_wall_capped", &push::PushResult::transit_wall_capped)
      .def_readonly("simulated_s", &push::PushResult::simulated_s)
      .def_property_readonly("p_start_m", [](const push::PushResult& r) { return Vector3(r.p_start_W); })
      .def_property_readonly("p_end_m", [](const push::PushResult& r) { return Vector3(r.p_end_W); })
      .def_property_readonly("objects_before", [](const push::PushResult& r) { return BinaryImage(r.objects_before); })
      .def_property_readonly("objects_after", [](const push::PushResult& r) { return BinaryImage(r.objects_after); })
      .def_property_readonly("bin_before", [](const push::PushResult& r) { return BinaryImage(r.bin_before); })
      .def_property_readonly("bin_after", [](const push::PushResult& r) { return BinaryImage(r.bin_after); })
      .def_readonly("scene_after", &push::PushResult::scene_after, "the scene the next push starts from")
      .def_property_readonly(
          "timing_s",
          [](const push::PushResult& r) {
            py::dict d;
            d["plan"] = r.plan_s;
            d["simulate"] = r.simulate_s;
            d["observe"] = r.observe_s;
            return d;
          },
          "wall-clock seconds of each phase")
      .def("to_dict", &PushResultDict, "the flags, reasons and distances (no images)")
      .def("__repr__", [](const push::PushResult& r) {
        return std::string("PushResult(valid=") + (r.valid() ? "True" : "False") + ", valid_i=" +
               (r.valid_i ? "True" : "False") + ", valid_e=" + (r.valid_e ? "True" : "False") +
               ", valid_c=" + (r.valid_c ? "True" : "False") + ")";
      });

  py::class_<pusher::PushOutcome>(m, "PushOutcome", "a push and its reward: -2 invalid, +10 made solvable, else 0")
      .def_readonly("push", &pusher::PushOutcome::push)
      .def_readonly("solver_called", &pusher::PushOutcome::solver_called, "only after a valid push")
      .def_readonly("solve", &pusher::PushOutcome::solve)
      .def_readonly("solvable", &pusher::PushOutcome::solvable)
      .def_readonly("reward", &pusher::PushOutcome::reward);
}

void BindWorld(py::module_& m) {
  py::class_<World>(m, "World",
                    "the default robot, tamp solver and push oracle (assets/config), with its own headless gl "
                    "context. not for two threads at once")
      .def(py::init([](const std::string& observe, double tau_work, double tau_s) {
             auto w = std::make_unique<World>();
             w->world = hybrid::HybridWorld::Observing(observe, Reward(tau_work, tau_s));
             w->observe = observe;
             return w;
           }),
           py::arg("observe") = "truth", py::arg("tau_work") = 0.0, py::arg("tau_s") = 0.0,
           "observe: truth, or depth (the solver's clearances grown for planning on depth estimates); tau_work / "
           "tau_s: the push reward's solver budget (0: the defaults, 100000 units and 20 s)")
      .def(
          "observe",
          [](World& w, const scene::Scene& s) {
            cv::Mat objects;
            {
              py::gil_scoped_release release;
              objects = w.oracle().Observe(s).objects;
            }
            return BinaryImage(objects);
          },
          py::arg("scene"),
          "the pusher's observation: the binary object image over the bin, (1, 100, 100) uint8 0 / 1 (a copy)")
      .def(
          "observe_bin",
          [](World& w, const scene::Scene& s) {
            cv::Mat bin;
            {
              py::gil_scoped_release release;
              bin = w.oracle().Observe(s).bin;
            }
            return BinaryImage(bin, false);
          },
          py::arg("scene"), "the binary image of the wall tops over the bin's outer rectangle, (rows, cols) uint8")
      .def(
          "view",
          [](World& w, const scene::Scene& s) {
            cv::Mat rgb;
            {
              py::gil_scoped_release release;
              rgb = w.oracle().View(s);
            }
            return RgbImage(rgb);
          },
          py::arg("scene"), "the perspective overview of bin and plate, (rows, cols, 3) uint8 rgb")
      .def(
          "camera",
          [](World& w, const scene::Scene& s) {
            render::Frame f;
            {
              py::gil_scoped_release release;
              f = w.oracle().CameraFrame(s);
            }
            py::dict d;
            d["rgb"] = RgbBytes(f.rgb.data(), f.height_px, f.width_px);
            py::array_t<float> depth(std::vector<py::ssize_t>{f.height_px, f.width_px});
            std::copy(f.depth_m.begin(), f.depth_m.end(), depth.mutable_data());
            d["depth_m"] = depth;
            return d;
          },
          py::arg("scene"), "the depth camera's render: rgb (rows, cols, 3) uint8 and depth_m (rows, cols) float32")
      .def(
          "home",
          [](const World& w, const scene::Scene& s) {
            const Eigen::VectorXd q = w.world.oracle->Home(s);
            return Vector(q.data(), static_cast<size_t>(q.size()));
          },
          py::arg("scene"), "the robot's full configuration every push starts and ends at [rad, m]")
      .def(
          "execute_push",
          [](World& w, const scene::Scene& s, const py::handle& action) {
            const push::PushAction a = Action(action);
            py::gil_scoped_release release;
            return w.oracle().Execute(s, a);
          },
          py::arg("scene"), py::arg("action"),
          "one push (sx, sy, ex, ey) on the 21 x 31 grid from the robot's home, run in bullet and judged; the "
          "solver is not asked")
      .def(
          "push",
          [](World& w, const scene::Scene& s, const py::handle& action) {
            const push::PushAction a = Action(action);
            py::gil_scoped_release release;
            return w.oracle().Push(s, a);
          },
          py::arg("scene"), py::arg("action"), "execute_push, then the solver's verdict on a valid push: the reward")
      .def(
          "solve",
          [](const World& w, const scene::Scene& s) {
            py::gil_scoped_release release;
            return w.world.oracle->Solve(s);
          },
          py::arg("scene"), "the solver with the reward's budget (tau_work, capped at tau_s)")
      .def_property_readonly("solver", [](const World& w) -> const tamp::Solver& { return *w.world.solver; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("observe_mode", [](const World& w) { return w.observe; })
      .def_property_readonly("push_grid", [](const World& w) {
        const push::PushGrid& g = w.world.oracle->push_config().grid;
        py::dict d;
        d["origin_xy_m"] = Vector(g.origin_xy_m.data(), 2);
        d["cell_m"] = g.cell_m;
        d["cells_x"] = g.cells_x;
        d["cells_y"] = g.cells_y;
        return d;
      }, "cell (i, j) has its centre at origin_xy_m + (i, j) * cell_m");
}

}  // namespace

pusher::PushOracle& EngineOracle(const py::handle& world) { return world.cast<World&>().oracle(); }

void BindPush(py::module_& m) {
  BindPushResult(m);
  BindWorld(m);
}

}  // namespace pushtamp::python
