// the exported policy as a real torchscript module (docs/rl.md, "exported policies"): the
// network's parameters under their c++ names (trunk.0.weight, pi.3.bias, ...), the architecture
// json, and a forward(obs) written in torchscript from the network's own layers, returning each
// head's logits and the value. libtorch 1.13's c++ api has no tracer, so the method is compiled
// from source with torch::jit::Module::define
#include "engine/rl/torch/script_export.h"

#include <sstream>

#include "engine/common/error.h"
#include "engine/rl/policy.h"

namespace pushtamp::rl::internal {

namespace {

// a fresh class per module: the path with dots turned into underscores
c10::QualifiedName ClassName(const std::string& path) {
  std::string atom = "PushtampPolicy";
  for (char c : path) atom += c == '.' ? '_' : c;
  return c10::QualifiedName("__torch__.pushtamp." + atom);
}

// the parameters of `m` and, recursively, of its children that hold any, under the same names
torch::jit::Module Mirror(const torch::nn::Module& m, const std::string& path,
                          const std::shared_ptr<torch::jit::CompilationUnit>& cu) {
  torch::jit::Module out(ClassName(path), cu);
  for (const auto& p : m.named_parameters(/*recurse=*/false)) {
    out.register_parameter(p.key(), p.value().detach().clone(), /*is_buffer=*/false);
  }
  for (const auto& child : m.named_children()) {
    if (child.value()->parameters(/*recurse=*/true).empty()) continue;
    out.register_module(child.key(), Mirror(*child.value(), path + "." + child.key(), cu));
  }
  return out;
}

// `getattr(self.trunk, "3")`: torchscript's spelling of a child named by a number
std::string Child(const std::string& parent, const std::string& name) {
  return "getattr(" + parent + ", \"" + name + "\")";
}

// one line of forward per layer of a sequential trunk, reading x and writing x
void EmitTrunk(std::ostringstream& src, const torch::nn::Sequential& trunk, const std::string& self_trunk) {
  size_t index = 0;
  for (const auto& layer : trunk->children()) {
    const std::string name = std::to_string(index++);
    const std::string mod = Child(self_trunk, name);
    if (const auto* conv = layer->as<torch::nn::Conv2d>()) {
      const auto& o = conv->options;
      src << "    x = torch.conv2d(x, " << mod << ".weight, " << mod << ".bias, [" << o.stride()->at(0) << ", "
          << o.stride()->at(1) << "])\n";
      const auto* padding = c10::get_if<torch::ExpandingArray<2>>(&o.padding());
      if (!padding || (*padding)->at(0) != 0 || (*padding)->at(1) != 0) {
        throw Error("policy export: a padded convolution is not one of the policy's layers");
      }
    } else if (layer->as<torch::nn::Linear>()) {
      src << "    x = torch.linear(x, " << mod << ".weight, " << mod << ".bias)\n";
    } else if (layer->as<torch::nn::ReLU>()) {
      src << "    x = torch.relu(x)\n";
    } else if (layer->as<torch::nn::Tanh>()) {
      src << "    x = torch.tanh(x)\n";
    } else if (layer->as<torch::nn::Flatten>()) {
      src << "    x = torch.flatten(x, 1)\n";
    } else {
      throw Error("policy export: layer " + name + " of the trunk (" + layer->name() + ") has no torchscript form");
    }
  }
}

}  // namespace

std::string ForwardSource(ActorCriticImpl& net) {
  const ObsSpec& obs = net.obs;
  std::ostringstream src;
  const int heads = net.actions.dims();
  src << "def forward(self, obs: Tensor) -> Tuple[";
  for (int d = 0; d <= heads; ++d) src << (d ? ", " : "") << "Tensor";
  src << "]:\n";
  // [batch, *obs_shape] or [batch, obs size] in, as the c++ network reshapes its flat input
  src << "    x0 = obs.reshape([obs.size(0)";
  for (int64_t s : obs.shape) src << ", " << s;
  src << "])\n";
  src << "    x = x0\n";
  EmitTrunk(src, net.trunk, "self.trunk");
  src << "    features = x\n";
  std::vector<std::string> outputs;
  for (int d = 0; d < heads; ++d) {
    const std::string head = Child("self.pi", std::to_string(d));
    src << "    logits_" << d << " = torch.linear(features, " << head << ".weight, " << head << ".bias)\n";
  }
  if (!net.shared) {
    src << "    x = x0\n";
    EmitTrunk(src, net.critic_trunk, "self.critic_trunk");
    src << "    critic = x\n";
  } else {
    src << "    critic = features\n";
  }
  src << "    value = torch.linear(critic, self.v.weight, self.v.bias).squeeze(1)\n";
  src << "    return (";
  for (int d = 0; d < heads; ++d) src << "logits_" << d << ", ";
  src << "value)\n";
  return src.str();
}

torch::jit::Module ScriptPolicy(ActorCriticImpl& net, const std::string& architecture) {
  auto cu = std::make_shared<torch::jit::CompilationUnit>();
  torch::jit::Module m = Mirror(net, "", cu);
  m.register_attribute("format", c10::StringType::get(), std::string(kScriptedPolicyFormat));
  m.register_attribute("architecture", c10::StringType::get(), architecture);
  m.define(ForwardSource(net));
  m.eval();
  return m;
}

PolicyOutputs TorchBackendImpl::RunExportedForward(const std::filesystem::path& path, const float* obs, int n,
                                                   int64_t obs_size) const {
  torch::jit::Module m;
  try {
    m = torch::jit::load(path.string());
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw FileError(path.string(), "not a torchscript archive: " + what.substr(0, what.find('\n')));
  }
  if (!m.find_method("forward")) {
    throw FileError(path.string(), "has no forward method: an export of the parameters alone (before the scripted "
                                   "format); pushtamp export-policy rewrites it");
  }
  torch::NoGradGuard no_grad;
  const torch::Tensor x =
      torch::from_blob(const_cast<float*>(obs), {n, obs_size}, torch::kFloat32).clone();
  c10::IValue result;
  try {
    result = m.forward({x});
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw FileError(path.string(), "its forward failed on [" + std::to_string(n) + ", " + std::to_string(obs_size) +
                                       "] observations: " + what.substr(0, what.find('\n')));
  }
  if (!result.isTuple() || result.toTupleRef().elements().size() < 2) {
    throw FileError(path.string(), "its forward does not return (logits..., value)");
  }
  const auto& parts = result.toTupleRef().elements();
  PolicyOutputs out;
  std::vector<torch::Tensor> heads;
  for (size_t d = 0; d + 1 < parts.size(); ++d) {
    heads.push_back(parts[d].toTensor());
    out.nvec.push_back(static_cast<int>(heads.back().size(1)));
  }
  const torch::Tensor logits = torch::cat(heads, 1).contiguous();
  const torch::Tensor value = parts.back().toTensor().contiguous();
  out.logits.assign(logits.data_ptr<float>(), logits.data_ptr<float>() + logits.numel());
  out.values.assign(value.data_ptr<float>(), value.data_ptr<float>() + value.numel());
  return out;
}

}  // namespace pushtamp::rl::internal
