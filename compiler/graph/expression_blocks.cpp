// Expressions as a teacher draws them: a sum node for a chain of + and -, a gain for a signal
// times constants, a product node for signals multiplied, a switch for `if`, a block per call
// (integrate, pre, hold, lookup, sin, ...), comparisons and logic as their own blocks, and
// whatever is constant during a run (numbers, parameters, named constants and functions of
// them) as one constant block with its text. The recursion follows the syntax tree, whose depth
// the parser bounds (kNestingLimit); a chain of a million terms is one loop.
#include "compiler/graph/drawing_scope.hpp"

#include <boost/variant/apply_visitor.hpp>
#include <boost/variant/get.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <set>
#include <string_view>

namespace dyson::compiler::graph {

std::string text_of(const SourceFile& file, const x3::position_tagged& node, std::size_t limit) {
  const std::string& text = file.text();
  const auto begin = static_cast<std::size_t>(std::max(node.id_first, 0));
  const auto end =
      std::min(static_cast<std::size_t>(std::max(node.id_last, node.id_first)), text.size());
  std::string out;
  for (std::size_t k = begin; k < end; ++k) {
    const bool space = std::isspace(static_cast<unsigned char>(text[k])) != 0;
    if (!space)
      out += text[k];
    else if (!out.empty() && out.back() != ' ')
      out += ' ';
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  if (out.size() > limit) out = out.substr(0, limit - 3) + "...";
  return out;
}

const x3::position_tagged& tagged(const ast::Operand& operand) {
  return boost::apply_visitor(
      [](const auto& node) -> const x3::position_tagged& {
        using T = std::decay_t<decltype(node)>;
        if constexpr (std::is_base_of_v<x3::position_tagged, T>) {
          return node;
        } else {
          return node.get();  // a forward_ast
        }
      },
      operand);
}

namespace {

// The argument names of the blocks, in positional order (as passes/lower_call takes them).
struct BlockArguments {
  std::string_view name;
  NodeKind kind;
  std::array<std::string_view, 6> arguments;
};

constexpr BlockArguments kBlocks[] = {
    {"integrate", NodeKind::integrator, {"input", "init", "min", "max", "reset", "to"}},
    {"pre", NodeKind::delay, {"input", "init"}},
    {"rising", NodeKind::edge, {"input"}},
    {"falling", NodeKind::edge, {"input"}},
    {"edge", NodeKind::edge, {"input"}},
    {"hold", NodeKind::hold, {"input", "when", "init"}},
    {"gate", NodeKind::hold, {"input", "when"}},
    {"since", NodeKind::timer, {"input"}},
    {"pulse", NodeKind::timer, {"input", "duration"}},
    {"lookup", NodeKind::lookup, {"input", "breakpoints", "values"}},
};

const BlockArguments* find_block(std::string_view name) {
  for (const auto& b : kBlocks) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

// Arguments that say when rather than what: drawn dashed.
bool is_control(std::string_view block, std::string_view argument) {
  return argument == "when" || argument == "reset" ||
         (argument == "input" && (block == "since" || block == "pulse"));
}

// Peels the one-operand wrappers of the precedence levels; nullptr if `e` has operators.
const ast::Operand* single(const ast::Expression& e) {
  const ast::Operand* o = &e.first;
  if (!e.rest.empty()) return nullptr;
  while (const auto* inner = boost::get<x3::forward_ast<ast::Expression>>(o)) {
    if (!inner->get().rest.empty()) return o;
    o = &inner->get().first;
  }
  return o;
}

}  // namespace

int ExpressionBlocks::block(NodeKind kind, std::string label) {
  return diagram_.add_node(kind, std::move(label), scope_.cluster);
}

void ExpressionBlocks::wire(const Endpoint& from, int to, const std::string& to_port,
                            const std::string& label, EdgeKind kind) {
  if (!from.valid() || to < 0) return;
  Edge e;
  e.from = from.node;
  e.from_port = from.port;
  e.to = to;
  e.to_port = to_port;
  e.label = label;
  e.kind = kind;
  diagram_.edges.push_back(std::move(e));
}

void ExpressionBlocks::connect(const ast::Expression& e, int to, const std::string& to_port,
                               const std::string& label, EdgeKind kind) {
  wire(value(e), to, to_port, label, kind);
}

Endpoint ExpressionBlocks::constant(const x3::position_tagged& where) {
  return {block(NodeKind::constant, text_of(*scope_.file, where, 32)), ""};
}

bool ExpressionBlocks::static_path(const ast::Path& path) const {
  if (path.parts.size() != 1) return false;
  const std::string& name = path.parts[0].name;
  if (scope_.names.count(name)) return false;
  if (name == "pi") return true;
  if (name == "time") return false;
  return scope_.module->find_parameter(name) >= 0 || program_.find_constant(name) != nullptr;
}

bool ExpressionBlocks::is_static(const ast::Operand& o) const {
  struct Visitor {
    const ExpressionBlocks& self;
    bool operator()(const ast::Number&) const { return true; }
    bool operator()(const ast::Boolean&) const { return true; }
    bool operator()(const ast::Path& p) const { return self.static_path(p); }
    bool operator()(const ast::Index&) const { return false; }
    bool operator()(const x3::forward_ast<ast::Call>& c) const {
      if (find_block(c.get().function.name) || c.get().function.name == "der") return false;
      for (const auto& a : c.get().arguments) {
        if (!self.is_static(a.value)) return false;
      }
      return true;
    }
    bool operator()(const x3::forward_ast<ast::Unary>& u) const {
      return self.is_static(u.get().operand);
    }
    bool operator()(const x3::forward_ast<ast::Conditional>& c) const {
      return self.is_static(c.get().condition) && self.is_static(c.get().if_true) &&
             self.is_static(c.get().if_false);
    }
    bool operator()(const x3::forward_ast<ast::Expression>& e) const {
      return self.is_static(e.get());
    }
    bool operator()(const x3::forward_ast<ast::VectorLiteral>& v) const {
      for (const auto& item : v.get().items) {
        if (!self.is_static(item)) return false;
      }
      return true;
    }
  };
  return boost::apply_visitor(Visitor{*this}, o);
}

bool ExpressionBlocks::is_static(const ast::Expression& e) const {
  // Remembered: every level of a nested expression asks again about what lies below it.
  if (const auto known = static_.find(&e); known != static_.end()) return known->second;
  bool result = is_static(e.first);
  for (std::size_t k = 0; result && k < e.rest.size(); ++k) result = is_static(e.rest[k].operand);
  static_.emplace(&e, result);
  return result;
}

Endpoint ExpressionBlocks::resolve(const ast::Path& path) {
  std::string name;
  for (const auto& part : path.parts) name += (name.empty() ? "" : ".") + part.name;
  if (const auto it = scope_.names.find(name); it != scope_.names.end()) return it->second;
  const std::string& head = path.parts[0].name;
  if (path.parts.size() == 1 && head == "time") {
    if (scope_.time < 0) scope_.time = block(NodeKind::time, "time");
    return {scope_.time, ""};
  }
  if (path.parts.size() >= 2) {
    if (const auto it = scope_.instances.find(head); it != scope_.instances.end()) {
      std::string port = path.parts[1].name;
      if (const auto p = it->second.ports.find(port); p != it->second.ports.end()) {
        return p->second;
      }
    }
    if (head == scope_.plant_name && scope_.plant >= 0) {
      // A sensor: a port of the plant's block, added when first read.
      Node& plant = diagram_.nodes[static_cast<std::size_t>(scope_.plant)];
      const std::string sensor = name.substr(head.size() + 1);
      for (const auto& p : plant.outputs) {
        if (p.label == sensor) return {scope_.plant, p.id};
      }
      plant.outputs.push_back({"s" + std::to_string(plant.outputs.size()), sensor});
      return {scope_.plant, plant.outputs.back().id};
    }
  }
  return {};
}

Endpoint ExpressionBlocks::value(const ast::Expression& e) {
  if (is_static(e)) return constant(e);
  if (const ast::Operand* o = single(e)) {
    if (const auto* inner = boost::get<x3::forward_ast<ast::Expression>>(o)) {
      return chain(inner->get());
    }
    return operand(*o);
  }
  return chain(e);
}

// A chain of operators of one precedence level: `a + b - c`, `a * b / c`, `a > b`, `a and b`.
Endpoint ExpressionBlocks::chain(const ast::Expression& e) {
  if (e.rest.empty()) return operand(e.first);
  const std::string& op = e.rest[0].op;
  const auto each = [&](auto&& f) {  // (operand, the operator before it: "" for the first)
    f(e.first, std::string());
    for (const auto& link : e.rest) f(link.operand, link.op);
  };
  if (op == "+" || op == "-") {
    const int sum = block(NodeKind::sum, "\u03a3");
    each([&](const ast::Operand& o, const std::string& before) {
      wire(operand(o), sum, "", before == "-" ? "-" : "+");
    });
    return {sum, ""};
  }
  if (op == "*" || op == "/") {
    bool multiplies_only = true;
    int signals = 0;
    std::string gain;
    each([&](const ast::Operand& o, const std::string& before) {
      if (before == "%") multiplies_only = false;
      if (!is_static(o)) {
        ++signals;
        if (before == "/") multiplies_only = false;
      } else {
        gain += (gain.empty() && before != "/" ? "\u00d7 "
                 : before == "/"               ? " / "
                                               : " \u00d7 ") +
                text_of(*scope_.file, tagged(o), 24);
      }
    });
    if (multiplies_only && signals == 1) {
      const int g = block(NodeKind::gain, gain);
      each([&](const ast::Operand& o, const std::string&) {
        if (!is_static(o)) wire(operand(o), g);
      });
      return {g, ""};
    }
    const int product = block(NodeKind::product, "\u00d7");
    each([&](const ast::Operand& o, const std::string& before) {
      wire(operand(o), product, "", before == "/" ? "/" : before == "%" ? "mod" : "\u00d7");
    });
    return {product, ""};
  }
  if (op == "%") {
    const int mod = block(NodeKind::function, "mod");
    each([&](const ast::Operand& o, const std::string&) { wire(operand(o), mod); });
    return {mod, ""};
  }
  if (op == "and" || op == "or") {
    const int logic = block(NodeKind::logic, op);
    each([&](const ast::Operand& o, const std::string&) { wire(operand(o), logic); });
    return {logic, ""};
  }
  if (op == "^") {
    // `x ^ 2`: one block with the exponent in it when the exponents are constants.
    bool static_exponents = true;
    for (const auto& link : e.rest) static_exponents &= is_static(link.operand);
    if (static_exponents) {
      std::string exponent;
      for (const auto& link : e.rest) {
        exponent += (exponent.empty() ? "" : "^") + text_of(*scope_.file, tagged(link.operand));
      }
      const int power = block(NodeKind::function, "( )^" + exponent);
      wire(operand(e.first), power);
      return {power, ""};
    }
    const int power = block(NodeKind::function, "^");
    int k = 0;
    each([&](const ast::Operand& o, const std::string&) {
      wire(operand(o), power, "", k++ == 0 ? "base" : "exp");
    });
    return {power, ""};
  }
  // A comparison: one operator. A constant side goes into the block's text.
  const ast::Operand& lhs = e.first;
  const ast::Operand& rhs = e.rest[0].operand;
  if (is_static(rhs)) {
    const int c = block(NodeKind::comparison, op + " " + text_of(*scope_.file, tagged(rhs), 24));
    wire(operand(lhs), c);
    return {c, ""};
  }
  if (is_static(lhs)) {
    const int c = block(NodeKind::comparison, text_of(*scope_.file, tagged(lhs), 24) + " " + op);
    wire(operand(rhs), c);
    return {c, ""};
  }
  const int c = block(NodeKind::comparison, "u " + op + " v");
  wire(operand(lhs), c, "", "u");
  wire(operand(rhs), c, "", "v");
  return {c, ""};
}

Endpoint ExpressionBlocks::operand(const ast::Operand& o) {
  if (is_static(o)) return constant(tagged(o));
  struct Visitor {
    ExpressionBlocks& self;
    Endpoint operator()(const ast::Number& n) const { return self.constant(n); }
    Endpoint operator()(const ast::Boolean& b) const { return self.constant(b); }
    Endpoint operator()(const ast::Path& p) const {
      const Endpoint found = self.resolve(p);
      return found.valid() ? found : self.constant(p);
    }
    Endpoint operator()(const ast::Index& index) const {
      const Endpoint found = self.resolve(index.target);
      return found.valid() ? found : self.constant(index);
    }
    Endpoint operator()(const x3::forward_ast<ast::Call>& c) const { return self.call(c.get()); }
    Endpoint operator()(const x3::forward_ast<ast::Unary>& u_ast) const {
      const ast::Unary& u = u_ast.get();
      if (u.op == "+") return self.operand(u.operand);
      const int b = u.op == "not" ? self.block(NodeKind::logic, "not")
                                  : self.block(NodeKind::gain, "\u00d7 -1");
      self.wire(self.operand(u.operand), b);
      return {b, ""};
    }
    Endpoint operator()(const x3::forward_ast<ast::Conditional>& c_ast) const {
      const ast::Conditional& c = c_ast.get();
      const int s = self.block(NodeKind::select, "if");
      self.connect(c.if_true, s, "", "then");
      self.connect(c.if_false, s, "", "else");
      self.connect(c.condition, s, "", "if", EdgeKind::control);
      return {s, ""};
    }
    Endpoint operator()(const x3::forward_ast<ast::Expression>& e) const {
      return self.value(e.get());
    }
    Endpoint operator()(const x3::forward_ast<ast::VectorLiteral>& v) const {
      const int vec = self.block(NodeKind::function, "[ ]");
      for (const auto& item : v.get().items) self.connect(item, vec);
      return {vec, ""};
    }
  };
  return boost::apply_visitor(Visitor{*this}, o);
}

// A call: a block with its constant arguments in its text and an edge per varying one.
Endpoint ExpressionBlocks::call(const ast::Call& c) {
  const std::string& name = c.function.name;
  const BlockArguments* signature = find_block(name);
  std::string label = name == "integrate" ? std::string("\u222b") : name;
  if (name == "der") label = "d/dt";
  struct Varying {
    const ast::Expression* value;
    std::string role;
  };
  std::vector<Varying> varying;
  std::vector<std::string> written;  // constant arguments, as text
  for (std::size_t k = 0; k < c.arguments.size(); ++k) {
    const ast::Argument& a = c.arguments[k];
    std::string role;
    if (a.name) {
      role = a.name->name;
    } else if (signature && k < signature->arguments.size()) {
      role = std::string(signature->arguments[k]);
    }
    if (name == "lookup" && role != "input") {
      const ast::Operand* items = single(a.value);
      const auto* v = items ? boost::get<x3::forward_ast<ast::VectorLiteral>>(items) : nullptr;
      if (role == "breakpoints") {
        written.push_back(v ? std::to_string(v->get().items.size()) + " points"
                            : text_of(*scope_.file, a.value, 24));
      }
      continue;
    }
    if (is_static(a.value)) {
      const std::string text = text_of(*scope_.file, a.value, 24);
      written.push_back(signature && role != "input" ? role + " = " + text : text);
      if (!signature) varying.push_back({nullptr, ""});  // its place among the arguments
    } else {
      varying.push_back({&a.value, role});
    }
  }
  if (!signature) {
    // A function: `max(·, 0.01)` when some arguments are constant.
    if (!written.empty()) {
      std::string args;
      std::size_t next_written = 0;
      for (const auto& v : varying) {
        args += (args.empty() ? "" : ", ") +
                (v.value ? std::string("\u00b7") : written[next_written++]);
      }
      label += "(" + args + ")";
    }
    const int f = block(NodeKind::function, label);
    int position = 0, count = 0;
    for (const auto& v : varying) count += v.value != nullptr;
    for (const auto& v : varying) {
      ++position;
      if (v.value) connect(*v.value, f, "", count > 1 ? std::to_string(position) : "");
    }
    return {f, ""};
  }
  for (const auto& w : written) label += "\n" + w;
  const int b = block(signature->kind, label);
  for (const auto& v : varying) {
    const bool control = is_control(name, v.role);
    connect(*v.value, b, "", v.role == "input" ? "" : v.role,
            control ? EdgeKind::control : EdgeKind::signal);
  }
  return {b, ""};
}

void ExpressionBlocks::reads(const ast::Expression& e, std::vector<Endpoint>& out) {
  struct Visitor {
    ExpressionBlocks& self;
    std::vector<Endpoint>& out;
    void operator()(const ast::Number&) const {}
    void operator()(const ast::Boolean&) const {}
    void operator()(const ast::Path& p) const {
      const Endpoint found = self.resolve(p);
      if (found.valid()) out.push_back(found);
    }
    void operator()(const ast::Index& index) const { (*this)(index.target); }
    void operator()(const x3::forward_ast<ast::Call>& c) const {
      for (const auto& a : c.get().arguments) self.reads(a.value, out);
    }
    void operator()(const x3::forward_ast<ast::Unary>& u) const {
      boost::apply_visitor(*this, u.get().operand);
    }
    void operator()(const x3::forward_ast<ast::Conditional>& c) const {
      self.reads(c.get().condition, out);
      self.reads(c.get().if_true, out);
      self.reads(c.get().if_false, out);
    }
    void operator()(const x3::forward_ast<ast::Expression>& inner) const {
      self.reads(inner.get(), out);
    }
    void operator()(const x3::forward_ast<ast::VectorLiteral>& v) const {
      for (const auto& item : v.get().items) self.reads(item, out);
    }
  };
  const Visitor visitor{*this, out};
  boost::apply_visitor(visitor, e.first);
  for (const auto& link : e.rest) boost::apply_visitor(visitor, link.operand);
}

}  // namespace dyson::compiler::graph
