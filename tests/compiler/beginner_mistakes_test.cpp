// The survey of what a newcomer to DND types wrong (issue 16, "Errors that teach"): each mistake
// gives exactly one error, on the offending token, and the note that says what was meant, or no
// note where the error says it itself. No mistake may cascade into follow-on errors.
#include "compiler/driver/compilation.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using dyson::compiler::Compilation;
using dyson::compiler::Diagnostic;
using dyson::compiler::Severity;

struct Mistake {
  const char* name;
  const char* source;  // "@SOURCE@" stands for the source folder, "@DIR@" for the test's
  const char* error;   // "line:column: message"
  const char* note;    // "line:column: message", or "" when the error teaches by itself
};

const Mistake kMistakes[] = {
    // Syntax: other languages' habits.
    {"equals_for_compare_in_when",
     "system S {\n  signal x: real = time;\n  machine m initial a {\n"
     "    state a { -> b when x = 1; }\n    state b { }\n  }\n}\n",
     "4:27: expected ';'", "4:27: '=' defines a signal; to compare, write '==': 'x == 1'"},
    {"equals_for_compare_in_if",
     "system S(a: real = 1) {\n  output y: real = if a = 1 then 2 else 3;\n}\n",
     "2:25: expected 'then' and the value when the condition holds ('if c then a else b')",
     "2:25: '=' defines a signal; to compare, write '==': 'a == 1'"},
    {"colon_equals", "system S {\n  signal x: real;\n  x := 1;\n}\n", "3:5: expected '='",
     "3:5: a definition is written with '=', not ':='"},
    {"colon_equals_in_declaration", "system S {\n  signal x := 1;\n}\n",
     "2:13: expected a type (real, bool or int)",
     "2:12: a definition is written with '=', not ':='"},
    {"entry_without_braces",
     "system S {\n  machine m initial a {\n    output k: real = 0;\n"
     "    state a { entry k = 1; -> b after 1 s; }\n    state b { }\n  }\n}\n",
     "4:21: expected '='", "4:15: an entry action is a block: 'entry { k = ...; }'"},
    {"c_and", "system S(a: real = 1) {\n  output b: bool = a > 0 && a < 2;\n}\n",
     "2:26: expected ';'", "2:26: DND writes 'and' where C writes '&&'"},
    {"c_or", "system S(a: real = 1) {\n  output b: bool = a > 0 || a < -2;\n}\n",
     "2:26: expected ';'", "2:26: DND writes 'or' where C writes '||'"},
    {"c_not", "system S(a: real = 1) {\n  output b: bool = !(a > 0);\n}\n",
     "2:20: expected an expression", "2:20: DND writes 'not' where C writes '!'"},
    {"python_power", "system S(a: real = 1) {\n  output y: real = a ** 2;\n}\n",
     "2:23: expected an expression", "2:22: a power is written with '^': 'x ^ 2'"},
    {"equals_in_a_fox_clause",
     "system S(e: real = 0) {\n  fox f {\n    inputs e in [-1, 1] / 0.1;\n    error = e;\n  }\n"
     "  output y: real = f.y;\n}\n",
     "4:11: expected an expression", "4:11: a FOX unit's clause takes no '=': 'error x;'"},
    {"implicit_product", "system S(a: real = 1) {\n  output y: real = 2 a;\n}\n",
     "2:22: expected ';'", "2:22: a product is written with '*': '2 * a'"},
    {"unknown_unit", "system S {\n  output y: real = 0.5 sec;\n}\n", "2:24: expected ';'",
     "2:24: the units are s, ms and Hz: '0.5 s', '100 Hz'"},
    {"call_without_parentheses", "system S {\n  output y: real = sin time;\n}\n",
     "2:24: expected ';'",
     "2:24: two operands in a row: an operator ('*', '+', ...) or a call's parentheses ('sin(x)') "
     "goes between them"},
    {"type_without_colon", "module M {\n  input u real;\n  output y: real = u;\n}\n",
     "2:11: expected ';'", "2:11: a type follows a ':': 'u: real'"},
    {"semicolon_between_parameters",
     "module M(a: real = 1; b: real = 2) {\n  output y: real = a + b;\n}\n", "1:21: expected ')'",
     "1:21: the items of a list are separated by ',', not ';'"},
    {"semicolon_after_module", "module M {\n  output y: real = 1;\n};\n",
     "3:2: expected 'module', 'system', 'const' or 'import'",
     "3:2: no ';' follows the '}' that closes a module"},
    {"capitalised_keyword", "System S {\n  output y: real = 1;\n}\n",
     "1:1: expected 'module', 'system', 'const' or 'import'",
     "1:1: DND's keywords are written in lower case: 'system'"},
    // Between modules an operator means nothing, and gets no hint.
    {"stray_equals_between_modules", "module M {\n  output y: real = 1;\n}\n= 1;\n",
     "4:1: expected 'module', 'system', 'const' or 'import'", ""},
    // A ';' missing at the end of a line is reported just past the line's last token.
    {"missing_semicolon",
     "system S(a: real = 1) {\n  output x: real = a * 2\n  output y: real = x;\n}\n",
     "2:25: expected ';'", ""},

    // Modules and instances.
    {"missing_import",
     "system S {\n  instance h = LLJC(ref = 0, pos = 0, vel = 0);\n  output f: real = "
     "h.force;\n}\n",
     "2:16: unknown module 'LLJC'",
     "2:16: LLJC is defined in lljc.dnd: add 'import \"lljc.dnd\";' at the top of this file"},
    {"misspelt_module",
     "import \"lljc.dnd\";\nsystem S {\n  instance j = LLJK(ref = 0, pos = 0, vel = 0);\n"
     "  output f: real = j.force;\n}\n",
     "3:16: unknown module 'LLJK'; did you mean 'LLJC'?", ""},
    {"parameter_in_the_inputs_list",
     "module Osc(freq: real = 1) {\n  input u: real;\n"
     "  output y: real = sin(2 * pi * freq * time) + u;\n}\n"
     "system S {\n  instance o = Osc(freq = 2);\n  output y: real = o.y;\n}\n",
     "6:20: 'freq' is a parameter of Osc, not an input",
     "6:20: with one list, the list is the inputs; parameters go in a list before it: "
     "'Osc(freq = ...)(...)'"},
    {"parameter_in_the_second_list",
     "module Gain(k: real = 1) {\n  input u: real;\n  output y: real = k * u;\n}\n"
     "system S {\n  instance g = Gain()(k = 2, u = time);\n  output y: real = g.y;\n}\n",
     "6:23: 'k' is a parameter of Gain, not an input",
     "6:23: the first list sets parameters, the second connects inputs: 'Gain(k = ...)(...)'"},
    {"abbreviated_input",
     "import \"lljc.dnd\";\nsystem S {\n  instance j = LLJC(ref = 0, pos = 0, velocity = 0);\n"
     "  output f: real = j.force;\n}\n",
     "3:39: LLJC has no input 'velocity'; did you mean 'vel'?", ""},
    {"misspelt_joint_in_a_connection",
     "import \"lljc.dnd\";\nsystem S {\n"
     "  plant arm = urdf(\"@SOURCE@/examples/pendulum/pendulum.urdf\");\n"
     "  instance h = LLJC(ref = 0, pos = arm.hinj.pos, vel = arm.hinge.vel);\n"
     "  arm.hinge.torque = h.force;\n}\n",
     "4:40: the plant model '@SOURCE@/examples/pendulum/pendulum.urdf' has no joint, link, "
     "contact point or probe 'hinj'; did you mean 'hinge'?",
     ""},
    {"unloadable_plant",
     "system S {\n  plant arm = urdf(\"no_such_model.urdf\");\n"
     "  output angle: real = arm.hinge.pos;\n  arm.hinge.torque = -angle;\n}\n",
     "2:20: cannot load the plant model: cannot read '@DIR@/no_such_model.urdf'", ""},
    {"module_called_as_a_function",
     "import \"lljc.dnd\";\nsystem S {\n  output f: real = LLJC(0, 0, 0);\n}\n",
     "3:20: 'LLJC' is a module, not a function: instantiate it, 'instance m = LLJC(...);', and "
     "read its outputs as 'm.y'",
     ""},
    {"instance_read_as_a_signal",
     "import \"lljc.dnd\";\nsystem S {\n  instance j = LLJC(ref = 0, pos = 0, vel = 0);\n"
     "  output f: real = j;\n}\n",
     "4:20: 'j' is an instance; read one of its outputs, e.g. 'j.<output>'", ""},

    // Names, types and drivers.
    {"parameter_for_a_module_without_inputs",
     "module Osc(freq: real = 1) {\n  output y: real = sin(freq * time);\n}\n"
     "system S {\n  instance o = Osc(2);\n  output y: real = o.y;\n}\n",
     "5:20: Osc has no inputs, but 1 is connected",
     "5:20: with one list, the list is the inputs; parameters go in a list before it: "
     "'Osc(...)()'"},
    {"misspelt_initial_state",
     "system S {\n  machine m initial idel {\n    state idle { }\n  }\n}\n",
     "2:21: machine m has no state 'idel'; did you mean 'idle'?", ""},
    {"machine_member_assigned_outside",
     "system S {\n  machine m initial a {\n    output g: real = 0;\n    state a { }\n  }\n"
     "  m.g = 1;\n}\n",
     "6:3: cannot assign 'm.g' here: machine m defines its members inside it (in a state, "
     "'g = ...;', or in an 'entry { ... }')",
     ""},
    {"misspelt_signal",
     "system S(gain: real = 1) {\n  signal error: real = 0.1;\n  output force: real = gain * "
     "eror;\n}\n",
     "3:31: unknown name 'eror'; did you mean 'error'?", ""},
    {"wrong_argument_count", "system S(a: real = 1) {\n  output x: real = atan2(a);\n}\n",
     "2:20: atan2() takes 2 arguments, but 1 is given", ""},
    {"real_for_bool", "system S(a: real = 1) {\n  output flag: bool = a * 2;\n}\n",
     "2:3: 'flag' is bool, but its definition is real; compare it with a threshold, e.g. 'x > 0'",
     ""},
    {"real_condition", "system S(a: real = 1) {\n  output y: real = if a then 1 else 2;\n}\n",
     "2:23: the condition of 'if' must be bool, but this is real", ""},
    {"assigning_an_input", "module M {\n  input u: real;\n  output y: real = u;\n  u = 1;\n}\n",
     "4:3: cannot define input 'u': inputs are driven by the instance that uses M", ""},
    {"output_without_type", "system S {\n  output y = 1;\n}\n",
     "2:10: output 'y' needs a type, e.g. 'output y: real;'", ""},
};

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

class BeginnerMistake : public testing::TestWithParam<Mistake> {};

TEST_P(BeginnerMistake, GivesOneLocatedErrorAndItsHint) {
  const Mistake& m = GetParam();
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "beginner_mistakes";
  fs::create_directories(dir);
  const fs::path file = dir / (std::string(m.name) + ".dnd");
  const auto expand = [&](const char* text) {
    return replace_all(replace_all(text, "@SOURCE@", DYSON_SOURCE_DIR), "@DIR@", dir.string());
  };
  std::ofstream(file) << expand(m.source);

  Compilation c({dyson::compiler::default_library_path(), ""});
  if (c.load(file) && c.check()) static_cast<void>(c.network());
  std::vector<std::string> errors, notes;
  for (const Diagnostic& d : c.diagnostics().all()) {
    const std::string text = std::to_string(d.location.line) + ":" +
                             std::to_string(d.location.column) + ": " + d.message;
    if (d.severity == Severity::error) errors.push_back(text);
    if (d.severity == Severity::note) notes.push_back(text);
  }
  EXPECT_EQ(errors, std::vector<std::string>{expand(m.error)});
  const std::vector<std::string> expected_notes =
      *m.note ? std::vector<std::string>{m.note} : std::vector<std::string>{};
  EXPECT_EQ(notes, expected_notes);
}

std::string mistake_name(const testing::TestParamInfo<Mistake>& mistake) {
  return mistake.param.name;
}

INSTANTIATE_TEST_SUITE_P(Survey, BeginnerMistake, testing::ValuesIn(kMistakes), mistake_name);

}  // namespace
