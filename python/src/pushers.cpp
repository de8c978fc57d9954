// the pushers (learned from a policy file, heuristic, random) behind one python class
#include <random>

#include "engine/pusher/learned_pusher.h"
#include "engine/pusher/pusher.h"
#include "python/src/bindings.h"

namespace pushtamp::python {

namespace {

// a pusher and the generator its choices draw from (the sampling learned pusher, the random one)
struct PusherHandle {
  std::unique_ptr<pusher::Pusher> pusher;
  std::mt19937_64 rng;
  std::string policy;
};

}  // namespace

// the engine's pusher behind a python Pusher (the hybrid planner takes it)
pusher::Pusher* EnginePusher(const py::handle& handle) {
  if (handle.is_none()) return nullptr;
  return handle.cast<PusherHandle&>().pusher.get();
}

void BindPushers(py::module_& m) {
  py::class_<pusher::PushProposal>(m, "PushProposal")
      .def_property_readonly("action", [](const pusher::PushProposal& p) { return ActionTuple(p.action); })
      .def_readonly("probability", &pusher::PushProposal::probability)
      .def_readonly("score", &pusher::PushProposal::score)
      .def_readonly("value", &pusher::PushProposal::value, "the learned policy's value of the observation (nan for the others)")
      .def_readonly("why", &pusher::PushProposal::why)
      .def("__repr__", [](const pusher::PushProposal& p) {
        return "PushProposal((" + std::to_string(p.action.sx) + ", " + std::to_string(p.action.sy) + ", " +
               std::to_string(p.action.ex) + ", " + std::to_string(p.action.ey) + "), p=" +
               std::to_string(p.probability) + ")";
      });

  py::class_<PusherHandle>(m, "Pusher", "proposes pushes from the binary object image alone")
      .def(py::init([](const std::string& kind, const std::string& policy, bool sample, unsigned long long seed) {
             pusher::PusherOptions o;
             o.kind = kind;
             o.policy = policy;
             o.sample = sample;
             auto h = std::make_unique<PusherHandle>();
             h->pusher = pusher::MakePusher(o, pusher::PusherGeometry::Default());
             h->rng.seed(seed);
             h->policy = kind == "learned" ? (policy.empty() ? pusher::DefaultPolicyPath() : policy) : "";
             return h;
           }),
           py::arg("kind") = "learned", py::arg("policy") = "", py::arg("sample") = false, py::arg("seed") = 1,
           "kind: learned (policy: an exported policy file, default assets/models/pusher-5cubes.pt; sample: draw "
           "pushes instead of the most likely), heuristic or random; seed: the draws' generator")
      .def_property_readonly("name", [](const PusherHandle& h) { return h.pusher->name(); })
      .def_property_readonly("policy", [](const PusherHandle& h) { return h.policy; },
                             "the learned pusher's policy file ('' for the others)")
      .def(
          "propose",
          [](PusherHandle& h, const py::array& objects, int k) {
            const cv::Mat image = BinaryMat(objects, "Pusher.propose objects");
            py::gil_scoped_release release;
            return h.pusher->Propose(image, k);
          },
          py::arg("objects"), py::arg("k") = 5, "the k best pushes for this object image, best first")
      .def(
          "choose",
          [](PusherHandle& h, const py::array& objects, const std::vector<py::object>& avoid) {
            const cv::Mat image = BinaryMat(objects, "Pusher.choose objects");
            std::vector<push::PushAction> tried;
            for (const py::object& a : avoid) tried.push_back(Action(a));
            push::PushAction chosen;
            {
              py::gil_scoped_release release;
              chosen = h.pusher->Choose(image, h.rng, tried);
            }
            return ActionTuple(chosen);
          },
          py::arg("objects"), py::arg("avoid") = std::vector<py::object>{},
          "the push to make now (sx, sy, ex, ey), none of `avoid`");
}

}  // namespace pushtamp::python
