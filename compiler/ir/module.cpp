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
  if (indexed_signals_ > signals.size()) {
    signal_index_.clear();
    indexed_signals_ = 0;
  }
  for (; indexed_signals_ < signals.size(); ++indexed_signals_) {
    // The first signal of a name wins, as a search in declaration order would find it.
    signal_index_.emplace(signals[indexed_signals_].name, static_cast<int>(indexed_signals_));
  }
  const auto it = signal_index_.find(std::string(n));
  if (it == signal_index_.end()) return -1;
  if (signals[static_cast<std::size_t>(it->second)].name == n) return it->second;
  // Renamed since it was indexed (nothing does that today): search in declaration order.
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (signals[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

int Module::find_parameter(std::string_view n) const {
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    if (parameters[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

const VectorSignal* Module::find_vector(std::string_view n) const {
  for (const auto& v : vectors) {
    if (v.name == n) return &v;
  }
  return nullptr;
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
  for (const auto& m : modules) {
    if (m->name == name) return m.get();
  }
  return nullptr;
}

const Constant* Program::find_constant(std::string_view name) const {
  for (const auto& c : constants) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

}  // namespace dyson::compiler::ir
