#include "compiler/ir/module.hpp"

namespace dyson::compiler::ir {

std::span<const char* const> initial_settings(JointKind kind) {
  static constexpr const char* kOneDof[] = {"q0", "v0"};
  static constexpr const char* kFloating[] = {"x0",   "y0",  "z0",  "roll0", "pitch0",
                                              "yaw0", "vx0", "vy0", "vz0"};
  switch (kind) {
    case JointKind::revolute:
    case JointKind::prismatic: return kOneDof;
    case JointKind::floating: return kFloating;
    case JointKind::spherical: break;
  }
  return {};
}

int Module::find_signal(std::string_view n) const {
  return signal_index_.find(signals, n,
                            [](const Signal& s) -> const std::string& { return s.name; });
}

int Module::find_parameter(std::string_view n) const {
  return parameter_index_.find(parameters, n,
                               [](const Parameter& p) -> const std::string& { return p.name; });
}

const VectorSignal* Module::find_vector(std::string_view n) const {
  const int i = vector_index_.find(
      vectors, n, [](const VectorSignal& v) -> const std::string& { return v.name; });
  return i < 0 ? nullptr : &vectors[static_cast<std::size_t>(i)];
}

const VectorSignal* Module::vector_of(int signal) const {
  for (const auto& v : vectors) {
    if (signal >= v.first && signal < v.first + v.size) return &v;
  }
  return nullptr;
}

std::vector<int> Module::inputs() const {
  std::vector<int> result;
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (signals[i].kind == SignalKind::input) result.push_back(static_cast<int>(i));
  }
  return result;
}

const Module* Program::find(std::string_view name) const {
  const int i = module_index_.find(
      modules, name,
      [](const std::unique_ptr<Module>& m) -> const std::string& { return m->name; });
  return i < 0 ? nullptr : modules[static_cast<std::size_t>(i)].get();
}

const Constant* Program::find_constant(std::string_view name) const {
  const int i = constant_index_.find(
      constants, name, [](const Constant& c) -> const std::string& { return c.name; });
  return i < 0 ? nullptr : &constants[static_cast<std::size_t>(i)];
}

}  // namespace dyson::compiler::ir
