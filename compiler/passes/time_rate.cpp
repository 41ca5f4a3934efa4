#include "compiler/passes/time_rate.hpp"

#include <algorithm>

#include "runtime/dnd_math.hpp"

namespace dyson::compiler::passes {

namespace {

using ir::Expr;
using ir::ExprKind;
using ir::ExprPtr;
using ir::Op;
using ir::RefKind;

ExprPtr real(double value, const Expr& at) {
  return ir::constant(value, ir::Type::real, at.location);
}

bool is_number(const ExprPtr& e) {
  return e && e->kind == ExprKind::constant;
}

}  // namespace

bool is_constant(const ExprPtr& e, double value) {
  return is_number(e) && e->value == value;
}

TimeRates::TimeRates(const ir::Network& network) : signal_rates_(network.signals.size()) {
  for (auto& r : signal_rates_) r.rate = ir::constant(0.0, ir::Type::real, {});
  for (int i : network.evaluation_order) {
    const auto& definition = network.signals[static_cast<std::size_t>(i)].definition;
    if (!definition) continue;
    of(definition);
    signal_rates_[static_cast<std::size_t>(i)] = memo_.at(definition.get()).rate;
  }
}

ExprPtr TimeRates::of(const ExprPtr& root) {
  // Post-order over the DAG: a node is combined once all its operands have rates.
  std::vector<std::pair<const Expr*, bool>> stack{{root.get(), false}};
  while (!stack.empty()) {
    auto [e, expanded] = stack.back();
    stack.pop_back();
    if (memo_.count(e) != 0) continue;
    if (!expanded && !e->operands.empty()) {
      stack.emplace_back(e, true);
      for (const auto& o : e->operands) stack.emplace_back(o.get(), false);
      continue;
    }
    std::size_t value_size = 1;
    for (const auto& o : e->operands) {
      value_size = std::min(value_size + memo_.at(o.get()).value_size, kMaxRateSize + 1);
    }
    memo_.emplace(e, Entry{combine(*e), value_size});
  }
  const Rate& r = memo_.at(root.get()).rate;
  return r.size <= kMaxRateSize ? r.rate : nullptr;
}

TimeRates::Rate TimeRates::combine(const Expr& e) {
  const auto operand = [&](std::size_t k) -> const Rate& {
    return memo_.at(e.operands[k].get()).rate;
  };
  const auto value_size = [&](std::size_t k) { return memo_.at(e.operands[k].get()).value_size; };
  const auto value = [&](std::size_t k) { return e.operands[k]; };
  const auto still = [&](std::size_t k) { return is_constant(operand(k).rate, 0.0); };
  // A rate of `node` whose tree is 1 + the operands' (saturating, so hostile sharing cannot
  // overflow the count).
  const auto made = [&](ExprPtr node, std::initializer_list<std::size_t> sizes) {
    std::size_t size = 1;
    for (std::size_t s : sizes) size = std::min(size + s, kMaxRateSize + 1);
    return Rate{std::move(node), size};
  };
  const Rate none{nullptr, 1};
  bool all_still = true;
  for (std::size_t k = 0; k < e.operands.size(); ++k) all_still = all_still && still(k);
  if (all_still && e.kind != ExprKind::ref) return {real(0.0, e), 1};
  for (std::size_t k = 0; k < e.operands.size(); ++k) {
    if (!operand(k).rate) return none;
  }
  switch (e.kind) {
    case ExprKind::constant: return {real(0.0, e), 1};
    case ExprKind::ref:
      switch (e.ref.kind) {
        case RefKind::time: return {real(1.0, e), 1};
        case RefKind::state:
        case RefKind::sensor:
        case RefKind::instance_output: return none;
        case RefKind::signal: return signal_rates_[static_cast<std::size_t>(e.ref.index)];
        case RefKind::parameter:
        case RefKind::discrete:
        case RefKind::started: return {real(0.0, e), 1};
      }
      return none;
    case ExprKind::unary: {
      if (e.op != Op::negate) return none;  // `not` of a varying bool: not affine
      const Rate& a = operand(0);
      if (is_number(a.rate)) return {real(-a.rate->value, e), 1};
      return made(ir::unary(Op::negate, a.rate, e.location), {a.size});
    }
    case ExprKind::binary: {
      const Rate &a = operand(0), &b = operand(1);
      switch (e.op) {
        case Op::add:
        case Op::subtract:
          if (is_number(a.rate) && is_number(b.rate)) {
            return {real(e.op == Op::add ? a.rate->value + b.rate->value
                                         : a.rate->value - b.rate->value,
                         e),
                    1};
          }
          if (still(1)) return a;
          if (still(0) && e.op == Op::add) return b;
          return made(ir::binary(e.op, a.rate, b.rate, e.location), {a.size, b.size});
        case Op::multiply: {
          // A still factor times a moving one; a product of two moving terms is not affine.
          if (!still(0) && !still(1)) return none;
          const std::size_t moving = still(0) ? 1 : 0;
          const Rate& r = operand(moving);
          const ExprPtr& factor = value(1 - moving);
          if (is_number(factor) && is_number(r.rate))
            return {real(factor->value * r.rate->value, e), 1};
          if (is_constant(r.rate, 1.0)) return {factor, value_size(1 - moving)};  // as written
          return made(ir::binary(Op::multiply, factor, r.rate, e.location),
                      {r.size, value_size(1 - moving)});
        }
        case Op::divide:
          if (!still(1)) return none;
          if (is_number(a.rate) && is_number(value(1)) && value(1)->value != 0.0) {
            return {real(a.rate->value / value(1)->value, e), 1};
          }
          return made(ir::binary(Op::divide, a.rate, value(1), e.location),
                      {a.size, value_size(1)});
        default: return none;  // a power, a modulo, a comparison or logic of a moving value
      }
    }
    case ExprKind::select: {
      // With a condition that holds still, the value is one branch all step long.
      if (!still(0)) return none;
      const Rate &a = operand(1), &b = operand(2);
      if (is_number(a.rate) && is_number(b.rate) && a.rate->value == b.rate->value) return a;
      return made(ir::select(value(0), a.rate, b.rate, e.location),
                  {a.size, b.size, value_size(0)});
    }
    case ExprKind::call: {
      // deg and rad are products by a constant, so they scale the rate as `*` does; the other
      // functions are not affine: sin(time), min(time, 2), wrap(time) (it jumps).
      if (e.function != ir::Function::deg && e.function != ir::Function::rad) return none;
      const Rate& a = operand(0);
      if (is_number(a.rate)) {
        return {real(e.function == ir::Function::deg ? runtime::deg(a.rate->value)
                                                     : runtime::rad(a.rate->value),
                     e),
                1};
      }
      return made(ir::call(e.function, {a.rate}, e.location), {a.size});
    }
  }
  return none;
}

}  // namespace dyson::compiler::passes
