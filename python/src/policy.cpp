// the c++ policy (engine/rl): loaded from an exported file, its forward (each head's logits and
// the value), its actions and probabilities, the export, and a file's own torchscript forward
// run by libtorch's interpreter (no python torch needed)
#include <random>

#include "engine/common/error.h"
#include "engine/rl/ppo.h"
#include "python/src/bindings.h"

namespace pushtamp::python {

namespace {

// observations [n, *obs_shape] (or one observation *obs_shape) as n rows of floats
std::vector<float> Observations(const rl::Policy& p, const py::array& obs, int* n) {
  const py::array_t<float, py::array::c_style | py::array::forcecast> a(obs);
  const int64_t size = p.obs_spec().size();
  const auto& shape = p.obs_spec().shape;
  const bool one = a.ndim() == static_cast<py::ssize_t>(shape.size());
  if (a.size() == 0 || a.size() % size != 0 || (!one && a.ndim() != static_cast<py::ssize_t>(shape.size()) + 1)) {
    std::string want = "[n";
    for (int64_t s : shape) want += ", " + std::to_string(s);
    throw Error("policy: observations must be " + want + "] floats");
  }
  *n = static_cast<int>(a.size() / size);
  return std::vector<float>(a.data(), a.data() + a.size());
}

// (logits of each head [n, nvec[d]], values [n])
py::tuple Outputs(const rl::PolicyOutputs& out, int n) {
  py::list heads;
  int size = 0;
  for (int k : out.nvec) size += k;
  int offset = 0;
  for (int k : out.nvec) {
    py::array_t<float> h(std::vector<py::ssize_t>{n, k});
    float* d = h.mutable_data();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < k; ++j) d[i * k + j] = out.logits[static_cast<size_t>(i) * size + offset + j];
    }
    heads.append(h);
    offset += k;
  }
  py::array_t<float> values(n);
  std::copy(out.values.begin(), out.values.end(), values.mutable_data());
  return py::make_tuple(py::tuple(heads), values);
}

}  // namespace

void BindPolicy(py::module_& m) {
  py::class_<rl::Policy>(m, "Policy", "the actor-critic network as the engine runs it (libtorch, through its plugin)")
      .def(py::init([](const std::string& path) { return rl::LoadExportedPolicy(path); }), py::arg("path"),
           "rebuilt from an exported policy file (either format); errors name the file")
      .def_property_readonly("architecture", [](const rl::Policy& p) { return FromJson(nlohmann::json::parse(p.describe())); })
      .def_property_readonly("obs_shape", [](const rl::Policy& p) { return p.obs_spec().shape; })
      .def_property_readonly("nvec", [](const rl::Policy& p) { return p.action_spec().nvec; })
      .def_property_readonly("num_parameters", &rl::Policy::num_parameters)
      .def(
          "forward",
          [](const rl::Policy& p, const py::array& obs) {
            int n = 0;
            const std::vector<float> x = Observations(p, obs, &n);
            rl::PolicyOutputs out;
            {
              py::gil_scoped_release release;
              out = p.forward(x.data(), n);
            }
            return Outputs(out, n);
          },
          py::arg("obs"), "obs [n, *obs_shape] float -> (tuple of each head's logits [n, nvec[d]], values [n])")
      .def(
          "act",
          [](const rl::Policy& p, const py::array& obs, bool greedy, unsigned long long seed) {
            int n = 0;
            const std::vector<float> x = Observations(p, obs, &n);
            const int dims = p.action_spec().dims();
            py::array_t<int> actions(std::vector<py::ssize_t>{n, dims});
            std::vector<int> a(static_cast<size_t>(n * dims));
            std::vector<float> logp(static_cast<size_t>(n)), v(static_cast<size_t>(n));
            {
              py::gil_scoped_release release;
              std::mt19937_64 rng(seed);
              p.act(x.data(), nullptr, n, rng, greedy, a.data(), logp.data(), v.data());
            }
            std::copy(a.begin(), a.end(), actions.mutable_data());
            return py::make_tuple(actions, py::array_t<float>(n, logp.data()), py::array_t<float>(n, v.data()));
          },
          py::arg("obs"), py::arg("greedy") = true, py::arg("seed") = 0,
          "(actions [n, dims], their log-probabilities [n], values [n]); greedy: each head's most likely choice")
      .def(
          "export", [](const rl::Policy& p, const std::string& path) { rl::ExportPolicyWeights(p, path); },
          py::arg("path"), "writes the torchscript module (forward(obs) -> (logits..., value)), atomically");

  m.def(
      "run_exported_forward",
      [](const std::string& path, const py::array& obs) {
        const py::array_t<float, py::array::c_style | py::array::forcecast> a(obs);
        if (a.ndim() < 2 || a.shape(0) < 1) throw Error("run_exported_forward: observations must be [n, ...] floats");
        const int n = static_cast<int>(a.shape(0));
        rl::PolicyOutputs out;
        {
          py::gil_scoped_release release;
          out = rl::RunExportedForward(path, a.data(), n, a.size() / n);
        }
        return Outputs(out, n);
      },
      py::arg("path"), py::arg("obs"),
      "an exported file's own torchscript forward run by libtorch in c++ (as torch.jit.load(path)(obs) in python)");
  m.def(
      "load_exported_weights",
      [](const std::string& path) {
        std::string architecture;
        const std::vector<rl::NamedTensor> tensors = rl::LoadExportedWeights(path, &architecture);
        py::dict weights;
        for (const rl::NamedTensor& t : tensors) {
          std::vector<py::ssize_t> shape(t.shape.begin(), t.shape.end());
          py::array_t<float> a(shape);
          std::copy(t.values.begin(), t.values.end(), a.mutable_data());
          weights[py::str(t.name)] = a;
        }
        return py::make_tuple(weights, architecture.empty() ? py::object(py::none())
                                                            : FromJson(nlohmann::json::parse(architecture)));
      },
      py::arg("path"), "(every parameter by name as float32 arrays, the architecture dict)");
  m.def("set_torch_threads", &rl::SetTorchThreads, py::arg("n"), "libtorch's intra-op threads for this process");
}

}  // namespace pushtamp::python
