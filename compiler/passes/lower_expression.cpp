#include "compiler/passes/lower_expression.hpp"

#include "compiler/passes/lower_call.hpp"
#include "compiler/passes/lower_plant.hpp"
#include "compiler/passes/lower_vector.hpp"
#include "runtime/simulation/name_suggestions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

namespace dyson::compiler::passes {

using ir::ExprPtr;
using ir::Op;
using ir::RefKind;
using ir::SignalKind;
using ir::Type;

SourceLocation located(const SourceFile& file, const x3::position_tagged& node) {
  return file.location(static_cast<std::size_t>(std::max(node.id_first, 0)));
}

std::optional<Type> parse_type(const SourceFile& file, const ast::TypeName& name,
                               Diagnostics& diagnostics, const char* what) {
  if (name.size > 0 && what) {
    diagnostics.error(located(file, name), std::string("vector types are not supported for ") +
                                               what + " yet; only inputs, outputs and signals " +
                                               "can be vectors ('signal v: real[3];')");
    return std::nullopt;
  }
  if (name.name == "real") return Type::real;
  if (name.name == "bool") return Type::boolean;
  if (name.name == "int") return Type::integer;
  diagnostics.error(located(file, name),
                    "unknown type '" + name.name + "'; expected real, bool or int");
  return std::nullopt;
}

bool converts_implicitly(Type from, Type to) {
  return from == to || to == Type::real || (to == Type::integer && from == Type::boolean);
}

std::string conversion_message(const std::string& name, Type to, Type from) {
  const std::string message = "'" + name + "' is " + std::string(ir::type_name(to)) +
                              ", but this is " + std::string(ir::type_name(from));
  if (to == Type::boolean) return message + "; compare it with a threshold, e.g. 'x > 0'";
  return message + "; convert it explicitly, e.g. 'int(floor(x))' (int() truncates)";
}

// Peels the one-operand wrappers that each precedence level of the grammar adds.
const ast::Operand* innermost(const ast::Expression& e) {
  const ast::Operand* o = &e.first;
  if (!e.rest.empty()) return nullptr;
  while (const auto* inner = boost::get<x3::forward_ast<ast::Expression>>(o)) {
    if (!inner->get().rest.empty()) return nullptr;
    o = &inner->get().first;
  }
  return o;
}

namespace {

Op binary_op(const std::string& s) {
  static const std::map<std::string, Op, std::less<>> ops{
      {"+", Op::add},           {"-", Op::subtract},   {"*", Op::multiply},
      {"/", Op::divide},        {"%", Op::modulo},     {"^", Op::power},
      {"==", Op::equal},        {"!=", Op::not_equal}, {"<", Op::less},
      {"<=", Op::less_equal},   {">", Op::greater},    {">=", Op::greater_equal},
      {"and", Op::logical_and}, {"or", Op::logical_or}};
  return ops.at(s);
}

const x3::position_tagged& tagged(const ast::Operand& o) {
  return boost::apply_visitor(
      [](const auto& node) -> const x3::position_tagged& {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_base_of_v<x3::position_tagged, T>) {
          return node;
        } else {
          return node.get();
        }
      },
      o);
}

}  // namespace

// Lowers one expression. Returns nullptr after reporting an error; callers then skip the
// construct, so one mistake gives one message.
class ExpressionLowering {
 public:
  ExpressionLowering(Scope& scope, int target, int parameter_limit)
      : scope_(scope), target_(target), parameter_limit_(parameter_limit) {}

  ExprPtr expression(const ast::Expression& e) {
    if (!e.rest.empty() && e.rest.front().op == "^") return power_chain(e);
    ExprPtr lhs = operand(e.first);
    for (const auto& operation : e.rest) {
      ExprPtr rhs = operand(operation.operand);
      if (!lhs || !rhs) {
        lhs = nullptr;
        continue;
      }
      const Op op = binary_op(operation.op);
      if (ir::is_logical(op)) {
        if (!require_bool(*lhs, operation.op, tagged(e.first)) ||
            !require_bool(*rhs, operation.op, tagged(operation.operand))) {
          lhs = nullptr;
          continue;
        }
      }
      lhs = ir::binary(op, lhs, rhs, at(operation));
    }
    return lhs;
  }

  // `a ^ b ^ c` comes from the parser as the flat list [a, ^b, ^c]; `^` groups from the right,
  // a ^ (b ^ c). Operands are lowered left to right, so diagnostics keep the source's order.
  ExprPtr power_chain(const ast::Expression& e) {
    std::vector<ExprPtr> operands{operand(e.first)};
    bool ok = operands.back() != nullptr;
    for (const auto& operation : e.rest) {
      operands.push_back(operand(operation.operand));
      ok = ok && operands.back() != nullptr;
    }
    if (!ok) return nullptr;
    ExprPtr rhs = operands.back();
    for (std::size_t i = e.rest.size(); i-- > 0;) {
      rhs = ir::binary(Op::power, operands[i], rhs, at(e.rest[i]));
    }
    return rhs;
  }

  // The definition of the target signal: `x = integrate(...)` makes x the state itself.
  ExprPtr definition(const ast::Expression& e) {
    if (const ast::Operand* o = innermost(e)) {
      if (const auto* c = boost::get<x3::forward_ast<ast::Call>>(o)) {
        if (is_block(c->get().function.name)) {
          return lower_block_definition(scope_, c->get(), target_);
        }
      }
    }
    return expression(e);
  }

 private:
  SourceLocation at(const x3::position_tagged& node) const { return located(scope_.file_, node); }
  Diagnostics& diagnostics() { return scope_.diagnostics_; }
  bool constant_mode() const { return parameter_limit_ >= 0; }

  bool require_bool(const ir::Expr& e, const std::string& op, const x3::position_tagged& where) {
    if (e.type == Type::boolean) return true;
    diagnostics().error(at(where), "'" + op + "' needs bool operands, but this is " +
                                       std::string(ir::type_name(e.type)));
    return false;
  }

  ExprPtr operand(const ast::Operand& o) {
    return boost::apply_visitor([this](const auto& node) { return this->node(node); }, o);
  }

  // A literal without a unit whose value is whole is an int (`3`, `2.0`); it counts as a real
  // wherever a real is expected.
  ExprPtr node(const ast::Number& n) {
    const bool whole = n.unit.empty() && n.value == std::trunc(n.value) && n.value < 9.007e15;
    return ir::constant(n.unit == "ms" ? n.value * 1e-3 : n.value,
                        whole ? Type::integer : Type::real, at(n));
  }
  ExprPtr node(const ast::Boolean& b) {
    return ir::constant(b.value ? 1.0 : 0.0, Type::boolean, at(b));
  }
  ExprPtr node(const x3::forward_ast<ast::Expression>& e) { return expression(e.get()); }

  // In element context k a vector literal is its item k; elsewhere a scalar is needed.
  ExprPtr node(const x3::forward_ast<ast::VectorLiteral>& v) {
    const auto& items = v.get().items;
    const int k = scope_.element;
    if (k < 0) {
      diagnostics().error(
          at(v.get()),
          "a vector where a scalar is needed: a vector literal can define a "
          "vector signal ('signal v: real[" +
              std::to_string(items.size()) +
              "] = [...];'), or be an argument of lookup(), sum(), dot() or norm()");
      return nullptr;
    }
    if (static_cast<std::size_t>(k) >= items.size()) {
      diagnostics().error(at(v.get()), "this vector has " + std::to_string(items.size()) +
                                           " items, but element " + std::to_string(k) +
                                           " is needed");
      return nullptr;
    }
    return expression(items[static_cast<std::size_t>(k)]);
  }

  // v[k], inst.y[k]: one element, whatever the element context.
  ExprPtr node(const ast::Index& index) {
    const SourceLocation where = at(index);
    const std::string written = spelled(index.target);
    const auto vector = find_vector(index.target);
    if (!vector.vector) {
      diagnostics().error(where, "'" + written + "' is not a vector, so it has no element [" +
                                     std::to_string(index.index) + "]");
      return nullptr;
    }
    if (index.index >= static_cast<unsigned>(vector.vector->size)) {
      const std::string last = std::to_string(vector.vector->size - 1);
      diagnostics().error(where, "index " + std::to_string(index.index) + " is out of range: '" +
                                     written + "' has " + std::to_string(vector.vector->size) +
                                     " elements, " + written + "[0] to " + written + "[" + last +
                                     "]");
      return nullptr;
    }
    if (constant_mode()) return not_constant(where, written);
    return element(vector, static_cast<int>(index.index), where);
  }

  ExprPtr node(const x3::forward_ast<ast::Unary>& u_ast) {
    const ast::Unary& u = u_ast.get();
    ExprPtr operand_value = operand(u.operand);
    if (!operand_value) return nullptr;
    if (u.op == "+") return operand_value;
    if (u.op == "not") {
      if (!require_bool(*operand_value, "not", tagged(u.operand))) return nullptr;
      return ir::unary(Op::logical_not, operand_value, at(u));
    }
    return ir::unary(Op::negate, operand_value, at(u));
  }

  ExprPtr node(const x3::forward_ast<ast::Conditional>& c_ast) {
    const ast::Conditional& c = c_ast.get();
    ExprPtr condition = expression(c.condition);
    ExprPtr if_true = expression(c.if_true);
    ExprPtr if_false = expression(c.if_false);
    if (!condition || !if_true || !if_false) return nullptr;
    if (condition->type != Type::boolean) {
      diagnostics().error(at(c.condition), "the condition of 'if' must be bool, but this is real");
      return nullptr;
    }
    return ir::select(condition, if_true, if_false, at(c));
  }

  ExprPtr node(const x3::forward_ast<ast::Call>& c) {
    return lower_call(scope_, c.get(), target_, parameter_limit_);
  }

  // A vector of this module (instance < 0) or an output vector of one of its instances.
  struct VectorName {
    const ir::VectorSignal* vector = nullptr;
    int instance = -1;
  };
  VectorName find_vector(const ast::Path& p) const {
    const ir::Module& m = scope_.module_;
    const std::string& head = p.parts[0].name;
    if (p.parts.size() == 1) {
      if (scope_.local_names.count(head)) return {};
      return {m.find_vector(head), -1};
    }
    if (p.parts.size() == 2 && !scope_.member_blocks.count(head)) {
      if (const int inst = scope_.find_instance(head); inst >= 0) {
        const ir::Module& target = *m.instances[static_cast<std::size_t>(inst)].module;
        const ir::VectorSignal* v = target.find_vector(p.parts[1].name);
        if (v && v->kind == SignalKind::output) return {v, inst};
      }
    }
    return {};
  }

  static std::string spelled(const ast::Path& p) {
    std::string out = p.parts[0].name;
    for (std::size_t i = 1; i < p.parts.size(); ++i) out += "." + p.parts[i].name;
    return out;
  }

  ExprPtr element(const VectorName& v, int k, SourceLocation where) {
    const int signal = v.vector->first + k;
    if (v.instance < 0) {
      return ir::reference({RefKind::signal, signal, 0}, scope_.signal_type(signal), where);
    }
    const ir::Module& target =
        *scope_.module_.instances[static_cast<std::size_t>(v.instance)].module;
    return ir::reference({RefKind::instance_output, v.instance, signal},
                         target.signals[static_cast<std::size_t>(signal)].type, where);
  }

  ExprPtr node(const ast::Path& p) {
    const SourceLocation where = at(p);
    const std::string& head = p.parts[0].name;
    ir::Module& m = scope_.module_;
    if (const auto vector = find_vector(p); vector.vector) {
      const std::string written = spelled(p);
      if (constant_mode()) return not_constant(where, written);
      const int k = scope_.element;
      if (k < 0) {
        const ir::Module& owner =
            vector.instance < 0 ? m
                                : *m.instances[static_cast<std::size_t>(vector.instance)].module;
        const Type type = owner.signals[static_cast<std::size_t>(vector.vector->first)].type;
        diagnostics().error(
            where, "'" + written + "' is a vector (" + std::string(ir::type_name(type)) + "[" +
                       std::to_string(vector.vector->size) +
                       "]) where a scalar is needed; take one element ('" + written +
                       "[0]') or reduce it ('sum(" + written + ")', 'norm(" + written + ")')");
        return nullptr;
      }
      if (k >= vector.vector->size) {
        diagnostics().error(where, "'" + written + "' has " + std::to_string(vector.vector->size) +
                                       " elements, but element " + std::to_string(k) +
                                       " is needed");
        return nullptr;
      }
      return element(vector, k, where);
    }
    if (p.parts.size() == 1) {
      if (head == "pi") return ir::constant(std::numbers::pi, Type::real, where);
      if (const auto local = scope_.local_names.find(head); local != scope_.local_names.end()) {
        if (constant_mode()) return not_constant(where, head);
        return ir::reference({RefKind::signal, local->second, 0}, scope_.signal_type(local->second),
                             where);
      }
      if (head == "time") {
        if (constant_mode()) return not_constant(where, "time");
        return ir::reference({RefKind::time, 0, 0}, Type::real, where);
      }
      if (const int i = m.find_parameter(head); i >= 0) {
        if (constant_mode() && i >= parameter_limit_) {
          diagnostics().error(where,
                              "a parameter's default may use only the parameters before "
                              "it, and '" +
                                  head + "' comes later");
          return nullptr;
        }
        return ir::reference({RefKind::parameter, i, 0},
                             m.parameters[static_cast<std::size_t>(i)].type, where);
      }
      if (const int i = m.find_signal(head); i >= 0) {
        if (constant_mode()) return not_constant(where, head);
        return ir::reference({RefKind::signal, i, 0}, scope_.signal_type(i), where);
      }
      if (scope_.program) {
        if (const ir::Constant* c = scope_.program->find_constant(head)) {
          // A constant is its (constant) value, inlined where it is used.
          return ir::substitute(c->value, [](const ir::Ref&, const ir::Expr& e) {
            return std::make_shared<ir::Expr>(e);
          });
        }
      }
      if (scope_.find_instance(head) >= 0) {
        diagnostics().error(
            where,
            "'" + head + "' is an instance; read one of its outputs, e.g. '" + head + ".<output>'");
        return nullptr;
      }
      if (m.plant && head == m.plant->name) {
        diagnostics().error(where, "'" + head + "' is the plant; read a sensor, e.g. '" + head +
                                       ".<joint>.pos' or '" + head + ".<link>.z'");
        return nullptr;
      }
      if (scope_.unresolved.count(head)) return nullptr;  // its module: reported
      diagnostics().error(where, "unknown name '" + head + "'" + scope_.suggest_signal(head));
      return nullptr;
    }
    if (scope_.member_blocks.count(head)) {
      if (constant_mode()) return not_constant(where, head + "." + p.parts[1].name);
      const std::string member = head + "." + p.parts[1].name;
      if (scope_.private_members.count(member) && scope_.active_machine != head) {
        diagnostics().error(at(p.parts[1]), "'" + p.parts[1].name +
                                                "' is a signal local to machine " + head +
                                                "; declare it 'output' to read it outside");
        return nullptr;
      }
      const int s = p.parts.size() == 2 ? m.find_signal(member) : -1;
      if (s < 0) {
        std::vector<std::string_view> members;
        for (const auto& sig : m.signals) {
          if (sig.name.rfind(head + ".", 0) == 0 && sig.name.find(".next") == std::string::npos) {
            members.push_back(std::string_view(sig.name).substr(head.size() + 1));
          }
        }
        diagnostics().error(at(p.parts[1]),
                            "'" + head + "' has no output or state '" + p.parts[1].name + "'" +
                                runtime::simulation::did_you_mean(p.parts[1].name, members));
        return nullptr;
      }
      return ir::reference({RefKind::signal, s, 0}, scope_.signal_type(s), where);
    }
    if (const int inst = scope_.find_instance(head); inst >= 0) {
      if (constant_mode()) return not_constant(where, head + "." + p.parts[1].name);
      const ir::Instance& instance = m.instances[static_cast<std::size_t>(inst)];
      const ir::Module& target = *instance.module;
      const std::string& port = p.parts[1].name;
      const int s = target.find_signal(port);
      if (p.parts.size() != 2 || s < 0 ||
          target.signals[static_cast<std::size_t>(s)].kind != SignalKind::output) {
        std::vector<std::string_view> outputs;
        for (const auto& sig : target.signals) {
          if (sig.kind == SignalKind::output) outputs.push_back(sig.name);
        }
        const bool is_input =
            s >= 0 && target.signals[static_cast<std::size_t>(s)].kind == SignalKind::input;
        diagnostics().error(at(p.parts[1]),
                            is_input ? "'" + port + "' is an input of " + head + " (" +
                                           target.name + "); only outputs can be read"
                                     : target.name + " has no output '" + port + "'" +
                                           runtime::simulation::did_you_mean(port, outputs));
        return nullptr;
      }
      return ir::reference({RefKind::instance_output, inst, s},
                           target.signals[static_cast<std::size_t>(s)].type, where);
    }
    if (m.plant && head == m.plant->name) {
      if (constant_mode()) return not_constant(where, head + "." + p.parts[1].name);
      return scope_.plant->read(p, where);
    }
    if (scope_.unresolved.count(head)) return nullptr;  // its module: reported
    diagnostics().error(where, "unknown name '" + head + "'" + scope_.suggest_signal(head));
    return nullptr;
  }

  ExprPtr not_constant(SourceLocation where, const std::string& name) {
    diagnostics().error(
        where, "a parameter value must be constant, but '" + name + "' changes during a run");
    return nullptr;
  }

  Scope& scope_;
  int target_;
  int parameter_limit_;  // >= 0: constant mode
};

void Scope::set_definition(int signal, ExprPtr value, SourceLocation where) {
  ir::Signal& s = module_.signals[static_cast<std::size_t>(signal)];
  s.definition = std::move(value);
  s.definition_location = where;
  done_.insert(signal);
}

void Scope::define(int signal) {
  if (done_.count(signal) || in_progress_.count(signal)) return;
  const auto it = definitions.find(signal);
  if (it == definitions.end()) return;
  in_progress_.insert(signal);
  // A module signal's definition does not see the locals of a machine being lowered, and is
  // lowered in its own element context.
  auto locals = std::exchange(local_names, {});
  auto machine = std::exchange(active_machine, {});
  const int outer_element = std::exchange(element, it->second.element);
  ExprPtr value;
  if (check_size(signal, it->second)) {
    ExpressionLowering lowering(*this, signal, -1);
    value = lowering.definition(*it->second.value);
  }
  local_names = std::move(locals);
  active_machine = std::move(machine);
  element = outer_element;
  in_progress_.erase(signal);
  done_.insert(signal);
  // An untyped signal that reads itself was read as real before its type was known: right only
  // when its definition is real (`signal x = integrate(-x);`), else the two would disagree.
  if (untyped.count(signal) && provisional_reads_.count(signal) &&
      (!value || value->type != Type::real)) {
    const std::string& name = module_.signals[static_cast<std::size_t>(signal)].name;
    std::string message = "signal '" + name +
                          "' reads itself in its own definition, so its type cannot be taken "
                          "from that definition: write its type";
    if (!value) {
      diagnostics_.note(it->second.location, message);  // its definition's error came first
    } else {
      diagnostics_.error(it->second.location, message + ", e.g. 'signal " + name + ": " +
                                                  std::string(ir::type_name(value->type)) +
                                                  " = ...;'");
      return;
    }
  }
  // A vector's elements share one definition: its first error is reported once, not per element.
  const ir::VectorSignal* vector = module_.vector_of(signal);
  if (vector && !value) vector_sizes_ok_[vector->first] = false;
  if (!value) return;
  ir::Signal& s = module_.signals[static_cast<std::size_t>(signal)];
  if (vector && (s.type == Type::boolean ? value->type != Type::boolean
                                         : !converts_implicitly(value->type, s.type))) {
    vector_sizes_ok_[vector->first] = false;
  }
  if (untyped.count(signal)) {
    s.type = value->type;
  } else if (s.type == Type::boolean && value->type != Type::boolean) {
    diagnostics_.error(it->second.location, "'" + s.name + "' is bool, but its definition is " +
                                                std::string(ir::type_name(value->type)) +
                                                "; compare it with a threshold, e.g. 'x > 0'");
    return;
  } else if (!converts_implicitly(value->type, s.type)) {
    diagnostics_.error(it->second.location, "'" + s.name + "' is int, but its definition is " +
                                                std::string(ir::type_name(value->type)) +
                                                "; convert it explicitly, e.g. 'int(floor(x))' "
                                                "(int() truncates)");
    return;
  }
  s.definition = value;
  s.definition_location = it->second.location;
}

// A scalar signal needs a scalar definition; a vector one a vector of its size, or a scalar
// (broadcast). A vector is checked once, when its first element is lowered.
bool Scope::check_size(int signal, const PendingDefinition& pending) {
  const ir::VectorSignal* vector = module_.vector_of(signal);
  if (vector) {
    if (const auto known = vector_sizes_ok_.find(vector->first); known != vector_sizes_ok_.end()) {
      return known->second;
    }
  }
  const int size = expression_size(*this, *pending.value);
  bool ok = size >= 0;
  const ir::Signal& s = module_.signals[static_cast<std::size_t>(signal)];
  const std::string type(ir::type_name(s.type));
  if (ok && !vector && size > 0) {
    ok = false;
    if (untyped.count(signal)) {
      diagnostics_.error(pending.location, "signal '" + s.name + "' is defined by a vector of " +
                                               std::to_string(size) +
                                               ": a vector signal needs its type written, e.g. "
                                               "'signal " +
                                               s.name + ": real[" + std::to_string(size) +
                                               "] = ...;'");
    } else {
      diagnostics_.error(pending.location, "'" + s.name + "' is " + type +
                                               ", but its definition is a vector of " +
                                               std::to_string(size) +
                                               "; take one element ('v[0]') or reduce it "
                                               "('sum(v)', 'norm(v)')");
    }
  }
  if (ok && vector && size > 0 && size != vector->size) {
    ok = false;
    diagnostics_.error(pending.location,
                       "'" + vector->name + "' is " + type + "[" + std::to_string(vector->size) +
                           "], but its definition is a vector of " + std::to_string(size));
  }
  if (vector) vector_sizes_ok_[vector->first] = ok;
  return ok;
}

Type Scope::signal_type(int signal) {
  // An untyped signal's type comes from its definition; inside a cycle of untyped signals the
  // provisional real stands (the cycle itself is reported by passes/schedule).
  if (untyped.count(signal)) {
    define(signal);
    // Read inside its own definition (through pre or integrate): its type is not known yet.
    if (in_progress_.count(signal)) provisional_reads_.insert(signal);
  }
  return module_.signals[static_cast<std::size_t>(signal)].type;
}

ExprPtr Scope::lower_signal_expression(const ast::Expression& e, int target) {
  ExpressionLowering lowering(*this, target, -1);
  return lowering.expression(e);
}

ExprPtr Scope::lower_constant(const ast::Expression& e, int parameter_limit) {
  ExpressionLowering lowering(*this, -1, parameter_limit);
  return lowering.expression(e);
}

int Scope::find_instance(std::string_view name) const {
  // Indexed as instances are added (a system of thousands of instances resolves a name per
  // connection: a scan each time was quadratic). The first of a repeated name wins, as a scan's.
  for (std::size_t i = instances_indexed_; i < module_.instances.size(); ++i) {
    instance_index_.emplace(module_.instances[i].name, static_cast<int>(i));
  }
  instances_indexed_ = module_.instances.size();
  const auto it = instance_index_.find(name);
  return it == instance_index_.end() ? -1 : it->second;
}

std::string Scope::suggest_signal(std::string_view name) const {
  std::vector<std::string_view> names;
  for (const auto& s : module_.signals) names.push_back(s.name);
  for (const auto& p : module_.parameters) names.push_back(p.name);
  for (const auto& i : module_.instances) names.push_back(i.name);
  return runtime::simulation::did_you_mean(name, names);
}

}  // namespace dyson::compiler::passes