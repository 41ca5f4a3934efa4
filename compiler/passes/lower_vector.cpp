#include "compiler/passes/lower_vector.hpp"

#include <string>

namespace dyson::compiler::passes {

class SizeInference {
 public:
  explicit SizeInference(Scope& scope) : scope_(scope) {}

  int expression(const ast::Expression& e) {
    int size = operand(e.first);
    for (const auto& operation : e.rest) {
      size = combine(size, operand(operation.operand), "'" + operation.op + "'", operation);
    }
    return size;
  }

 private:
  // Both scalars, a scalar broadcast to a vector, or two vectors of one size.
  int combine(int a, int b, const std::string& what, const x3::position_tagged& where) {
    if (a < 0 || b < 0) return -1;
    if (a == 0 || a == b) return b;
    if (b == 0) return a;
    scope_.diagnostics_.error(located(scope_.file_, where),
                              what + " combines vectors of different sizes, " + std::to_string(a) +
                                  " and " + std::to_string(b));
    return -1;
  }

  int operand(const ast::Operand& o) {
    return boost::apply_visitor([this](const auto& node) { return this->node(node); }, o);
  }

  int node(const ast::Number&) { return 0; }
  int node(const ast::Boolean&) { return 0; }
  int node(const ast::Index&) { return 0; }  // its range is checked by lowering
  int node(const x3::forward_ast<ast::Expression>& e) { return expression(e.get()); }
  int node(const x3::forward_ast<ast::Unary>& u) { return operand(u.get().operand); }

  int node(const x3::forward_ast<ast::Conditional>& c_ast) {
    const ast::Conditional& c = c_ast.get();
    const int condition = expression(c.condition);
    const int branches = combine(expression(c.if_true), expression(c.if_false), "'if'", c);
    return combine(condition, branches, "'if'", c);
  }

  int node(const x3::forward_ast<ast::VectorLiteral>& v) {
    for (std::size_t i = 0; i < v.get().items.size(); ++i) {
      const int size = expression(v.get().items[i]);
      if (size < 0) return -1;
      if (size > 0) {
        scope_.diagnostics_.error(located(scope_.file_, v.get().items[i]),
                                  "a vector's items must be scalars, but item " +
                                      std::to_string(i) + " is a vector of " +
                                      std::to_string(size));
        return -1;
      }
    }
    return static_cast<int>(v.get().items.size());
  }

  int node(const x3::forward_ast<ast::Call>& c_ast) {
    const ast::Call& c = c_ast.get();
    const std::string& name = c.function.name;
    if (c.arguments.empty()) return 0;
    // der(v) of a vector state is a vector (lower_call reports any other argument).
    if (name == "der") return c.arguments.size() == 1 ? expression(c.arguments[0].value) : 0;
    // lookup(x, [xs], [ys]): element-wise in x; the tables are tables.
    if (name == "lookup") return expression(c.arguments[0].value);
    int size = 0;
    for (const auto& a : c.arguments) size = combine(size, expression(a.value), name + "()", c);
    const bool reduction = name == "sum" || name == "dot" || name == "norm";
    return size < 0 ? -1 : (reduction ? 0 : size);
  }

  int node(const ast::Path& p) {
    const ir::Module& m = scope_.module_;
    const std::string& head = p.parts[0].name;
    if (p.parts.size() == 1) {
      if (scope_.local_names.count(head)) return 0;
      const ir::VectorSignal* v = m.find_vector(head);
      return v ? v->size : 0;
    }
    if (p.parts.size() == 2 && !scope_.member_blocks.count(head)) {
      if (const int inst = scope_.find_instance(head); inst >= 0) {
        const ir::Module& target = *m.instances[static_cast<std::size_t>(inst)].module;
        const ir::VectorSignal* v = target.find_vector(p.parts[1].name);
        return v && v->kind == ir::SignalKind::output ? v->size : 0;
      }
    }
    return 0;
  }

  Scope& scope_;
};

int expression_size(Scope& scope, const ast::Expression& e) {
  SizeInference inference(scope);
  return inference.expression(e);
}

}  // namespace dyson::compiler::passes
