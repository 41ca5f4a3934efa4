#include "compiler/jit/network_layout.hpp"

namespace dyson::compiler::jit {

NetworkLayout::NetworkLayout(const ir::Network& network) {
  auto place = [&](ir::Type type) {
    return type == ir::Type::boolean ? Slot{true, num_bools++} : Slot{false, num_reals++};
  };
  for (const auto& p : network.parameters) parameters.push_back(place(p.type));
  for (const auto& s : network.signals) signals.push_back(place(s.type));
  for (const auto& d : network.discrete_states) {
    discrete.push_back(place(d.type));
    next.push_back(num_reals++);
  }
  for (std::size_t i = 0; i < network.states.size(); ++i) {
    if (!network.states[i].reset) continue;
    reset_states.push_back(static_cast<int>(i));
    reset_flag.push_back(num_bools++);
    reset_to.push_back(num_reals++);
  }
  for (const auto& f : network.foxes) {
    fox_inputs.push_back(num_reals);
    num_reals += static_cast<int>(f.inputs.size());
  }
  started = num_bools++;
  changed = num_bools++;
  periodic = num_bools++;
}

}  // namespace dyson::compiler::jit
