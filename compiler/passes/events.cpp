#include "compiler/passes/events.hpp"

#include "compiler/ir/print.hpp"
#include "compiler/passes/time_rate.hpp"

#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace dyson::compiler::passes {

namespace {

using ir::Expr;
using ir::ExprKind;
using ir::Op;
using ir::RefKind;

bool is_threshold(Op op) {
  return op == Op::less || op == Op::less_equal || op == Op::greater || op == Op::greater_equal;
}

class EventFinder {
 public:
  explicit EventFinder(ir::Network& network) : network_(network) {}

  void run() {
    mark_varying_signals();
    for (int i : network_.evaluation_order) {
      const auto& signal = network_.signals[static_cast<std::size_t>(i)];
      if (signal.type == ir::Type::boolean) crossings_in_signal(i);
    }
    for (const auto& d : network_.discrete_states) {
      crossings_in(d.next, d.name + ".next");
      crossings_in(d.when, d.name + ".when");
    }
    for (const auto& f : network_.foxes) {
      for (const auto& in : f.inputs) crossings_in(in.value, f.name);
      crossings_in(f.error, f.name);
      crossings_in(f.gate, f.name);
      crossings_in(f.hold, f.name);
    }
    for (const auto& s : network_.states) {
      crossings_in(s.reset, s.name + ".reset");
      crossings_in(s.reset_to, s.name + ".to");
    }
    mark_discrete_states_the_solver_reads();
    mark_time_events();
  }

 private:
  // A signal varies between step boundaries when it reads time, a state, the plant, or such a
  // signal; the evaluation order has every signal after those it reads.
  void mark_varying_signals() {
    varying_.assign(network_.signals.size(), false);
    for (int i : network_.evaluation_order) {
      const auto& definition = network_.signals[static_cast<std::size_t>(i)].definition;
      varying_[static_cast<std::size_t>(i)] = definition && varies(*definition);
    }
  }

  bool varies(const Expr& e) const {
    bool result = false;
    ir::for_each_ref(e, [&](const ir::Ref& r) {
      result = result || r.kind == RefKind::time || r.kind == RefKind::state ||
               r.kind == RefKind::sensor ||
               (r.kind == RefKind::signal && varying_[static_cast<std::size_t>(r.index)]);
    });
    return result;
  }

  static bool is_number(const Expr& e) { return e.type != ir::Type::boolean; }

  void crossings_in_signal(int index) {
    const auto& signal = network_.signals[static_cast<std::size_t>(index)];
    if (signal.sample_clock || !visited_signals_.insert(index).second) return;
    crossings_in(signal.definition, signal.name);
  }

  // The comparisons in `root` and in the signals it reads, recursively (with worklists).
  void crossings_in(const ir::ExprPtr& root, const std::string& owner) {
    if (!root) return;
    std::vector<std::pair<const ir::ExprPtr*, std::string>> pending{{&root, owner}};
    while (!pending.empty()) {
      auto [top, where] = std::move(pending.back());
      pending.pop_back();
      std::vector<const ir::ExprPtr*> stack{top};
      while (!stack.empty()) {
        const ir::ExprPtr& e = *stack.back();
        stack.pop_back();
        if (!visited_nodes_.insert(e.get()).second) continue;
        if (e->kind == ExprKind::ref && e->ref.kind == RefKind::signal) {
          const auto& signal = network_.signals[static_cast<std::size_t>(e->ref.index)];
          if (!signal.sample_clock && signal.definition &&
              visited_signals_.insert(e->ref.index).second) {
            pending.emplace_back(&signal.definition, signal.name);
          }
        }
        if (e->kind == ExprKind::binary && is_threshold(e->op) && is_number(*e->operands[0]) &&
            is_number(*e->operands[1]) && (varies(*e->operands[0]) || varies(*e->operands[1]))) {
          // Flat names are unique, so equal text is the same comparison.
          const auto [found, added] =
              by_text_.emplace(ir::to_dnd(*e, network_), network_.crossings.size());
          if (added) {
            network_.crossings.push_back({e, {}, where, nullptr});
          } else {
            network_.crossings[found->second].copies.push_back(e);
          }
        }
        for (auto o = e->operands.rbegin(); o != e->operands.rend(); ++o) stack.push_back(&*o);
      }
    }
  }

  void mark_discrete_states_the_solver_reads() {
    std::vector<const Expr*> stack;
    for (const auto& s : network_.states) stack.push_back(s.derivative.get());
    for (const auto& a : network_.actuators) stack.push_back(a.value.get());
    for (const auto& c : network_.crossings) stack.push_back(c.comparison.get());
    std::vector<bool> read(network_.discrete_states.size(), false);
    std::unordered_set<const Expr*> seen;
    std::vector<bool> seen_signal(network_.signals.size(), false);
    while (!stack.empty()) {
      const Expr* e = stack.back();
      stack.pop_back();
      if (!e || !seen.insert(e).second) continue;
      if (e->kind == ExprKind::ref && e->ref.kind == RefKind::discrete) {
        read[static_cast<std::size_t>(e->ref.index)] = true;
      }
      if (e->kind == ExprKind::ref && e->ref.kind == RefKind::signal &&
          !seen_signal[static_cast<std::size_t>(e->ref.index)]) {
        seen_signal[static_cast<std::size_t>(e->ref.index)] = true;
        stack.push_back(network_.signals[static_cast<std::size_t>(e->ref.index)].definition.get());
      }
      for (const auto& o : e->operands) stack.push_back(o.get());
    }
    for (std::size_t i = 0; i < read.size(); ++i)
      network_.discrete_states[i].read_by_solver = read[i];
  }

  void mark_time_events() {
    TimeRates rates(network_);
    // lhs - rhs of each, alive as long as `rates` (which remembers nodes by address).
    std::vector<ir::ExprPtr> differences;
    for (auto& c : network_.crossings) {
      const ir::Expr& e = *c.comparison;
      differences.push_back(ir::binary(Op::subtract, e.operands[0], e.operands[1], e.location));
      ir::ExprPtr rate = rates.of(differences.back());
      if (rate && !is_constant(rate, 0.0)) c.time_rate = std::move(rate);
    }
  }

  ir::Network& network_;
  std::vector<bool> varying_;
  std::unordered_set<int> visited_signals_;
  std::unordered_set<const Expr*> visited_nodes_;
  std::unordered_map<std::string, std::size_t> by_text_;  // a comparison's DND -> its crossing
};

}  // namespace

void find_events(ir::Network& network) {
  EventFinder(network).run();
}

}  // namespace dyson::compiler::passes
