// A grammar-aware generator of valid DND programs. It follows grammar/dnd.ebnf production by
// production: file, import, module (both `module` and `system`), parameters, parameter, type,
// rate, machine_file_item (`const`), statement, declaration, equation, instance, connections,
// argument, machine, state, transition, entry, fox, fox_item, fox_input, and every expression
// production (expression, and_expr, not_expr, comparison, additive, multiplicative, unary,
// power, primary, element, vector, conditional, call, unit) with numbers, booleans and comments
// of both kinds. It does not write `plant` (a plant needs a model file) nor `path`s deeper than
// `instance.output` / `machine.member`.
//
// Validity is kept by construction, not by filtering:
// - names come from one counter per program (a role letter and a number), so they are unique,
//   never keywords, and never hold `__`; a name is read only after its declaration;
// - every expression is generated for a wanted type (real, int, bool; scalar or vector) and
//   knows its own type as the compiler computes it (an int is a real where a real is wanted, a
//   bool counts in arithmetic), so declared types, instance ports and block arguments match;
// - an expression reads only signals defined before it, except inside pre(...) or integrate(...)
//   (delays), which may also read the signal being defined and outputs whose equation comes
//   later: no instantaneous loop. der(x) is used only of an earlier `x = integrate(...)` whose
//   input reads nothing defined later;
// - generated simulators run without NaN or infinity: divisions, remainders, logarithms, square
//   roots, powers and exponentials get operands that keep them finite, and every feedback through
//   a delay (or a machine's variable) is clamped.
#include "tests/fuzz/dnd_generator.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace dyson::fuzz {

namespace {

enum class Base { real, integer, boolean };

struct Type {
  Base base = Base::real;
  int size = 0;  // 0: a scalar; else a vector's element count
};

// Precedence levels of grammar/dnd.ebnf, lowest first; an operand of a lower level than its
// operator needs is parenthesised. A conditional counts as the lowest: its `else` branch would
// swallow whatever follows it.
constexpr int kConditional = 0, kOr = 1, kAnd = 2, kNot = 3, kComparison = 4, kAdditive = 5,
              kMultiplicative = 6, kUnary = 7, kPower = 8, kPrimary = 9;

struct Expr {
  std::string text;
  Base base = Base::real;
  int level = kPrimary;
};

struct Value {
  std::string name;
  Type type;
  bool der_able = false;  // defined by integrate(...) whose input reads nothing defined later
};

struct Parameter {
  std::string name;
  Base base = Base::real;
  bool has_default = true;
};

struct Port {
  std::string name;
  Type type;
};

struct ModuleInfo {
  std::string name;
  std::vector<Parameter> parameters;
  std::vector<Port> inputs;
  std::vector<Port> outputs;
  std::string library;  // the lib/ file that holds it; "" for a generated module
};

// The block library's modules (lib/blocks.dnd, lib/lljc.dnd) as their files declare them.
const std::vector<ModuleInfo>& library_modules() {
  const Type real{Base::real, 0};
  static const std::vector<ModuleInfo> modules{
      {"Lag", {{"tau"}, {"y0"}}, {{"u", real}}, {{"y", real}}, "blocks.dnd"},
      {"PID",
       {{"kp"}, {"ki"}, {"kd"}, {"tf"}, {"i_limit"}},
       {{"ref", real}, {"y", real}},
       {{"u", real}},
       "blocks.dnd"},
      {"Limiter", {{"lo"}, {"hi"}}, {{"u", real}}, {{"y", real}}, "blocks.dnd"},
      {"RateLimiter", {{"rate"}, {"tc"}, {"y0"}}, {{"u", real}}, {{"y", real}}, "blocks.dnd"},
      {"DeadZone", {{"width"}}, {{"u", real}}, {{"y", real}}, "blocks.dnd"},
      {"Hysteresis",
       {{"on"}, {"off"}, {"initially", Base::boolean}},
       {{"u", real}},
       {{"y", {Base::boolean, 0}}},
       "blocks.dnd"},
      {"LLJC",
       {{"gain"}, {"damping"}},
       {{"ref", real}, {"pos", real}, {"vel", real}},
       {{"force", real}},
       "lljc.dnd"},
  };
  return modules;
}

bool fits(Base have, Base want) {
  return have == want || (want == Base::real && have == Base::integer);
}

// + - * and the like: an int unless a real takes part (a bool counts as an int).
Base arithmetic(Base a, Base b) {
  return a == Base::real || b == Base::real ? Base::real : Base::integer;
}

std::string type_text(Type t) {
  std::string text = t.base == Base::real ? "real" : t.base == Base::integer ? "int" : "bool";
  if (t.size > 0) text += "[" + std::to_string(t.size) + "]";
  return text;
}

struct Literal {
  const char* text;
  bool whole;  // reads as an int
};

// Each form of `number` in the grammar: digits, a fraction, a leading or trailing point, an
// exponent with and without a sign.
constexpr Literal kNumbers[] = {
    {"1", true},       {"0", true},       {"2", true},    {"0.5", false}, {".25", false},
    {"3.", true},      {"1.5", false},    {"10", true},   {"2.0", true},  {"1e-2", false},
    {"7.5E-1", false}, {"2.5e+0", false}, {"0.1", false}, {"4", true}};
// Times for after, pulse and rates: the unit forms, all multiples of 1 ms.
constexpr const char* kDurations[] = {"50 ms", "0.1 s", "20 ms", "0.25 s", "5 ms", "1 s"};
constexpr const char* kRates[] = {"100 Hz", "10 ms", "50 Hz", "20 ms", "1 ms"};
constexpr const char* kUnitNumbers[] = {"0.3 s", "20 ms", "2 Hz", "1.5 s", "100 ms"};

class Generator {
 public:
  Generator(ChoiceSource& choices, const GeneratorLimits& limits) : c_(choices), limits_(limits) {}

  std::string program() {
    if (c_.one_in(3)) out_ += "// generated by tests/fuzz/dnd_generator.cpp\n";
    imports();
    constants();
    const int modules = c_.in_range(0, limits_.modules);
    for (int m = 0; m < modules; ++m) module(false);
    module(true);
    return out_;
  }

 private:
  // ---- The scope of the module being written ----------------------------------------------

  struct Scope {
    std::vector<Parameter> parameters;   // all of them, for constants
    std::size_t visible_parameters = 0;  // while defaults are written: the earlier ones only
    std::vector<Value> readable;         // signals defined so far
    std::vector<Value> delayed;          // readable only inside a delay: self, pending outputs
    std::vector<std::string> pending;    // outputs declared without a definition yet
  };

  // What an expression being written has read, and where it stands.
  struct Reading {
    int delays = 0;         // nesting of pre/integrate around the expression being written
    bool feedback = false;  // read a delayed value or a machine variable
    bool pending = false;   // read an output whose equation comes later
    bool self = false;      // read the signal being defined
  };

  std::string fresh(const char* role) { return role + std::to_string(++counter_); }

  template <typename T>
  const T& pick(const std::vector<T>& items) {
    return items[static_cast<std::size_t>(c_.below(items.size()))];
  }
  template <typename T, std::size_t N>
  const T& pick(const T (&items)[N]) {
    return items[static_cast<std::size_t>(c_.below(N))];
  }

  // `-x`, spaced when x starts with a sign of its own (`- -x`).
  static std::string negate(const Expr& e) {
    const std::string operand = wrap(e, kUnary);
    return (operand[0] == '-' || operand[0] == '+' ? "- " : "-") + operand;
  }

  static std::string wrap(const Expr& e, int level) {
    return e.level >= level ? e.text : "(" + e.text + ")";
  }

  void line(int indent, const std::string& text) {
    out_.append(static_cast<std::size_t>(indent) * 2, ' ');
    out_ += text;
    if (c_.one_in(12)) out_ += c_.one_in(2) ? "  // why" : " /* note */";
    out_ += "\n";
  }

  // ---- File level -----------------------------------------------------------------------

  void imports() {
    if (c_.one_in(2)) {
      out_ += "import \"blocks.dnd\";\n";
      imported_.push_back("blocks.dnd");
    }
    if (c_.one_in(2)) {
      out_ += "import \"lljc.dnd\";\n";
      imported_.push_back("lljc.dnd");
    }
  }

  void constants() {
    const int count = c_.in_range(0, 2);
    for (int i = 0; i < count; ++i) {
      const Base base = c_.one_in(3) ? Base::integer : Base::real;
      const std::string name = fresh("c");
      const Expr value = constant(base, 1);
      const bool typed = base == Base::integer || c_.one_in(2);
      out_ +=
          "const " + name + (typed ? ": " + type_text({base, 0}) : "") + " = " + value.text + ";\n";
      constants_.push_back({name, {typed ? base : value.base, 0}, false});
    }
  }

  // ---- Modules ---------------------------------------------------------------------------

  void module(bool system) {
    Scope scope;
    scope_ = &scope;
    ModuleInfo info;
    info.name = system ? "Main" : fresh("M");
    std::string header = (system ? "system " : "module ") + info.name;
    const int parameters = c_.in_range(0, 3);
    if (parameters > 0 || c_.one_in(4)) {
      header += "(";
      for (int i = 0; i < parameters; ++i) {
        Parameter p{fresh("p"), Base::real, true};
        const int kind = static_cast<int>(c_.below(6));
        p.base = kind == 4 ? Base::integer : kind == 5 ? Base::boolean : Base::real;
        p.has_default = system || !c_.one_in(4);
        scope.visible_parameters = scope.parameters.size();
        if (i > 0) header += ", ";
        header += p.name;
        if (p.base != Base::real || c_.one_in(2)) header += ": " + type_text({p.base, 0});
        if (p.has_default) header += " = " + constant(p.base, 1).text;
        scope.parameters.push_back(p);
      }
      header += ")";
    }
    scope.visible_parameters = scope.parameters.size();
    if (c_.one_in(4)) header += std::string(" rate ") + pick(kRates);
    info.parameters = scope.parameters;
    line(0, header + " {");

    if (!system) {
      const int inputs = c_.in_range(0, 3);
      for (int i = 0; i < inputs; ++i) {
        Port port{fresh("i"), value_type()};
        line(1, "input " + port.name + ": " + type_text(port.type) + ";");
        scope.readable.push_back({port.name, port.type});
        info.inputs.push_back(port);
      }
    }
    const int statements = c_.in_range(1, limits_.statements);
    for (int s = 0; s < statements; ++s) statement(info);
    // At least one output, and an equation for each output declared without one.
    if (info.outputs.empty()) define_signal(info, "output", true);
    while (!scope.pending.empty()) equation(info);
    line(0, "}");
    out_ += "\n";
    if (!system) modules_.push_back(info);
    scope_ = nullptr;
  }

  Type value_type() {
    const int kind = static_cast<int>(c_.below(10));
    Type t;
    t.base = kind < 6 ? Base::real : kind < 8 ? Base::boolean : Base::integer;
    if (c_.one_in(5)) t.size = c_.in_range(2, 3);
    return t;
  }

  void statement(ModuleInfo& info) {
    switch (c_.below(10)) {
      case 0:
      case 1:
      case 2: define_signal(info, "signal", false); break;
      case 3:
      case 4: define_signal(info, "output", false); break;
      case 5: declare_pending(info); break;
      case 6: instance(); break;
      case 7: machine(1, 0, nullptr); break;
      case 8: fox(); break;
      default:
        if (!scope_->pending.empty()) {
          equation(info);
        } else {
          define_signal(info, "output", true);
        }
        break;
    }
  }

  // `signal NAME[: type] = expression;` or an output likewise.
  void define_signal(ModuleInfo& info, const char* keyword, bool typed) {
    const bool output = keyword[0] == 'o';
    const std::string name = fresh(output ? "o" : "s");
    Type type = value_type();
    // The definition may read the signal itself through a delay.
    scope_->delayed.push_back({name, type});
    defining_ = name;
    bool der_able = false;
    Reading reading;
    const Expr value = definition(type, reading, der_able);
    defining_.clear();
    scope_->delayed.pop_back();
    // A scalar signal's type may be left to its definition's; an output's and a vector's are
    // always written.
    // A signal that reads itself needs its type written (its definition's type is not known
    // where it reads itself).
    if (!typed && !output && type.size == 0 && !reading.self && c_.one_in(3)) {
      type.base = value.base;
      line(1, std::string(keyword) + " " + name + " = " + value.text + ";");
    } else {
      line(1,
           std::string(keyword) + " " + name + ": " + type_text(type) + " = " + value.text + ";");
    }
    scope_->readable.push_back({name, type, der_able && !reading.pending});
    if (output) info.outputs.push_back({name, type});
  }

  // `output NAME: type;`, defined by an equation later in the body.
  void declare_pending(ModuleInfo& info) {
    const std::string name = fresh("o");
    const Type type = value_type();
    line(1, "output " + name + ": " + type_text(type) + ";");
    scope_->delayed.push_back({name, type});
    scope_->pending.push_back(name);
    info.outputs.push_back({name, type});
  }

  // `NAME = expression;` for the oldest pending output.
  void equation(ModuleInfo&) {
    const std::string name = scope_->pending.front();
    scope_->pending.erase(scope_->pending.begin());
    Type type;
    for (const auto& v : scope_->delayed) {
      if (v.name == name) type = v.type;
    }
    bool der_able = false;
    Reading reading;
    const Expr value = definition(type, reading, der_able);
    line(1, name + " = " + value.text + ";");
    scope_->delayed.erase(std::find_if(scope_->delayed.begin(), scope_->delayed.end(),
                                       [&](const Value& v) { return v.name == name; }));
    scope_->readable.push_back({name, type, der_able && !reading.pending});
  }

  // A signal's whole definition: sometimes a block (integrate, pre, hold), so that the signal is
  // the block's state, else any expression.
  Expr definition(Type type, Reading& reading, bool& der_able) {
    if (type.base == Base::real && c_.one_in(4)) {
      der_able = true;
      return integrate(type.size, reading);
    }
    if (c_.one_in(6)) return pre(type, reading, 1);
    return expr(type.base, type.size, limits_.depth, reading);
  }

  // `instance NAME = Module(parameters)(inputs);` of a generated module or a library block.
  void instance() {
    std::vector<const ModuleInfo*> candidates;
    for (const auto& m : modules_) candidates.push_back(&m);
    for (const auto& m : library_modules()) {
      if (std::find(imported_.begin(), imported_.end(), m.library) != imported_.end()) {
        candidates.push_back(&m);
      }
    }
    if (candidates.empty()) return;
    const ModuleInfo& m = *pick(candidates);
    const std::string name = fresh("n");
    std::string text = "instance " + name + " = " + m.name;
    // Parameters: positional (the first k) or named (any that have defaults may be left out).
    bool required = false;
    for (const auto& p : m.parameters) required = required || !p.has_default;
    if (required || (!m.parameters.empty() && c_.one_in(2))) {
      text += "(";
      const bool positional = c_.one_in(2);
      std::size_t given = 0;
      for (std::size_t i = 0; i < m.parameters.size(); ++i) {
        const Parameter& p = m.parameters[i];
        bool give = !p.has_default || c_.one_in(2);
        if (positional) {
          // Positional values fill the first parameters; the rest keep their defaults.
          bool later_required = false;
          for (std::size_t j = i; j < m.parameters.size(); ++j) {
            later_required = later_required || !m.parameters[j].has_default;
          }
          if (!give && !later_required) break;
          give = true;
        }
        if (!give) continue;
        if (given++ > 0) text += ", ";
        if (!positional) text += p.name + " = ";
        text += m.library.empty() ? constant(p.base, 1).text : library_value(m, p);
      }
      text += ")";
    }
    // Inputs: all connected, positional or named.
    text += "(";
    const bool positional = c_.one_in(2);
    for (std::size_t i = 0; i < m.inputs.size(); ++i) {
      const Port& port = m.inputs[i];
      if (i > 0) text += ", ";
      if (!positional) text += port.name + " = ";
      Reading reading;
      // A vector port takes a vector of its size or a scalar (broadcast).
      const int size = port.type.size > 0 && c_.one_in(4) ? 0 : port.type.size;
      text += expr(port.type.base, size, limits_.depth - 1, reading).text;
    }
    text += ");";
    line(1, text);
    for (const auto& o : m.outputs) scope_->readable.push_back({name + "." + o.name, o.type});
  }

  // A value for a library block's parameter that keeps it well defined: positive time constants
  // and gains, lo below hi.
  std::string library_value(const ModuleInfo& m, const Parameter& p) {
    if (p.base == Base::boolean) return c_.one_in(2) ? "true" : "false";
    if (m.name == "Limiter" && p.name == "lo")
      return "-" + std::string(pick_text({"1", "0.5", "2"}));
    static const char* const positive[] = {"0.1", "1", "2.5", "0.05", "10", "0.5 s", "20 ms"};
    return pick(positive);
  }
  const char* pick_text(std::initializer_list<const char*> items) {
    return *(items.begin() + static_cast<std::ptrdiff_t>(c_.below(items.size())));
  }

  // ---- Machines --------------------------------------------------------------------------

  struct Member {
    std::string name;  // as read: `m.x` for an output, `x` for a local signal
    std::string declared;
    Base base;
    bool output;
    bool variable;  // assigned by entry actions
  };

  // `machine NAME initial STATE { members states }`. `parent` lists what a nested machine may
  // read of its parent (its outputs and state flags); the machine's own readable names are added
  // to the module once the outermost machine is written.
  void machine(int indent, int nesting, std::vector<Value>* exported) {
    const std::string name = fresh("m");
    const int state_count = c_.in_range(1, limits_.machine_states);
    std::vector<std::string> states;
    for (int i = 0; i < state_count; ++i) states.push_back(fresh("q"));
    line(indent, "machine " + name + " initial " + pick(states) + " {");

    std::vector<Member> members;
    const int member_count = c_.in_range(0, 3);
    for (int i = 0; i < member_count; ++i) {
      Member member;
      member.declared = fresh(c_.one_in(3) ? "l" : "x");
      member.output = member.declared[0] == 'x';
      member.name = member.output ? name + "." + member.declared : member.declared;
      const int kind = static_cast<int>(c_.below(5));
      member.base = kind < 3 ? Base::real : kind == 3 ? Base::boolean : Base::integer;
      member.variable = c_.one_in(2);
      // A variable's initial value is a constant; another member's, the value in states that
      // do not define it.
      Reading reading;
      const Expr initial =
          member.variable ? constant(member.base, 1) : expr(member.base, 0, 1, reading);
      line(indent + 1, std::string(member.output ? "output " : "signal ") + member.declared + ": " +
                           type_text({member.base, 0}) + " = " + initial.text + ";");
      members.push_back(member);
    }
    // What expressions inside the machine may read besides the module's signals: its variables
    // (their values before the boundary).
    std::vector<Value> variables;
    for (const auto& m : members) {
      if (m.variable) variables.push_back({m.name, {m.base, 0}});
    }
    std::vector<Value> nested_exports;
    for (const auto& state : states) {
      line(indent + 1, "state " + state + " {");
      std::vector<const Member*> assigned;
      for (const auto& m : members) {
        if (m.variable && c_.one_in(2)) assigned.push_back(&m);
      }
      if (!assigned.empty()) {
        line(indent + 2, "entry {");
        for (const Member* m : assigned) {
          line(indent + 3, m->declared + " = " + machine_value(m->base, variables) + ";");
        }
        line(indent + 2, "}");
      }
      for (const auto& m : members) {
        if (!m.variable && c_.one_in(2)) {
          line(indent + 2, m.declared + " = " + machine_value(m.base, variables) + ";");
        }
      }
      const int transitions = c_.in_range(0, 2);
      for (int t = 0; t < transitions; ++t) {
        const std::string target = pick(states);
        if (c_.one_in(2)) {
          line(indent + 2, "-> " + target + " after " + pick(kDurations) + ";");
        } else {
          line(indent + 2,
               "-> " + target + " when " + machine_value(Base::boolean, variables) + ";");
        }
      }
      if (nesting < limits_.machine_nesting && c_.one_in(4)) {
        // A nested machine reads the module's signals and its parent's outputs and states.
        const std::size_t saved = scope_->readable.size();
        for (const auto& m : members) {
          if (m.output) scope_->readable.push_back({m.name, {m.base, 0}});
        }
        for (const auto& s : states)
          scope_->readable.push_back({name + "." + s, {Base::boolean, 0}});
        machine(indent + 2, nesting + 1, &nested_exports);
        scope_->readable.resize(saved);
      }
      line(indent + 1, "}");
    }
    line(indent, "}");

    std::vector<Value> readable;
    for (const auto& m : members) {
      if (m.output) readable.push_back({m.name, {m.base, 0}});
    }
    for (const auto& s : states) readable.push_back({name + "." + s, {Base::boolean, 0}});
    readable.push_back({name + ".state", {Base::real, 0}});
    readable.push_back({name + ".time_in_state", {Base::real, 0}});
    readable.insert(readable.end(), nested_exports.begin(), nested_exports.end());
    if (exported) {
      exported->insert(exported->end(), readable.begin(), readable.end());
    } else {
      scope_->readable.insert(scope_->readable.end(), readable.begin(), readable.end());
    }
  }

  // An expression inside a machine, which may read the machine's variables; a value that reads
  // them is clamped, since entry actions repeat.
  std::string machine_value(Base base, const std::vector<Value>& variables) {
    const std::size_t saved = scope_->readable.size();
    scope_->readable.insert(scope_->readable.end(), variables.begin(), variables.end());
    Reading reading;
    machine_variables_ = variables.size();
    Expr value = expr(base, 0, limits_.depth - 1, reading);
    machine_variables_ = 0;
    scope_->readable.resize(saved);
    if (reading.feedback && base != Base::boolean) value = bounded(value);
    return value.text;
  }

  // ---- FOX units -------------------------------------------------------------------------

  // `fox NAME(settings) { inputs ...; gate ...; error ...; }` with small tables.
  void fox() {
    const std::string name = fresh("f");
    std::string settings = "(n_a = " + std::string(pick_text({"4", "8", "2"})) +
                           ", weights = " + pick_text({"1000", "512", "4096"});
    if (c_.one_in(2)) {
      settings += std::string(", t_max = ") + pick_text({"0.4 s", "100 ms", "0.2"});
    } else {
      settings += std::string(", tau = ") + pick_text({"0.1 s", "50 ms"});
    }
    if (c_.one_in(2)) settings += std::string(", alpha2 = ") + pick_text({"0.0005", "0.01", "0"});
    if (c_.one_in(3)) settings += ", beta = 0";
    if (c_.one_in(3)) settings += ", min = -1, max = 1";
    if (c_.one_in(3)) settings += ", seed = " + std::to_string(c_.in_range(1, 9));
    if (c_.one_in(4)) settings += ", gate_error = true";
    if (c_.one_in(4)) settings += ", gate_edge = true";
    settings += ")";
    line(1, "fox " + name + settings + " {");
    std::string inputs = "inputs ";
    const int count = c_.in_range(1, 3);
    for (int i = 0; i < count; ++i) {
      Reading reading;
      if (i > 0) inputs += ", ";
      inputs += expr(Base::real, 0, limits_.depth - 1, reading).text + " in [" +
                pick_text({"-1, 1", "0, 2", "-0.5, 0.5"}) + "] / " + pick_text({"10", "20", "5"});
    }
    line(2, inputs + ";");
    Reading reading;
    if (c_.one_in(2)) line(2, "gate " + expr(Base::boolean, 0, 1, reading).text + ";");
    line(2, "error " + expr(Base::real, 0, limits_.depth - 1, reading).text + ";");
    if (c_.one_in(4)) line(2, "hold " + expr(Base::boolean, 0, 1, reading).text + ";");
    line(1, "}");
    scope_->readable.push_back({name + ".y", {Base::real, 0}});
  }

  // ---- Constant expressions (parameter defaults and values, block settings) ---------------

  Expr constant(Base base, int depth) {
    if (base == Base::boolean) {
      std::vector<std::string> names{"true", "false"};
      for (std::size_t i = 0; scope_ && i < scope_->visible_parameters; ++i) {
        if (scope_->parameters[i].base == Base::boolean)
          names.push_back(scope_->parameters[i].name);
      }
      return {pick(names), Base::boolean, kPrimary};
    }
    const std::uint64_t choice = depth > 0 ? c_.below(6) : c_.below(3);
    if (choice == 1 || choice == 2) {
      std::vector<Value> names;
      for (const auto& k : constants_) {
        if (fits(k.type.base, base)) names.push_back({k.name, k.type});
      }
      for (std::size_t i = 0; scope_ && i < scope_->visible_parameters; ++i) {
        const auto& p = scope_->parameters[i];
        if (fits(p.base, base)) names.push_back({p.name, {p.base, 0}});
      }
      if (!names.empty()) {
        const Value& v = pick(names);
        return {v.name, v.type.base, kPrimary};
      }
    }
    if (choice >= 3) {
      const Expr a = constant(base, depth - 1), b = constant(base, depth - 1);
      switch (choice) {
        case 3:
          return {wrap(a, kAdditive) + " + " + wrap(b, kMultiplicative), arithmetic(a.base, b.base),
                  kAdditive};
        case 4:
          return {wrap(a, kMultiplicative) + " * " + wrap(b, kUnary), arithmetic(a.base, b.base),
                  kMultiplicative};
        default: return {"-" + wrap(a, kPower), a.base, kUnary};
      }
    }
    return number(base);
  }

  Expr number(Base base) {
    if (base == Base::real && c_.one_in(5)) return {pick(kUnitNumbers), Base::real, kPrimary};
    for (;;) {
      const Literal& l = pick(kNumbers);
      if (base == Base::real || l.whole)
        return {l.text, l.whole ? Base::integer : Base::real, kPrimary};
      if (c_.below(2) == 0) return {"1", Base::integer, kPrimary};  // ends when exhausted
    }
  }

  // ---- Expressions -----------------------------------------------------------------------

  // A value clamped into [-10, 10] (ints stay ints).
  Expr bounded(const Expr& e) { return {"clamp(" + e.text + ", -10, 10)", e.base, kPrimary}; }

  // A readable name of a wanted type: signals so far, delayed ones inside a delay, parameters,
  // constants, and elements of vectors (`v[k]`) for scalars.
  bool reference(Base want, int size, Reading& reading, Expr& result) {
    struct Candidate {
      std::string text;
      Base base;
      int source;  // 0: readable, 1: delayed, 2: pending (delayed, defined later)
    };
    std::vector<Candidate> candidates;
    auto add = [&](const Value& v, int source) {
      if (!fits(v.type.base, want)) return;
      if (v.type.size == size) candidates.push_back({v.name, v.type.base, source});
      if (size == 0 && v.type.size > 0) {
        candidates.push_back(
            {v.name + "[" + std::to_string(c_.below(static_cast<std::uint64_t>(v.type.size))) + "]",
             v.type.base, source});
      }
    };
    for (std::size_t i = 0; i < scope_->readable.size(); ++i) {
      const bool variable = i + machine_variables_ >= scope_->readable.size();
      add(scope_->readable[i], variable ? 1 : 0);
    }
    if (reading.delays > 0) {
      for (const auto& v : scope_->delayed) {
        const bool pending = std::find(scope_->pending.begin(), scope_->pending.end(), v.name) !=
                             scope_->pending.end();
        add(v, pending ? 2 : 1);
      }
    }
    if (size == 0) {
      for (const auto& p : scope_->parameters) {
        if (fits(p.base, want)) candidates.push_back({p.name, p.base, 0});
      }
      for (const auto& k : constants_) {
        if (fits(k.type.base, want)) candidates.push_back({k.name, k.type.base, 0});
      }
      if (want == Base::real) {
        candidates.push_back({"time", Base::real, 0});
        candidates.push_back({"pi", Base::real, 0});
      }
    }
    if (candidates.empty()) return false;
    const Candidate& chosen = pick(candidates);
    reading.feedback = reading.feedback || chosen.source > 0;
    reading.pending = reading.pending || chosen.source == 2;
    reading.self = reading.self ||
                   (!scope_->delayed.empty() && chosen.source == 1 && chosen.text == defining_);
    result = {chosen.text, chosen.base, kPrimary};
    return true;
  }

  Expr leaf(Base want, int size, Reading& reading) {
    Expr result;
    if (!c_.one_in(4) && reference(want, size, reading, result)) return result;
    if (size > 0) return vector_literal(want, size, 0, reading);
    if (want == Base::boolean) return {c_.one_in(2) ? "true" : "false", Base::boolean, kPrimary};
    return number(want);
  }

  Expr vector_literal(Base want, int size, int depth, Reading& reading) {
    std::string text = "[";
    Base base = want == Base::real ? Base::integer : want;
    for (int k = 0; k < size; ++k) {
      const Expr e = expr(want, 0, depth, reading);
      if (want == Base::real) base = arithmetic(base, e.base);
      text += (k > 0 ? ", " : "") + e.text;
    }
    return {text + "]", base, kPrimary};
  }

  // An expression of the wanted base (real: a real or an int) and size, at most `depth` deep.
  Expr expr(Base want, int size, int depth, Reading& reading) {
    if (depth <= 0 || c_.below(3) == 0) return leaf(want, size, reading);
    Expr e = want == Base::boolean   ? boolean(size, depth, reading)
             : want == Base::integer ? integer(size, depth, reading)
                                     : real(size, depth, reading);
    if (c_.one_in(10)) e = {"(" + e.text + ")", e.base, kPrimary};
    return e;
  }

  Expr conditional(Base want, int size, int depth, Reading& reading) {
    // The condition is a scalar, or a vector of the same size (element by element).
    const Expr condition =
        expr(Base::boolean, size > 0 && c_.one_in(2) ? size : 0, depth - 1, reading);
    const Expr a = expr(want, size, depth - 1, reading), b = expr(want, size, depth - 1, reading);
    const Base base = want == Base::boolean ? Base::boolean : arithmetic(a.base, b.base);
    return {"if " + condition.text + " then " + a.text + " else " + b.text, base, kConditional};
  }

  Expr binary(const Expr& a, const char* op, const Expr& b, Base base) {
    const std::string o = op;
    int level = kAdditive, left = kAdditive, right = kMultiplicative;
    if (o == "*" || o == "/" || o == "%") level = left = kMultiplicative, right = kUnary;
    return {wrap(a, left) + " " + o + " " + wrap(b, right), base, level};
  }

  // The operand of a vector operation: the vector itself or, sometimes, a scalar (broadcast).
  Expr operand(Base want, int size, int depth, Reading& reading) {
    return expr(want, size > 0 && c_.one_in(4) ? 0 : size, depth, reading);
  }

  Expr real(int size, int depth, Reading& reading) {
    const int d = depth - 1;
    switch (c_.below(20)) {
      case 0: {
        const Expr a = expr(Base::real, size, d, reading),
                   b = operand(Base::real, size, d, reading);
        return binary(a, "+", b, arithmetic(a.base, b.base));
      }
      case 1: {
        const Expr a = operand(Base::real, size, d, reading),
                   b = expr(Base::real, size, d, reading);
        return binary(a, "-", b, arithmetic(a.base, b.base));
      }
      case 2: {
        const Expr a = expr(Base::real, size, d, reading),
                   b = operand(Base::real, size, d, reading);
        return binary(a, "*", b, arithmetic(a.base, b.base));
      }
      case 3: {  // a finite quotient: the divisor is at least 1 in size
        const Expr a = expr(Base::real, size, d, reading);
        const Expr b = operand(Base::real, size, d - 1, reading);
        return binary(a, "/", {"1 + abs(" + b.text + ")", Base::real, kAdditive}, Base::real);
      }
      case 4: {  // a floating-point remainder by a nonzero literal
        const Expr a = expr(Base::real, size, d, reading);
        const std::string divisor = pick_text({"3", "2.5", "0.75"});
        const bool whole = a.base == Base::integer && divisor == "3";
        return binary(a, "%", {divisor, whole ? Base::integer : Base::real, kPrimary},
                      whole ? Base::integer : Base::real);
      }
      case 5: {  // a power of a bounded base, right-associative chains included
        const Expr a = expr(Base::real, size, d - 1, reading);
        std::string exponent = pick_text({"2", "3", "0.5 ^ 2", "2 ^ 0.5"});
        const std::string base = "tanh(" + a.text + ")";
        if (exponent == "0.5 ^ 2" || exponent == "2 ^ 0.5") {
          return {"abs(" + base + ") ^ " + exponent, Base::real, kPower};
        }
        if (c_.one_in(3)) return {"-" + base + " ^ " + exponent, Base::real, kUnary};  // -(b^e)
        return {base + " ^ " + exponent, Base::real, kPower};
      }
      case 6: {
        const Expr a = expr(Base::real, size, d, reading);
        return {negate(a), a.base, kUnary};
      }
      case 7: return function(size, d, reading);
      case 8: return function2(size, d, reading);
      case 9: return conditional(Base::real, size, depth, reading);
      case 10: {  // a bool counts as 0 or 1 in arithmetic
        const Expr b = expr(Base::boolean, c_.one_in(2) ? size : 0, d, reading);
        const Expr a = expr(Base::real, size, d, reading);
        return binary(b, "*", a, arithmetic(Base::integer, a.base));
      }
      case 11: return integrate(size, reading);
      case 12: return pre({Base::real, size}, reading, d);
      case 13: return hold({Base::real, size}, reading, d);
      case 14: {
        const Expr a = expr(Base::real, size, d, reading), w = expr(Base::boolean, 0, d, reading);
        return {"gate(" + a.text + ", when = " + w.text + ")", a.base, kPrimary};
      }
      case 15:
        if (size == 0) {
          const Expr e = expr(Base::boolean, 0, d, reading);
          return {"since(" + e.text + ")", Base::real, kPrimary};
        }
        break;
      case 16:
        if (size == 0) return lookup(d, reading);
        break;
      case 17: {
        if (size > 0) break;
        const int n = c_.in_range(2, 3);
        const Expr v = expr(Base::real, n, d, reading);
        switch (c_.below(3)) {
          case 0: return {"sum(" + v.text + ")", v.base, kPrimary};
          case 1: {
            const Expr w = expr(Base::real, n, d, reading);
            return {"dot(" + v.text + ", " + w.text + ")", arithmetic(v.base, w.base), kPrimary};
          }
          default: return {"norm(" + v.text + ")", Base::real, kPrimary};
        }
      }
      case 18: {
        std::vector<const Value*> states;
        for (const auto& v : scope_->readable) {
          if (v.der_able && v.type.size == size) states.push_back(&v);
        }
        if (!states.empty()) return {"der(" + pick(states)->name + ")", Base::real, kPrimary};
        break;
      }
      default: break;
    }
    return integer_or(size, depth, reading);
  }

  Expr integer_or(int size, int depth, Reading& reading) {
    return c_.one_in(2) ? integer(size, depth, reading) : leaf(Base::real, size, reading);
  }

  // Functions of one argument, with operands that keep them finite.
  Expr function(int size, int depth, Reading& reading) {
    const Expr a = expr(Base::real, size, depth, reading);
    const std::string x = a.text;
    const bool whole = a.base == Base::integer;
    switch (c_.below(16)) {
      case 0: return {"sin(" + x + ")", Base::real, kPrimary};
      case 1: return {"cos(" + x + ")", Base::real, kPrimary};
      case 2: return {"atan(" + x + ")", Base::real, kPrimary};
      case 3: return {"tanh(" + x + ")", Base::real, kPrimary};
      case 4: return {"abs(" + x + ")", whole ? Base::integer : Base::real, kPrimary};
      case 5: return {"floor(" + x + ")", Base::real, kPrimary};
      case 6: return {"ceil(" + x + ")", Base::real, kPrimary};
      case 7: return {"sgn(" + x + ")", Base::real, kPrimary};
      case 8: return {"sign(" + x + ")", whole ? Base::integer : Base::real, kPrimary};
      case 9: return {"sqrt(abs(" + x + "))", Base::real, kPrimary};
      case 10:
        return {std::string(c_.one_in(2) ? "log" : "log10") + "(1 + abs(" + x + "))", Base::real,
                kPrimary};
      case 11:
        return {std::string(c_.one_in(2) ? "asin" : "acos") + "(clamp(" + x + ", -1, 1))",
                Base::real, kPrimary};
      case 12:
        return {std::string(pick_text({"exp", "sinh", "cosh"})) + "(clamp(" + x + ", -3, 3))",
                Base::real, kPrimary};
      case 13: return {"tan(clamp(" + x + ", -1, 1))", Base::real, kPrimary};
      case 14: return {"int(" + x + ")", Base::integer, kPrimary};
      default:
        return {std::string(pick_text({"wrap", "deg", "rad"})) + "(" + x + ")", Base::real,
                kPrimary};
    }
  }

  Expr function2(int size, int depth, Reading& reading) {
    const Expr a = expr(Base::real, size, depth, reading),
               b = expr(Base::real, size, depth, reading);
    switch (c_.below(6)) {
      case 0: return {"min(" + a.text + ", " + b.text + ")", arithmetic(a.base, b.base), kPrimary};
      case 1: return {"max(" + a.text + ", " + b.text + ")", arithmetic(a.base, b.base), kPrimary};
      case 2: return {"atan2(" + a.text + ", " + b.text + ")", Base::real, kPrimary};
      case 3: return {"hypot(" + a.text + ", " + b.text + ")", Base::real, kPrimary};
      case 4:
        return {"pow(1 + abs(" + a.text + "), clamp(" + b.text + ", -2, 2))", Base::real, kPrimary};
      default: {
        const Expr lo = expr(Base::real, 0, 0, reading);
        return {"clamp(" + a.text + ", " + lo.text + ", " + b.text + ")",
                arithmetic(arithmetic(a.base, b.base), lo.base), kPrimary};
      }
    }
  }

  // integrate(u, init = .., min = .., max = ..): its input is a delay context, and bounded.
  Expr integrate(int size, Reading& reading) {
    ++reading.delays;
    Expr input = expr(Base::real, size, limits_.depth - 1, reading);
    --reading.delays;
    const bool limits = c_.one_in(3);
    if (!limits || reading.feedback)
      input =
          c_.one_in(2) ? bounded(input) : Expr{"tanh(" + input.text + ")", Base::real, kPrimary};
    std::string text = "integrate(" + input.text;
    if (c_.one_in(2)) {
      const Expr initial =
          size > 0 && c_.one_in(2) ? constant_vector(Base::real, size) : constant(Base::real, 1);
      text += c_.one_in(3) ? ", " + initial.text : ", init = " + initial.text;
    }
    if (limits)
      text += std::string(", min = -") + pick_text({"1", "2", "0.5"}) +
              ", max = " + pick_text({"1", "3"});
    // reset = event, to = value: an event of time (a zero crossing under CVODE).
    if (c_.one_in(4)) {
      text +=
          std::string(", reset = ") +
          pick_text({"rising(time > 0.05)", "falling(sin(40 * time) > 0)", "edge(time >= 0.1)"}) +
          ", to = " + constant(Base::real, 1).text;
    }
    return {text + ")", Base::real, kPrimary};
  }

  Expr constant_vector(Base base, int size) {
    std::string text = "[";
    for (int k = 0; k < size; ++k) text += (k > 0 ? ", " : "") + constant(base, 0).text;
    return {text + "]", base, kPrimary};
  }

  // pre(x, init = c): the value at the previous boundary; a delay context.
  Expr pre(Type type, Reading& reading, int depth) {
    ++reading.delays;
    const bool before = reading.feedback;
    reading.feedback = false;
    Expr input = expr(type.base, type.size, depth, reading);
    --reading.delays;
    if (reading.feedback && type.base != Base::boolean) input = bounded(input);
    reading.feedback = reading.feedback || before;
    std::string text = "pre(" + input.text;
    if (c_.one_in(2)) {
      const Base base = input.base;  // the initial value has the input's type
      const Expr initial =
          type.size > 0 && c_.one_in(2) ? constant_vector(base, type.size) : constant(base, 0);
      text += ", init = " + initial.text;
    }
    return {text + ")", input.base, kPrimary};
  }

  Expr hold(Type type, Reading& reading, int depth) {
    const Expr input = expr(type.base, type.size, depth, reading);
    const Expr when = expr(Base::boolean, 0, depth, reading);
    std::string text = "hold(" + input.text + ", when = " + when.text;
    if (c_.one_in(2)) text += ", init = " + constant(input.base, 0).text;
    return {text + ")", input.base, kPrimary};
  }

  // lookup(x, [breakpoints], [values]): strictly increasing numbers, constant values.
  Expr lookup(int depth, Reading& reading) {
    const Expr x = expr(Base::real, 0, depth, reading);
    const int n = c_.in_range(2, 4);
    std::string points = "[", values = "[";
    int at = -c_.in_range(0, 2);
    for (int k = 0; k < n; ++k) {
      points += (k > 0 ? ", " : "") + std::to_string(at);
      at += c_.in_range(1, 3);
      values += (k > 0 ? ", " : "") + constant(Base::real, 1).text;
    }
    return {"lookup(" + x.text + ", " + points + "], " + values + "])", Base::real, kPrimary};
  }

  Expr integer(int size, int depth, Reading& reading) {
    const int d = depth - 1;
    switch (c_.below(10)) {
      case 0: {
        const Expr a = expr(Base::integer, size, d, reading),
                   b = operand(Base::integer, size, d, reading);
        return binary(a, pick_text({"+", "-", "*"}), b, Base::integer);
      }
      case 1: {
        const Expr a = expr(Base::integer, size, d, reading);
        return binary(a, "%", {pick_text({"2", "7", "12"}), Base::integer, kPrimary},
                      Base::integer);
      }
      case 2: {
        const Expr a = expr(Base::integer, size, d, reading);
        return {negate(a), Base::integer, kUnary};
      }
      case 3: {
        const Expr a = expr(Base::integer, size, d, reading);
        return {std::string(pick_text({"abs", "sign"})) + "(" + a.text + ")", Base::integer,
                kPrimary};
      }
      case 4: {
        const Expr a = expr(Base::integer, size, d, reading),
                   b = expr(Base::integer, size, d, reading);
        if (c_.one_in(3)) {
          const Expr h = expr(Base::integer, 0, 0, reading);
          return {"clamp(" + a.text + ", " + b.text + ", " + h.text + ")", Base::integer, kPrimary};
        }
        return {std::string(pick_text({"min", "max"})) + "(" + a.text + ", " + b.text + ")",
                Base::integer, kPrimary};
      }
      case 5: {
        const Expr a = expr(Base::real, size, d, reading);
        return {"int(" + a.text + ")", Base::integer, kPrimary};
      }
      case 6: return conditional(Base::integer, size, depth, reading);
      case 7: return pre({Base::integer, size}, reading, d);
      case 8: {
        const Expr b = expr(Base::boolean, size, d, reading),
                   a = expr(Base::integer, size, d, reading);
        return binary(a, "*", b, Base::integer);  // step * up: a bool counts as an int
      }
      default: return hold({Base::integer, size}, reading, d);
    }
  }

  Expr boolean(int size, int depth, Reading& reading) {
    const int d = depth - 1;
    switch (c_.below(11)) {
      case 0:
      case 1: {
        const Expr a = expr(Base::real, size, d, reading),
                   b = operand(Base::real, size, d, reading);
        return {wrap(a, kAdditive) + " " + pick_text({"<", "<=", ">", ">=", "==", "!="}) + " " +
                    wrap(b, kAdditive),
                Base::boolean, kComparison};
      }
      case 2: {
        const Expr a = expr(Base::boolean, size, d, reading),
                   b = operand(Base::boolean, size, d, reading);
        return {wrap(a, kAnd) + " and " + wrap(b, kNot), Base::boolean, kAnd};
      }
      case 3: {
        const Expr a = expr(Base::boolean, size, d, reading),
                   b = operand(Base::boolean, size, d, reading);
        return {wrap(a, kOr) + " or " + wrap(b, kNot), Base::boolean, kOr};
      }
      case 4: {
        const Expr a = expr(Base::boolean, size, d, reading);
        return {"not " + wrap(a, kNot), Base::boolean, kNot};
      }
      case 5: {
        const Expr a = expr(Base::boolean, size, d, reading);
        return {std::string(pick_text({"rising", "falling", "edge"})) + "(" + a.text + ")",
                Base::boolean, kPrimary};
      }
      case 6:
        if (size == 0) {
          const Expr a = expr(Base::boolean, 0, d, reading);
          return {"pulse(" + a.text + ", " + pick(kDurations) + ")", Base::boolean, kPrimary};
        }
        break;
      case 7: return conditional(Base::boolean, size, depth, reading);
      case 8: return pre({Base::boolean, size}, reading, d);
      case 9: return hold({Base::boolean, size}, reading, d);
      default: {
        const Expr a = expr(Base::boolean, size, d, reading),
                   w = expr(Base::boolean, 0, d, reading);
        return {"gate(" + a.text + ", when = " + w.text + ")", Base::boolean, kPrimary};
      }
    }
    return leaf(Base::boolean, size, reading);
  }

  ChoiceSource& c_;
  GeneratorLimits limits_;
  std::string out_;
  int counter_ = 0;
  Scope* scope_ = nullptr;
  std::string defining_;               // the signal whose definition is being written
  std::size_t machine_variables_ = 0;  // the last readable names are a machine's variables
  std::vector<std::string> imported_;
  std::vector<Value> constants_;
  std::vector<ModuleInfo> modules_;
};

}  // namespace

std::string generate_program(ChoiceSource& choices, const GeneratorLimits& limits) {
  return Generator(choices, limits).program();
}

}  // namespace dyson::fuzz
