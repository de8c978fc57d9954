// the engine's push env (engine/pusher/push_env.h): the paper's mdp, whose reward is the solver's
// verdict. pushtamp.gym.PushEnv is the gymnasium-style env over it; this is the c++ object
#include "engine/common/error.h"
#include "engine/pusher/push_env.h"
#include "python/src/bindings.h"

namespace pushtamp::python {

namespace {

using pusher::PushEnv;

std::unique_ptr<PushEnv> MakeEnv(const py::dict& config) {
  nlohmann::json params = ToJson(config);
  params["name"] = "push";
  // checked as a training config's env block is, so errors name the field ("<python>: field 'env.max_pushes'")
  const pusher::PushEnvConfig c = pusher::ParsePushEnvConfig(params, "<python>");
  py::gil_scoped_release release;
  return std::make_unique<PushEnv>(pusher::PushEnvShared::Load(c));
}

py::array_t<float> Observe(const PushEnv& env) {
  const rl::ObsSpec spec = env.obs_spec();
  py::array_t<float> out(std::vector<py::ssize_t>(spec.shape.begin(), spec.shape.end()));
  env.observe(out.mutable_data());
  return out;
}

}  // namespace

void BindPushEnv(py::module_& m) {
  py::class_<PushEnv>(m, "CorePushEnv",
                      "the engine's push env: reset draws an unsolvable start (datasets or a generator), step "
                      "pushes and earns -2 (invalid), +10 (made solvable, terminated) or 0; truncated after "
                      "max_pushes. pushtamp.gym.PushEnv wraps it with gymnasium's api")
      .def(py::init(&MakeEnv), py::arg("config"),
           "config: the env block of a pusher training config (docs/pusher.md) as a dict: datasets [paths] or "
           "generator + blocks, max_pushes, tau_work, tau_s, invalid_reward, solved_reward, skip_solvable_starts, "
           "push_config, motion_config, camera_config, tamp_config")
      .def_property_readonly("obs_shape", [](const PushEnv& e) { return e.obs_spec().shape; })
      .def_property_readonly("nvec", [](const PushEnv& e) { return e.action_spec().nvec; })
      .def(
          "seed",
          [](PushEnv& e, unsigned long long seed) {
            py::gil_scoped_release release;
            e.seed(seed);
          },
          py::arg("seed"), "reseeds the env's generator and starts an episode")
      .def(
          "reset",
          [](PushEnv& e) {
            py::gil_scoped_release release;
            e.reset();
          },
          "starts an episode with the generator as it stands")
      .def(
          "reset_to",
          [](PushEnv& e, const scene::Scene& s) {
            py::gil_scoped_release release;
            e.reset_to(s);
          },
          py::arg("scene"), "starts an episode from this scene")
      .def(
          "step",
          [](PushEnv& e, const py::handle& action) {
            const push::PushAction a = Action(action);
            const int cells[4] = {a.sx, a.sy, a.ex, a.ey};
            rl::StepResult r;
            {
              py::gil_scoped_release release;
              r = e.step(cells);
            }
            return py::make_tuple(r.reward, r.terminated, r.truncated, r.success);
          },
          py::arg("action"), "(reward, terminated, truncated, success) of one push (sx, sy, ex, ey)")
      .def("observe", &Observe, "the observation: (1, 100, 100) float32 0 / 1 (a copy)")
      .def_property_readonly("scene", &PushEnv::scene)
      .def_property_readonly("pushes", &PushEnv::pushes)
      .def_property_readonly("skipped_starts", &PushEnv::skipped_starts,
                             "start scenes drawn but skipped because the solver solved them")
      .def_property_readonly("start_source",
                             [](const PushEnv& e) -> py::object {
                               if (!e.start()) return py::none();
                               return py::str(e.start()->source);
                             },
                             "file:line of the dataset scene the episode started from (None otherwise)")
      .def_property_readonly("generated_seed", &PushEnv::generated_seed,
                             "with a generator: the seed of the episode's start scene (-1 otherwise)")
      .def_property_readonly("last_outcome", &PushEnv::last_outcome, "the last push and its reward")
      .def(
          "view",
          [](PushEnv& e) {
            cv::Mat rgb;
            {
              py::gil_scoped_release release;
              rgb = e.oracle().View(e.scene());
            }
            return RgbImage(rgb);
          },
          "the perspective overview of the current scene, (rows, cols, 3) uint8")
      .def("save_state", &PushEnv::save_state, "the whole state (generator, scene, pushes) as text")
      .def(
          "load_state",
          [](PushEnv& e, const std::string& state) {
            py::gil_scoped_release release;
            e.load_state(state);
          },
          py::arg("state"));
}

}  // namespace pushtamp::python
