// The DND grammar (grammar/dnd.ebnf is its readable form; keep the two in step).
//
// Rules are written as ID class, rule, definition. Every ID class annotates its node with its
// byte offset on success; the file rule's ID class turns the first expectation failure into a
// located syntax error. Expectation points (`>`) sit wherever the input can no longer be anything
// else, so errors point at the token that went wrong.
#pragma once

#include "compiler/parser/ast.hpp"
#include "compiler/parser/ast_adapted.hpp"
#include "compiler/parser/config.hpp"
#include "compiler/parser/grammar.hpp"

#include <boost/spirit/home/x3/support/utility/lambda_visitor.hpp>

#include <cctype>
#include <string>
#include <type_traits>

namespace dyson::compiler::parser::grammar {

using x3::char_;
using x3::eoi;
using x3::eol;
using x3::lexeme;
using x3::lit;
using x3::raw;

// ---------------------------------------------------------------------------------------------
// Annotation and error handling
// ---------------------------------------------------------------------------------------------
struct annotate_position {
  template <typename It, typename Context, typename... Types>
  void on_success(It const& first, It const& last, x3::variant<Types...>& node,
                  Context const& context) {
    node.apply_visitor(x3::make_lambda_visitor<void>(
        [&](auto& alternative) { this->on_success(first, last, alternative, context); }));
  }
  template <typename T, typename It, typename Context>
  void on_success(It const& first, It const& last, x3::forward_ast<T>& node,
                  Context const& context) {
    on_success(first, last, node.get(), context);
  }
  template <typename T, typename It, typename Context>
  void on_success(It const& first, It const& last, T& node, Context const& context) {
    if constexpr (std::is_base_of_v<x3::position_tagged, T>) {
      ParseState& state = x3::get<parse_state_tag>(context).get();
      node.id_first = static_cast<int>(first - state.begin);
      node.id_last = static_cast<int>(last - state.begin);  // `dyson graph` quotes the text
    }
  }
};

// What an expectation failure names, as DND. Every expectation point is a named rule or a
// literal, so X3 never has to name a parser by its C++ type; should one slip through, its type
// is not shown (tests/compiler/parser/grammar_test.cpp checks every syntax golden for that).
inline std::string expected_text(const std::string& which) {
  const bool cpp_type = which.find("boost") != std::string::npos ||
                        which.find("spirit") != std::string::npos ||
                        which.find("::") != std::string::npos ||
                        (which.size() > 1 && which[0] == 'N' &&
                         std::isdigit(static_cast<unsigned char>(which[1])) != 0);
  if (cpp_type) return "expected something else here (docs/language.md has the syntax)";
  // X3 quotes literal strings with double quotes, DND messages with single ones.
  if (which.size() > 1 && which.front() == '"' && which.back() == '"') {
    return "expected '" + which.substr(1, which.size() - 2) + "'";
  }
  return "expected " + which;
}

struct report_syntax_error {
  template <typename It, typename Exception, typename Context>
  x3::error_handler_result on_error(It&, It const&, Exception const& x, Context const& context) {
    ParseState& state = x3::get<parse_state_tag>(context).get();
    if (!state.error) {
      state.error =
          SyntaxError{static_cast<std::size_t>(x.where() - state.begin), expected_text(x.which())};
    }
    return x3::error_handler_result::fail;
  }
};

// ---------------------------------------------------------------------------------------------
// The nesting limit: `nesting(opener)[subject]` is `subject`, one level deeper. When the input
// at this point starts with `opener` and kNestingLimit levels are open already, it reports the
// limit there instead, so the parser never recurses deeper than the limit, whatever the input.
// ---------------------------------------------------------------------------------------------
inline std::string nesting_limit_message() {
  return "nested more than " + std::to_string(kNestingLimit) +
         " levels deep (parentheses, brackets, calls, unary operators, 'if' within 'if' and "
         "machines within states count together): that is Dyson's nesting limit "
         "(docs/language.md, Limits); define the inner part as a signal of its own";
}

template <typename Opener, typename Subject>
struct nesting_parser : x3::unary_parser<Subject, nesting_parser<Opener, Subject>> {
  using base_type = x3::unary_parser<Subject, nesting_parser<Opener, Subject>>;
  static bool const is_pass_through_unary = true;
  static bool const handles_container = Subject::handles_container;

  constexpr nesting_parser(Opener const& opener_parser, Subject const& subject_parser)
      : base_type(subject_parser), opener(opener_parser) {}

  template <typename It, typename Context, typename RContext, typename Attribute>
  bool parse(It& first, It const& last, Context const& context, RContext& rcontext,
             Attribute& attribute) const {
    ParseState& state = x3::get<parse_state_tag>(context).get();
    It start = first;
    x3::skip_over(start, last, context);
    It probe = start;
    if (!opener.parse(probe, last, context, rcontext, x3::unused)) return false;
    if (state.depth >= kNestingLimit) {
      if (!state.error) {
        state.error =
            SyntaxError{static_cast<std::size_t>(start - state.begin), nesting_limit_message()};
      }
      throw x3::expectation_failure<It>(start, "the nesting limit");
    }
    struct Level {
      int& depth;
      explicit Level(int& d) : depth(++d) {}
      ~Level() { --depth; }
      Level(const Level&) = delete;
      Level& operator=(const Level&) = delete;
    } level(state.depth);
    return this->subject.parse(first, last, context, rcontext, attribute);
  }

  Opener opener;
};

template <typename Opener>
struct nesting_generator {
  template <typename Subject>
  constexpr auto operator[](Subject const& subject) const {
    using SubjectParser = typename x3::extension::as_parser<Subject>::value_type;
    return nesting_parser<Opener, SubjectParser>(opener, x3::as_parser(subject));
  }
  Opener opener;
};

template <typename Opener>
constexpr auto nesting(Opener const& opener) {
  using OpenerParser = typename x3::extension::as_parser<Opener>::value_type;
  return nesting_generator<OpenerParser>{x3::as_parser(opener)};
}

// ---------------------------------------------------------------------------------------------
// Lexical rules: comments, keywords, names, literals
// ---------------------------------------------------------------------------------------------
// A block comment that reaches the end of the file is a comment to its end here, so that the
// skipper never throws (it runs where no rule could catch what it throws); parse() reports it
// at its `/*` (find_unterminated_comment).
// ASCII character sets, not X3's alnum/alpha/space: those hand each byte to std::isalnum and
// friends, whose behaviour is undefined for the bytes above 127 that UTF-8 text (in a comment, a
// string, or mistyped anywhere) is made of (a Boost assertion in a debug build: found by fuzzing).
const auto alpha = char_("a-zA-Z");
const auto alnum = char_("a-zA-Z0-9");
const auto blank = char_(" \t\n\r\f\v");

struct comment_class;
const x3::rule<comment_class> comment = "comment";
const auto comment_def = lexeme["//" >> *(char_ - eol) >> (eol | eoi)] |
                         lexeme["/*" >> *(char_ - "*/") >> "*/"] | lexeme["/*" >> *char_ >> eoi];
const auto skipper = blank | comment;

inline auto keyword(const char* word) {
  return lexeme[lit(word) >> !(alnum | '_')];
}
inline auto keyword_string(const char* word) {
  return lexeme[x3::string(word) >> !(alnum | '_')];
}

// Words that can never name a signal: the language's keywords, including those of the parts of
// DND not implemented yet (docs/language.md), so that programs stay valid as the language grows.
// Words that only mean something in one place (state, initial, entry, after, when, rate) stay
// usable as names.
const auto reserved = lexeme[(lit("module") | "system" | "input" | "output" | "signal" |
                              "instance" | "plant" | "import" | "if" | "then" | "else" | "and" |
                              "or" | "not" | "true" | "false" | "machine" | "fox" | "const") >>
                             !(alnum | '_')];

// Rules whose node has a single member get their attribute through a semantic action (X3
// unwraps single-member structs, so on_success would not see the node), and a rule whose
// definition has an action is parsed without its attribute, so on_success never sees those
// nodes either: such rules record their position themselves. An action's `_where` starts where
// its match ends (Boost 1.74), so the start is taken from the match's own range where it has one
// (`raw`), and otherwise by `mark_start`, an empty match at the rule's first token.
template <typename Context, typename It>
int offset_of(Context const& ctx, It const& where) {
  ParseState& state = x3::get<parse_state_tag>(ctx).get();
  return static_cast<int>(where - state.begin);
}
const auto set_start = [](auto& ctx) {
  x3::_val(ctx).id_first = offset_of(ctx, x3::_where(ctx).begin());
};
// `eps` skips the blanks before it, so its (empty) match is at the next token.
const auto mark_start = x3::eps[set_start];

struct identifier_class : annotate_position {};
const x3::rule<identifier_class, ast::Identifier> identifier = "a name";
const auto set_identifier = [](auto& ctx) {
  x3::_val(ctx).name.assign(x3::_attr(ctx).begin(), x3::_attr(ctx).end());
  x3::_val(ctx).id_first = offset_of(ctx, x3::_attr(ctx).begin());
};
const auto identifier_def =
    lexeme[!reserved >> raw[(alpha | '_') >> *(alnum | '_')]][set_identifier];

struct strict_real_policies : x3::ureal_policies<double> {
  // `nan` and `inf` are names in DND, not numbers.
  template <typename It, typename Attribute>
  static bool parse_nan(It&, It const&, Attribute&) {
    return false;
  }
  template <typename It, typename Attribute>
  static bool parse_inf(It&, It const&, Attribute&) {
    return false;
  }
};
const x3::real_parser<double, strict_real_policies> unsigned_real;

struct number_class : annotate_position {};
const x3::rule<number_class, ast::Number> number = "a number";
// A unit may follow a number: `0.3 s`, `20 ms`, `100 Hz`.
const auto set_number = [](auto& ctx) {
  x3::_val(ctx).value = boost::fusion::at_c<0>(x3::_attr(ctx));
  const auto& unit = boost::fusion::at_c<1>(x3::_attr(ctx));
  x3::_val(ctx).unit = unit ? *unit : std::string();
};
struct time_unit_class;
const x3::rule<time_unit_class, std::string> time_unit = "a unit (s, ms or Hz)";
const auto time_unit_def =
    lexeme[(x3::string("ms") | x3::string("s") | x3::string("Hz")) >> !(alnum | '_')];
const auto number_def = mark_start >>
                        (lexeme[unsigned_real >> !(alpha | '_')] >> -time_unit)[set_number];

struct boolean_class : annotate_position {};
const x3::rule<boolean_class, ast::Boolean> boolean = "true or false";
const auto set_true = [](auto& ctx) { x3::_val(ctx).value = true; };
const auto set_false = [](auto& ctx) { x3::_val(ctx).value = false; };
const auto boolean_def = mark_start >> (keyword("true")[set_true] | keyword("false")[set_false]);

struct string_literal_class : annotate_position {};
const x3::rule<string_literal_class, ast::StringLiteral> string_literal = "a quoted string";
const auto set_string = [](auto& ctx) {
  x3::_val(ctx).text.assign(x3::_attr(ctx).begin(), x3::_attr(ctx).end());
  x3::_val(ctx).id_first = offset_of(ctx, x3::_attr(ctx).begin()) - 1;  // the opening quote
};
struct closing_quote_class;
const x3::rule<closing_quote_class> closing_quote =
    "the closing '\"' on the same line (a string cannot span lines)";
const auto closing_quote_def = lit('"');
const auto string_literal_def = lexeme['"' > raw[*(char_ - '"' - eol)][set_string] > closing_quote];

struct path_class : annotate_position {};
const x3::rule<path_class, ast::Path> path = "a name";
const auto add_part = [](auto& ctx) {
  if (x3::_val(ctx).parts.empty()) x3::_val(ctx).id_first = x3::_attr(ctx).id_first;
  x3::_val(ctx).parts.push_back(x3::_attr(ctx));
};
const auto path_def = identifier[add_part] >> *('.' > identifier[add_part]);

// A whole number in brackets: a vector's size (`real[3]`) or an element's index (`v[0]`).
struct element_count_class;
const x3::rule<element_count_class, unsigned> element_count = "a whole number";
const auto element_count_def = lexeme[x3::uint_ >> !(alnum | '_' | '.')];

struct type_name_class : annotate_position {};
const x3::rule<type_name_class, ast::TypeName> type_name = "a type (real, bool or int)";
const auto set_type = [](auto& ctx) {
  const ast::Identifier& name = boost::fusion::at_c<0>(x3::_attr(ctx));
  x3::_val(ctx).name = name.name;
  x3::_val(ctx).size = boost::fusion::at_c<1>(x3::_attr(ctx)).value_or(0u);
  x3::_val(ctx).id_first = name.id_first;
};
const auto type_name_def = (identifier >> -('[' > element_count > ']'))[set_type];

struct index_class : annotate_position {};
const x3::rule<index_class, ast::Index> index = "an element ('v[0]')";
const auto index_def = (path >> '[') > element_count > ']';

// ---------------------------------------------------------------------------------------------
// Expressions, lowest precedence first: if-then-else, or, and, not, comparison, + -, * / %,
// unary - +, ^ (right-associative), then calls, names, literals and parentheses.
//
// Every chain of one precedence level, `^` included, is a flat list (Expression::rest), so a
// million terms cost no recursion; lowering folds `^` from the right. Only real nesting
// recurses, and `nesting` bounds it.
// ---------------------------------------------------------------------------------------------
struct expression_class : annotate_position {};
struct and_expression_class : annotate_position {};
struct not_expression_class : annotate_position {};
struct not_operation_class : annotate_position {};
struct comparison_class : annotate_position {};
struct additive_class : annotate_position {};
struct multiplicative_class : annotate_position {};
struct unary_class : annotate_position {};
struct negation_class : annotate_position {};
struct power_class : annotate_position {};
struct exponent_class : annotate_position {};
struct primary_class : annotate_position {};
struct conditional_class : annotate_position {};
struct vector_literal_class : annotate_position {};
struct call_class : annotate_position {};
struct argument_class : annotate_position {};
struct arguments_class : annotate_position {};
struct or_operation_class : annotate_position {};
struct and_operation_class : annotate_position {};
struct comparison_operation_class : annotate_position {};
struct additive_operation_class : annotate_position {};
struct multiplicative_operation_class : annotate_position {};
struct power_operation_class : annotate_position {};
struct vector_items_class;
struct then_branch_class;
struct else_branch_class;

const x3::rule<expression_class, ast::Expression> expression = "an expression";
const x3::rule<and_expression_class, ast::Expression> and_expression = "an expression";
const x3::rule<not_expression_class, ast::Operand> not_expression = "an expression";
const x3::rule<not_operation_class, ast::Unary> not_operation = "an expression";
const x3::rule<comparison_class, ast::Expression> comparison = "an expression";
const x3::rule<additive_class, ast::Expression> additive = "an expression";
const x3::rule<multiplicative_class, ast::Expression> multiplicative = "an expression";
const x3::rule<unary_class, ast::Operand> unary = "an expression";
const x3::rule<negation_class, ast::Unary> negation = "an expression";
const x3::rule<power_class, ast::Expression> power = "an expression";
const x3::rule<exponent_class, ast::Operand> exponent = "an exponent";
const x3::rule<primary_class, ast::Operand> primary = "an expression";
const x3::rule<conditional_class, ast::Conditional> conditional = "an if-then-else expression";
const x3::rule<vector_literal_class, ast::VectorLiteral> vector_literal = "a vector ('[1, 2, 3]')";
const x3::rule<call_class, ast::Call> call = "a function call";
const x3::rule<argument_class, ast::Argument> argument = "an argument";
const x3::rule<arguments_class, std::vector<ast::Argument>> arguments = "an argument list";
const x3::rule<or_operation_class, ast::Operation> or_operation = "'or'";
const x3::rule<and_operation_class, ast::Operation> and_operation = "'and'";
const x3::rule<comparison_operation_class, ast::Operation> comparison_operation = "a comparison";
const x3::rule<additive_operation_class, ast::Operation> additive_operation = "'+' or '-'";
const x3::rule<multiplicative_operation_class, ast::Operation> multiplicative_operation = "'*'";
const x3::rule<power_operation_class, ast::Operation> power_operation = "'^'";
const x3::rule<vector_items_class, std::vector<ast::Expression>> vector_items =
    "the vector's items ('[a, b, c]': at least one)";
const x3::rule<then_branch_class, ast::Expression> then_branch =
    "'then' and the value when the condition holds ('if c then a else b')";
const x3::rule<else_branch_class, ast::Expression> else_branch =
    "'else' and the other branch ('if c then a else b': every 'if' has an 'else')";

const auto expression_def = and_expression >> *or_operation;
const auto or_operation_def = keyword_string("or") > not_expression;
const auto and_expression_def = not_expression >> *and_operation;
const auto and_operation_def = keyword_string("and") > not_expression;
const auto not_expression_def = not_operation | comparison;
const auto not_operation_def = nesting(keyword("not"))[keyword_string("not") > not_expression];
const auto comparison_def = additive >> -comparison_operation;
const auto comparison_operation_def =
    (x3::string("==") | x3::string("!=") | x3::string("<=") | x3::string(">=") | x3::string("<") |
     x3::string(">")) > additive;
const auto additive_def = multiplicative >> *additive_operation;
const auto additive_operation_def = (x3::string("+") | x3::string("-")) > multiplicative;
const auto multiplicative_def = unary >> *multiplicative_operation;
const auto multiplicative_operation_def =
    (x3::string("*") | x3::string("/") | x3::string("%")) > unary;
const auto unary_def = negation | power;
const auto negation_def = nesting(lit('-') | '+')[(x3::string("-") | x3::string("+")) > unary];
// `a ^ b ^ c` is the list [a, ^b, ^c]; a signed exponent takes the rest of the chain with it
// (`a ^ -b ^ c` is a ^ -(b ^ c)), as the negation's operand.
const auto power_def = primary >> *power_operation;
const auto power_operation_def = x3::string("^") > exponent;
const auto exponent_def = negation | primary;
// A keyword where an operand should be (an instance named `plant`, say) is reported as such,
// at the keyword, rather than as whatever the enclosing rule expected next.
struct not_a_name_class;
const x3::rule<not_a_name_class> not_a_name = "a name: this word is a keyword (docs/language.md)";
const auto not_a_name_def = !x3::eps;
const auto declaring_keyword =
    lexeme[(lit("module") | "system" | "input" | "output" | "signal" | "instance" | "plant" |
            "import" | "machine" | "fox" | "const") >>
           !(alnum | '_')];
// An element (`v[0]`) is tried before a plain name.
const auto primary_def = number | boolean | conditional | call | index | path |
                         nesting('(')['(' > expression > ')'] | vector_literal |
                         (&declaring_keyword > not_a_name);
const auto set_vector = [](auto& ctx) { x3::_val(ctx).items = x3::_attr(ctx); };
const auto vector_items_def = expression % ',';
const auto vector_literal_def = nesting('[')[mark_start >> ('[' > vector_items > ']')[set_vector]];
const auto then_branch_def = keyword("then") > expression;
const auto else_branch_def = keyword("else") > expression;
const auto conditional_def =
    nesting(keyword("if"))[keyword("if") > expression > then_branch > else_branch];
const auto call_def = (identifier >> '(') > nesting(x3::eps)[arguments] > ')';
const auto arguments_def = -(argument % ',');
// X3 neither undoes a failed alternative's partial attribute nor maps (name, value) onto the
// optional name reliably, so both forms set every member themselves.
const auto set_named_argument = [](auto& ctx) {
  x3::_val(ctx).name = boost::fusion::at_c<0>(x3::_attr(ctx));
  x3::_val(ctx).value = boost::fusion::at_c<1>(x3::_attr(ctx));
};
const auto set_positional_argument = [](auto& ctx) {
  x3::_val(ctx).name = boost::none;
  x3::_val(ctx).value = x3::_attr(ctx);
};
const auto argument_def = mark_start >>
                          ((identifier >> '=' >> !lit('=') >> expression)[set_named_argument] |
                           expression[set_positional_argument]);

// ---------------------------------------------------------------------------------------------
// Module bodies
// ---------------------------------------------------------------------------------------------
struct parameter_class : annotate_position {};
struct parameters_class : annotate_position {};
struct declaration_class : annotate_position {};
struct equation_class : annotate_position {};
struct instance_class : annotate_position {};
struct connections_class : annotate_position {};
struct plant_setting_class : annotate_position {};
struct plant_option_class : annotate_position {};
struct plant_class : annotate_position {};
struct plant_settings_class : annotate_position {};
struct statement_class : annotate_position {};
struct transition_class : annotate_position {};
struct transition_kind_class;
struct entry_action_class : annotate_position {};
struct entry_end_class;
struct state_item_class : annotate_position {};
struct machine_state_class : annotate_position {};
struct machine_class : annotate_position {};
struct machine_end_class;
struct machine_initial_class;
struct machine_states_class;
struct fox_in_class;
struct fox_input_list_class;
struct fox_items_class;
struct misspelt_inputs_class;
struct plant_settings_end_class;
struct fox_input_class : annotate_position {};
struct fox_inputs_class : annotate_position {};
struct fox_clause_class : annotate_position {};
struct fox_clause_kind_class;
struct fox_item_class : annotate_position {};
struct fox_class : annotate_position {};
struct fox_settings_class : annotate_position {};
struct fox_end_class;
struct state_end_class;
struct module_class : annotate_position {};
struct import_class : annotate_position {};
struct constant_class : annotate_position {};
struct item_class : annotate_position {};
struct file_class : annotate_position, report_syntax_error {};
struct statement_end_class;
struct module_end_class;
struct module_rate_class;
struct file_end_class;

const x3::rule<parameter_class, ast::Parameter> parameter = "a parameter";
const x3::rule<parameters_class, std::vector<ast::Parameter>> parameters = "a parameter list";
const x3::rule<declaration_class, ast::Declaration> declaration = "a declaration";
const x3::rule<equation_class, ast::Equation> equation = "an equation";
const x3::rule<instance_class, ast::Instance> instance = "an instance";
const x3::rule<connections_class, std::vector<ast::Argument>> connections = "a connection list";
const x3::rule<plant_setting_class, ast::PlantSetting> plant_setting = "a plant setting";
const x3::rule<plant_option_class, ast::PlantOption> plant_option =
    "an option (terrain = \"file.json\")";
const x3::rule<plant_settings_class, std::vector<ast::PlantSetting>> plant_settings = "'{' or ';'";
const x3::rule<plant_class, ast::Plant> plant = "a plant";
const x3::rule<statement_class, ast::Statement> statement = "a statement";
const x3::rule<transition_class, ast::Transition> transition = "a transition";
const x3::rule<transition_kind_class, std::string> transition_kind = "'when' or 'after'";
const x3::rule<entry_action_class, ast::EntryAction> entry_action = "an entry action";
const x3::rule<entry_end_class> entry_end = "an assignment or '}'";
const x3::rule<state_item_class, ast::StateItem> state_item = "a transition or an equation";
const x3::rule<machine_state_class, ast::MachineState> machine_state = "a state";
const x3::rule<machine_class, ast::Machine> machine = "a state machine";
const x3::rule<machine_end_class> machine_end = "'state' or '}'";
const x3::rule<machine_initial_class, ast::Identifier> machine_initial =
    "'initial' and the state the machine starts in ('machine m initial idle { ... }')";
const x3::rule<machine_states_class, std::vector<ast::MachineState>> machine_states =
    "a state ('state idle { ... }': a machine has at least one), or a declaration before the "
    "states";
const x3::rule<fox_in_class> fox_in = "'in' and the input's range ('x in [min, max] / resolution')";
const x3::rule<fox_input_list_class, std::vector<ast::FoxInput>> fox_input_list =
    "a FOX input ('x in [min, max] / resolution')";
const x3::rule<fox_items_class, std::vector<ast::FoxItem>> fox_items =
    "'inputs', 'gate', 'error' or 'hold' (a FOX unit needs at least 'inputs ...;')";
const x3::rule<misspelt_inputs_class> misspelt_inputs =
    "'inputs' (with an s): 'inputs x in [min, max] / resolution, ...;'";
const x3::rule<plant_settings_end_class> plant_settings_end =
    "a plant setting ('joint.q0 = 0.1;') or '}'";
const x3::rule<fox_input_class, ast::FoxInput> fox_input =
    "a FOX input ('x in [min, max] / resolution')";
const x3::rule<fox_inputs_class, ast::FoxInputs> fox_inputs = "'inputs'";
const x3::rule<fox_clause_kind_class, std::string> fox_clause_kind = "'gate', 'error' or 'hold'";
const x3::rule<fox_clause_class, ast::FoxClause> fox_clause = "a FOX clause";
const x3::rule<fox_item_class, ast::FoxItem> fox_item = "'inputs', 'gate', 'error' or 'hold'";
const x3::rule<fox_settings_class, std::vector<ast::Argument>> fox_settings = "FOX settings";
const x3::rule<fox_class, ast::Fox> fox = "a FOX unit";
const x3::rule<fox_end_class> fox_end = "'inputs', 'gate', 'error', 'hold' or '}'";
const x3::rule<state_end_class> state_end =
    "an equation, a transition ('-> state when ...'), 'entry { ... }', a nested 'machine' or '}'";
const x3::rule<module_class, ast::Module> module = "a module";
const x3::rule<import_class, ast::Import> import = "an import";
const x3::rule<constant_class, ast::Constant> constant = "a constant";
const x3::rule<item_class, ast::Item> item = "a module, system, constant or import";
const x3::rule<file_class, ast::File> file = "a DND file";
const x3::rule<statement_end_class> statement_end = "';'";
const x3::rule<module_end_class> module_end = "a statement or '}'";
const x3::rule<module_rate_class, ast::Number> module_rate = "a sample rate ('rate 100 Hz')";
const x3::rule<file_end_class> file_end = "'module', 'system', 'const' or 'import'";

const auto statement_end_def = lit(';');
const auto module_end_def = lit('}');
const auto file_end_def = eoi;

const auto parameter_def = identifier > -(':' > type_name) > -('=' > expression);
const auto parameters_def =
    ('(' > -(parameter % ',') > ')') | x3::attr(std::vector<ast::Parameter>());
const auto declaration_def = (keyword_string("input") | keyword_string("output") |
                              keyword_string("signal")) > identifier > -(':' > type_name) >
                             -('=' > expression) > statement_end;
const auto equation_def = path > -('[' > element_count > ']') > '=' > expression > statement_end;
const auto connections_def = '(' > arguments > ')';
const auto instance_def = keyword("instance") > identifier > '=' > identifier > connections >
                          -connections > statement_end;
const auto plant_setting_def = path > '=' > expression > statement_end;
const auto plant_settings_end_def = lit('}');
const auto plant_settings_def = ('{' > *plant_setting > plant_settings_end) |
                                (lit(';') >> x3::attr(std::vector<ast::PlantSetting>()));
const auto plant_option_def = identifier > '=' > string_literal;
const auto plant_def = keyword("plant") > identifier > '=' > identifier > '(' > string_literal >
                       *(',' > plant_option) > ')' > plant_settings;
const auto transition_kind_def = keyword_string("when") | keyword_string("after");
const auto transition_def = lit("->") > identifier > transition_kind > expression > statement_end;
// `entry` is a keyword only before '{', so a machine member may still be named entry.
const auto entry_end_def = lit('}');
const auto entry_action_def = (keyword_string("entry") >> '{') > *equation > entry_end;
const auto state_item_def =
    transition | entry_action | nesting(keyword("machine"))[machine] | equation;
const auto state_end_def = lit('}');
const auto machine_state_def = keyword("state") > identifier > '{' > *state_item > state_end;
const auto machine_end_def = lit('}');
const auto machine_initial_def = keyword("initial") > identifier;
const auto machine_states_def = +machine_state;
const auto machine_def = keyword("machine") > identifier > machine_initial > '{' > *declaration >
                         machine_states > machine_end;
const auto fox_in_def = keyword("in");
const auto fox_input_def =
    expression > fox_in > '[' > expression > ',' > expression > ']' > '/' > expression;
const auto fox_input_list_def = fox_input % ',';
const auto fox_inputs_def = keyword_string("inputs") > fox_input_list > statement_end;
const auto fox_clause_kind_def =
    keyword_string("gate") | keyword_string("error") | keyword_string("hold");
const auto fox_clause_def = fox_clause_kind > expression > statement_end;
// `input` (a declaration's keyword) where `inputs` belongs is named as the slip it is.
const auto misspelt_inputs_def = !x3::eps;
const auto fox_item_def = fox_inputs | fox_clause | (&keyword("input") > misspelt_inputs);
const auto fox_items_def = +fox_item;
const auto fox_settings_def = connections | x3::attr(std::vector<ast::Argument>());
const auto fox_end_def = lit('}');
const auto fox_def = keyword("fox") > identifier > fox_settings > '{' > fox_items > fox_end;
const auto statement_def = declaration | instance | plant | machine | fox | equation;
// `rate` is a keyword only between a module's parameters and its body.
const auto module_rate_def = keyword("rate") > number;
const auto module_def = (keyword_string("module") | keyword_string("system")) > identifier >
                        parameters > -module_rate > '{' > *statement > module_end;
const auto import_def = keyword("import") > string_literal > statement_end;
const auto constant_def = keyword("const") > identifier > -(':' > type_name) > '=' > expression
                          > statement_end;
const auto item_def = import | constant | module;
const auto file_def = *item > file_end;

BOOST_SPIRIT_DEFINE(comment, closing_quote, identifier, not_a_name, time_unit, number, boolean,
                    string_literal, path, element_count, type_name, index)
BOOST_SPIRIT_DEFINE(expression, or_operation, and_expression, and_operation, not_expression,
                    not_operation, comparison, comparison_operation, additive, additive_operation,
                    multiplicative, multiplicative_operation, unary, negation, power,
                    power_operation, exponent, primary, conditional, then_branch, else_branch,
                    vector_items, vector_literal, call, arguments, argument)
BOOST_SPIRIT_DEFINE(parameter, parameters, declaration, equation, connections, instance,
                    plant_setting, plant_settings, plant_settings_end, plant_option, plant,
                    transition_kind, transition, entry_end, entry_action, state_item, state_end,
                    machine_state, machine_end, machine_initial, machine_states, machine, fox_in,
                    fox_input, fox_input_list, fox_inputs, fox_clause_kind, fox_clause, fox_item,
                    fox_items, misspelt_inputs, fox_settings, fox_end, fox, statement, module_rate,
                    module, import, constant, item, file, statement_end, module_end, file_end)

}  // namespace dyson::compiler::parser::grammar
