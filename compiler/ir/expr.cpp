#include "compiler/ir/expr.hpp"

#include "compiler/diagnostics.hpp"

namespace dyson::compiler::ir {

std::string_view type_name(Type t) {
  return t == Type::real ? "real" : (t == Type::boolean ? "bool" : "int");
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

Expr::~Expr() {
  if (operands.empty()) return;
  std::vector<ExprPtr> pending = std::move(operands);
  while (!pending.empty()) {
    ExprPtr node = std::move(pending.back());
    pending.pop_back();
    // Only the last owner may take the operands away; every Expr is made by make_shared<Expr>,
    // never as a const object, so the const_cast is sound (and nothing else can see the node).
    if (node && node.use_count() == 1) {
      auto& children = const_cast<Expr&>(*node).operands;
      for (auto& c : children) pending.push_back(std::move(c));
      children.clear();
    }
    // `node` is released here with no operands left, so its destructor returns at once.
  }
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
  const Type type = logical                          ? Type::boolean
                    : operand->type == Type::integer ? Type::integer
                                                     : Type::real;
  auto e = make(ExprKind::unary, type, where);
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
  const bool whole =
      (op == Op::add || op == Op::subtract || op == Op::multiply || op == Op::modulo) &&
      is_whole(lhs->type) && is_whole(rhs->type) &&
      (lhs->type == Type::integer || rhs->type == Type::integer);
  auto e =
      make(ExprKind::binary, boolean ? Type::boolean : (whole ? Type::integer : Type::real), where);
  e->op = op;
  e->operands = {std::move(lhs), std::move(rhs)};
  return e;
}

ExprPtr select(ExprPtr condition, ExprPtr if_true, ExprPtr if_false, SourceLocation where) {
  require(condition && if_true && if_false, "select() needs three operands");
  require(condition->type == Type::boolean, "select() condition is not boolean");
  const Type a = if_true->type, b = if_false->type;
  const Type t = a == b ? a : is_whole(a) && is_whole(b) ? Type::integer : Type::real;
  auto e = make(ExprKind::select, t, where);
  e->operands = {std::move(condition), std::move(if_true), std::move(if_false)};
  return e;
}

ExprPtr call(Function function, std::vector<ExprPtr> arguments, SourceLocation where) {
  for (const auto& a : arguments) require(a != nullptr, "call() with a missing argument");
  // int(x) is an int; abs, min, max, clamp and sign of ints stay ints.
  bool whole = !arguments.empty();
  for (const auto& a : arguments) whole = whole && a->type == Type::integer;
  const bool preserves = function == Function::abs || function == Function::min ||
                         function == Function::max || function == Function::clamp ||
                         function == Function::sign;
  auto e = make(ExprKind::call,
                function == Function::to_int || (whole && preserves) ? Type::integer : Type::real,
                where);
  e->function = function;
  e->operands = std::move(arguments);
  return e;
}

}  // namespace dyson::compiler::ir
