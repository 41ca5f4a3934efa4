#include "compiler/ir/expr.hpp"

#include "compiler/diagnostics.hpp"

namespace dyson::compiler::ir {

std::string_view type_name(Type t) {
  return t == Type::real ? "real" : "bool";
}

bool is_unary(Op op) {
  return op == Op::negate || op == Op::logical_not;
}
bool is_comparison(Op op) {
  return op >= Op::equal && op <= Op::greater_equal;
}
bool is_logical(Op op) {
  return op == Op::logical_and || op == Op::logical_or || op == Op::logical_not;
}

std::string_view op_spelling(Op op) {
  switch (op) {
    case Op::negate: return "-";
    case Op::logical_not: return "not";
    case Op::add: return "+";
    case Op::subtract: return "-";
    case Op::multiply: return "*";
    case Op::divide: return "/";
    case Op::modulo: return "%";
    case Op::power: return "^";
    case Op::equal: return "==";
    case Op::not_equal: return "!=";
    case Op::less: return "<";
    case Op::less_equal: return "<=";
    case Op::greater: return ">";
    case Op::greater_equal: return ">=";
    case Op::logical_and: return "and";
    case Op::logical_or: return "or";
  }
  return "?";
}

namespace {
std::shared_ptr<Expr> make(ExprKind kind, Type type, SourceLocation where) {
  auto e = std::make_shared<Expr>();
  e->kind = kind;
  e->type = type;
  e->location = where;
  return e;
}

void require(bool condition, const char* what) {
  if (!condition) throw InternalError(what);
}
}  // namespace

ExprPtr constant(double value, Type type, SourceLocation where) {
  auto e = make(ExprKind::constant, type, where);
  e->value = value;
  return e;
}

ExprPtr reference(Ref ref, Type type, SourceLocation where) {
  auto e = make(ExprKind::ref, type, where);
  e->ref = ref;
  return e;
}

ExprPtr unary(Op op, ExprPtr operand, SourceLocation where) {
  require(is_unary(op) && operand, "unary() needs a unary operator and an operand");
  const bool logical = op == Op::logical_not;
  require(!logical || operand->type == Type::boolean, "'not' of a non-boolean");
  auto e = make(ExprKind::unary, logical ? Type::boolean : Type::real, where);
  e->op = op;
  e->operands = {std::move(operand)};
  return e;
}

ExprPtr binary(Op op, ExprPtr lhs, ExprPtr rhs, SourceLocation where) {
  require(!is_unary(op) && lhs && rhs, "binary() needs a binary operator and two operands");
  if (is_logical(op)) {
    require(lhs->type == Type::boolean && rhs->type == Type::boolean, "logic on non-booleans");
  }
  const bool boolean = is_logical(op) || is_comparison(op);
  auto e = make(ExprKind::binary, boolean ? Type::boolean : Type::real, where);
  e->op = op;
  e->operands = {std::move(lhs), std::move(rhs)};
  return e;
}

ExprPtr select(ExprPtr condition, ExprPtr if_true, ExprPtr if_false, SourceLocation where) {
  require(condition && if_true && if_false, "select() needs three operands");
  require(condition->type == Type::boolean, "select() condition is not boolean");
  const Type t = (if_true->type == Type::boolean && if_false->type == Type::boolean) ? Type::boolean
                                                                                     : Type::real;
  auto e = make(ExprKind::select, t, where);
  e->operands = {std::move(condition), std::move(if_true), std::move(if_false)};
  return e;
}

ExprPtr call(Function function, std::vector<ExprPtr> arguments, SourceLocation where) {
  for (const auto& a : arguments) require(a != nullptr, "call() with a missing argument");
  auto e = make(ExprKind::call, Type::real, where);
  e->function = function;
  e->operands = std::move(arguments);
  return e;
}

}  // namespace dyson::compiler::ir
