// `dyson graph`'s diagram as the source writes it (compiler/graph/): each kind of block drawn as
// itself (tests/compiler/graph/teaching.dnd), instances collapsed or expanded by --depth, one
// module on its own, escaping of the source's text, no recursion over the source's nesting, and
// the examples' diagrams against committed goldens (DYSON_UPDATE_GOLDEN=1 rewrites them).
#include "compiler/graph/source_diagram.hpp"
#include "compiler/driver/compilation.hpp"
#include "compiler/graph/dot_writer.hpp"
#include "tests/compiler/small_stack.hpp"
#include "tests/support/dyson_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

namespace dyson::compiler::graph {
namespace {

namespace fs = std::filesystem;

struct Drawn {
  Diagram diagram;
  std::string errors;
};

Drawn draw(const std::string& file, int depth, const std::string& module = "") {
  fs::current_path(DYSON_SOURCE_DIR);
  Compilation c({default_library_path(), ""});
  Drawn out;
  if (c.load(file) && c.check()) {
    const ir::Module* root = nullptr;
    if (!module.empty()) {
      root = c.program().find(module);
    } else {
      for (const auto& m : c.program().modules) {
        if (m->is_system) root = m.get();
      }
    }
    if (root) out.diagram = source_diagram(c.files(), c.program(), *root, {depth});
  }
  for (const auto& d : c.diagnostics().all()) out.errors += format_diagnostic(d) + "\n";
  return out;
}

const Node* find(const Diagram& d, NodeKind kind, const std::string& label) {
  for (const auto& n : d.nodes) {
    if (n.kind == kind && n.label == label) return &n;
  }
  return nullptr;
}

int index_of(const Diagram& d, const Node* n) {
  return n ? static_cast<int>(n - d.nodes.data()) : -1;
}

std::vector<const Edge*> into(const Diagram& d, int node, const std::string& port = "*") {
  std::vector<const Edge*> out;
  for (const auto& e : d.edges) {
    if (e.to == node && e.to_cluster < 0 && (port == "*" || e.to_port == port)) out.push_back(&e);
  }
  return out;
}

const Node& from(const Diagram& d, const Edge* e) {
  return d.nodes[static_cast<std::size_t>(e->from)];
}

constexpr const char* kTeaching = "tests/compiler/graph/teaching.dnd";

TEST(SourceDiagram, EachBlockIsDrawnAsWritten) {
  const auto [d, errors] = draw(kTeaching, 0);
  ASSERT_TRUE(errors.empty()) << errors;
  // lookup as a table, rising as an edge block, a comparison with its constant side, pi and a
  // file constant by name, hold and integrate with their constant arguments.
  EXPECT_TRUE(find(d, NodeKind::lookup, "lookup\n3 points"));
  EXPECT_TRUE(find(d, NodeKind::comparison, "> 0.5"));
  EXPECT_TRUE(find(d, NodeKind::gain, "\u00d7 180 / pi"));
  EXPECT_TRUE(find(d, NodeKind::constant, "limit"));
  EXPECT_TRUE(find(d, NodeKind::integrator, "\u222b\ninit = 0"));
  const int rising = index_of(d, find(d, NodeKind::edge, "rising"));
  ASSERT_GE(rising, 0);
  ASSERT_EQ(into(d, rising).size(), 1u);
  EXPECT_EQ(from(d, into(d, rising)[0]).label, "up");
  const int hold = index_of(d, find(d, NodeKind::hold, "hold\ninit = 0"));
  ASSERT_GE(hold, 0);
  bool when_started = false;
  for (const Edge* e : into(d, hold)) {
    when_started |=
        e->kind == EdgeKind::control && e->label == "when" && from(d, e).label == "started";
  }
  EXPECT_TRUE(when_started);
  // The instance as one block, with its parameters as written and a port per input and output.
  const Node* pd = find(d, NodeKind::instance, "pd: LLJC\ngain = gain, damping = 2");
  ASSERT_TRUE(pd);
  ASSERT_EQ(pd->inputs.size(), 3u);
  EXPECT_EQ(pd->inputs[1].label, "pos");
  ASSERT_EQ(pd->outputs.size(), 1u);
  EXPECT_EQ(pd->outputs[0].label, "force");
  EXPECT_EQ(into(d, index_of(d, pd)).size(), 3u);
}

// `arm.hinge.torque = if mode.balance then pd.force + ff.y else pump.y`: a switch whose control
// input is the machine's state, a sum of the two blocks' outputs, into the plant's actuator.
TEST(SourceDiagram, AnActuatorDrivenByASwitchOfASum) {
  const auto [d, errors] = draw(kTeaching, 0);
  ASSERT_TRUE(errors.empty()) << errors;
  const Node* plant = nullptr;
  for (const auto& n : d.nodes) {
    if (n.kind == NodeKind::plant) plant = &n;
  }
  ASSERT_TRUE(plant);
  ASSERT_EQ(plant->inputs.size(), 1u);
  EXPECT_EQ(plant->inputs[0].label, "hinge.torque");
  std::set<std::string> sensors;
  for (const auto& p : plant->outputs) sensors.insert(p.label);
  EXPECT_EQ(sensors, (std::set<std::string>{"hinge.pos", "hinge.vel"}));
  const auto torque = into(d, index_of(d, plant), plant->inputs[0].id);
  ASSERT_EQ(torque.size(), 1u);
  const int select = torque[0]->from;
  ASSERT_EQ(d.nodes[static_cast<std::size_t>(select)].kind, NodeKind::select);
  std::map<std::string, const Edge*> roles;
  for (const Edge* e : into(d, select)) roles[e->label] = e;
  ASSERT_EQ(roles.size(), 3u);
  EXPECT_EQ(roles["if"]->kind, EdgeKind::control);
  EXPECT_EQ(from(d, roles["if"]).kind, NodeKind::state);
  EXPECT_EQ(from(d, roles["if"]).label, "balance");
  EXPECT_EQ(from(d, roles["else"]).label, "pump: Pump\nk = 4");
  const Node& sum = from(d, roles["then"]);
  ASSERT_EQ(sum.kind, NodeKind::sum);
  std::set<std::string> terms;
  for (const Edge* e : into(d, roles["then"]->from)) {
    terms.insert(from(d, e).label.substr(0, from(d, e).label.find('\n')) + ":" + e->from_port +
                 ":" + e->label);
  }
  EXPECT_EQ(terms, (std::set<std::string>{"pd: LLJC:o0:+", "fox ff:y:+"}));
}

// The FOX unit has an edge into every input, its gate and its error; its output is read.
TEST(SourceDiagram, AFoxUnitHasItsInputsGateAndErrorWiredIn) {
  const auto [d, errors] = draw(kTeaching, 0);
  ASSERT_TRUE(errors.empty()) << errors;
  const Node* fox = nullptr;
  for (const auto& n : d.nodes) {
    if (n.kind == NodeKind::fox) fox = &n;
  }
  ASSERT_TRUE(fox);
  EXPECT_EQ(fox->label.substr(0, fox->label.find('\n')), "fox ff");
  ASSERT_EQ(fox->inputs.size(), 4u);
  EXPECT_EQ(fox->inputs[0].label, "in [-1, 1] / 20");
  const int f = index_of(d, fox);
  EXPECT_EQ(from(d, into(d, f, "i0").at(0)).label, "theta");
  EXPECT_EQ(from(d, into(d, f, "i1").at(0)).label, "omega");
  ASSERT_EQ(into(d, f, "gate").size(), 1u);
  EXPECT_EQ(into(d, f, "gate")[0]->kind, EdgeKind::control);
  EXPECT_EQ(from(d, into(d, f, "gate")[0]).label, "balance");
  ASSERT_EQ(into(d, f, "error").size(), 1u);
  EXPECT_EQ(into(d, f, "error")[0]->kind, EdgeKind::error);
  EXPECT_EQ(from(d, into(d, f, "error")[0]).kind, NodeKind::sum);
  bool read = false;
  for (const auto& e : d.edges) read |= e.from == f && e.from_port == "y";
  EXPECT_TRUE(read);
}

// A machine is its state diagram: its states, its outputs and its transitions with their guards
// as written; none of the signals the compiler lowers it into; what it reads, wired to it.
TEST(SourceDiagram, AMachineIsItsStatesWithItsInternalsHidden) {
  const auto [d, errors] = draw(kTeaching, 0);
  ASSERT_TRUE(errors.empty()) << errors;
  std::set<std::string> labels;
  for (const auto& n : d.nodes) labels.insert(n.label);
  for (const char* internal : {"mode.next", "mode.state", "mode.active", "mode.entered"}) {
    EXPECT_FALSE(labels.count(internal)) << internal;
  }
  for (const auto& n : d.nodes) {
    EXPECT_EQ(n.label.find("held("), std::string::npos) << n.label;
  }
  EXPECT_TRUE(find(d, NodeKind::signal, "mode.pushing"));
  std::set<std::string> guards;
  for (const auto& e : d.edges) {
    if (e.kind == EdgeKind::transition && !e.label.empty()) guards.insert(e.label);
  }
  EXPECT_EQ(guards, (std::set<std::string>{"when up", "when theta < 0.2 and omega < 0"}));
  std::set<std::string> read;
  for (const auto& e : d.edges) {
    if (e.to_cluster >= 0) read.insert(from(d, &e).label);
  }
  EXPECT_EQ(read, (std::set<std::string>{"up", "theta", "omega"}));
}

// --depth 1 draws the instances as clusters with their module inside; --depth 0 as blocks.
TEST(SourceDiagram, DepthExpandsInstancesIntoClusters) {
  const auto [d, errors] = draw(kTeaching, 1);
  ASSERT_TRUE(errors.empty()) << errors;
  for (const auto& n : d.nodes) EXPECT_NE(n.kind, NodeKind::instance) << n.label;
  int pd = -1;
  for (std::size_t k = 0; k < d.clusters.size(); ++k) {
    if (d.clusters[k].label == "pd: LLJC\ngain = gain, damping = 2") pd = static_cast<int>(k);
  }
  ASSERT_GE(pd, 0);
  std::set<std::string> inside;
  for (const auto& n : d.nodes) {
    if (n.cluster == pd) inside.insert(n.label);
  }
  for (const char* name : {"ref", "pos", "vel", "force", "\u00d7 gain", "\u00d7 damping"}) {
    EXPECT_TRUE(inside.count(name)) << name;
  }
  // The parent's wires end at the cluster's input nodes.
  const int pos = index_of(d, find(d, NodeKind::input, "pos"));
  ASSERT_EQ(into(d, pos).size(), 1u);
  EXPECT_EQ(from(d, into(d, pos)[0]).label, "theta");
  const auto [flat, e0] = draw(kTeaching, 0);
  for (const auto& c : flat.clusters) EXPECT_NE(c.kind, ClusterKind::instance) << c.label;
}

TEST(SourceDiagram, OneModuleOnItsOwn) {
  const auto [d, errors] = draw(kTeaching, 0, "Pump");
  ASSERT_TRUE(errors.empty()) << errors;
  EXPECT_EQ(d.title, "module Pump (tests/compiler/graph/teaching.dnd)");
  const int gain = index_of(d, find(d, NodeKind::gain, "\u00d7 k"));
  ASSERT_GE(gain, 0);
  EXPECT_EQ(from(d, into(d, gain).at(0)).label, "x");
  EXPECT_TRUE(find(d, NodeKind::output, "y"));
}

// The modules of a file without a system (the block library), each in a cluster of its own
// with its ports and blocks inside: what a file of modules is drawn as.
TEST(SourceDiagram, AFileOfModulesIsDrawnModuleByModule) {
  fs::current_path(DYSON_SOURCE_DIR);
  Compilation c({default_library_path(), ""});
  ASSERT_TRUE(c.load("lib/blocks.dnd") && c.check());
  const auto dot = c.source_graph("", {0}, {});
  std::string errors;
  for (const auto& d : c.diagnostics().all()) errors += format_diagnostic(d) + "\n";
  ASSERT_TRUE(dot.has_value()) << errors;
  EXPECT_TRUE(errors.empty()) << errors;
  EXPECT_NE(dot->find("label=\"modules of lib/blocks.dnd\""), std::string::npos) << *dot;
  // Each top-level cluster (indented by two spaces) up to its closing brace.
  std::vector<std::string> names;
  std::map<std::string, std::string> body;
  const std::regex cluster("\n  subgraph cluster_[0-9]+ \\{\n    label=\"module ([A-Za-z]+)\"");
  for (auto it = std::sregex_iterator(dot->begin(), dot->end(), cluster);
       it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1].str();
    const auto start = static_cast<std::size_t>(it->position(0));
    names.push_back(name);
    body[name] = dot->substr(start, dot->find("\n  }\n", start) - start);
  }
  std::sort(names.begin(), names.end());  // the order drawn: the next test
  EXPECT_EQ(names, (std::vector<std::string>{"DeadZone", "Hysteresis", "Lag", "Limiter", "PID",
                                             "RateLimiter"}));
  const auto port = [](const std::string& kind, const std::string& name) {
    return "shape=cds, style=filled, fillcolor=\"" +
           std::string(kind == "in" ? "#dbe9f7" : "#d6ead0") + "\", label=\"" + name + "\"";
  };
  for (const char* in : {"ref", "y"})
    EXPECT_NE(body["PID"].find(port("in", in)), std::string::npos);
  EXPECT_NE(body["PID"].find(port("out", "u")), std::string::npos) << body["PID"];
  EXPECT_NE(body["Lag"].find(port("in", "u")), std::string::npos) << body["Lag"];
  EXPECT_NE(body["Lag"].find("label=\"\u222b"), std::string::npos)
      << body["Lag"];                                                 // its integrator
  EXPECT_EQ(body["Lag"].find(port("in", "ref")), std::string::npos);  // PID's, not Lag's

  // --module still draws one module alone; a file of nothing to draw is an error.
  const auto pid = c.source_graph("PID", {0}, {});
  ASSERT_TRUE(pid.has_value());
  EXPECT_EQ(pid->find("module Lag"), std::string::npos);
  test_support::WorkDirectory work;
  std::ofstream(work.file("empty.dnd")) << "const g = 9.81;\n";
  Compilation empty({default_library_path(), ""});
  ASSERT_TRUE(empty.load(work.file("empty.dnd")) && empty.check());
  EXPECT_FALSE(empty.source_graph("", {0}, {}).has_value());
  ASSERT_EQ(empty.diagnostics().all().size(), 1u);
  EXPECT_NE(empty.diagnostics().all()[0].message.find("has no system and no module"),
            std::string::npos);
}

// `dyson graph` of a file of modules: exit status 0, no diagnostic, and a picture with every
// module, top-down in the order written (the error it gave before, "a simulator needs one
// 'system'", was of no use).
TEST(SourceDiagram, TheGraphCommandDrawsAFileOfModules) {
  test_support::WorkDirectory work;
  const fs::path svg = work.file("blocks.svg");
  const fs::path err = work.file("stderr.txt");
  const std::string command =
      "cd " + test_support::shell_quote(DYSON_SOURCE_DIR) + " && " +
      test_support::shell_quote(DYSON_EXECUTABLE) + " graph lib/blocks.dnd -o " +
      test_support::shell_quote(svg.string()) + " 2> " + test_support::shell_quote(err.string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command << "\n" << test_support::read_text(err);
  EXPECT_EQ(test_support::read_text(err), "");
  const std::string picture = test_support::read_text(svg);
  double above = -1e9;
  for (const char* name : {"Lag", "PID", "Limiter", "RateLimiter", "DeadZone", "Hysteresis"}) {
    std::smatch title;
    ASSERT_TRUE(std::regex_search(
        picture, title,
        std::regex("<text[^>]* y=\"([-0-9.]+)\"[^>]*>module " + std::string(name) + "</text>")))
        << name;
    const double y = std::stod(title[1].str());
    EXPECT_GT(y, above) << name << " is not below the module before it";
    above = y;
  }
}

// Labels from the source (a plant's path, expressions) are data: quotes, backslashes, HTML
// characters and line breaks are escaped, and Graphviz draws the result.
TEST(DotWriter, EscapesTextFromTheSource) {
  Diagram d;
  d.title = "system \"S\" \\ <x>";
  Node plain;
  plain.kind = NodeKind::constant;
  plain.label = "a\"b\\c\nd";
  d.add(plain);
  Node table;
  table.kind = NodeKind::plant;
  table.label = "plant p\n<b>&\"x.urdf\"";
  table.inputs.push_back({"a0", "j<1>.torque"});
  d.add(table);
  d.edges.push_back({0, 1, "", "a0", "\"", EdgeKind::signal});
  const std::string dot = write_dot(d);
  EXPECT_NE(dot.find("label=\"a\\\"b\\\\c\\nd\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("plant p<BR/>&lt;b&gt;&amp;&quot;x.urdf&quot;"), std::string::npos) << dot;
  EXPECT_NE(dot.find("j&lt;1&gt;.torque"), std::string::npos) << dot;
  EXPECT_NE(dot.find("label=\"\\\"\""), std::string::npos) << dot;
  test_support::WorkDirectory work;
  std::ofstream(work.file("escaped.dot")) << dot;
  const std::string command = "dot -Tsvg " + test_support::shell_quote(work.file("escaped.dot")) +
                              " -o " + test_support::shell_quote(work.file("escaped.svg"));
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

// Instances nest as deeply as the source writes them: the drawing queues them and the writer
// nests its clusters without recursion, on a small stack.
TEST(SourceDiagram, DeeplyNestedInstancesOnASmallStack) {
  constexpr int kLevels = 400;
  std::string text;
  for (int i = 0; i < kLevels; ++i) {
    text += "module M" + std::to_string(i) + " {\n  input u: real;\n  output y: real;\n";
    text += i + 1 < kLevels
                ? "  instance inner = M" + std::to_string(i + 1) + "(u = u);\n  y = inner.y + 1;\n"
                : "  y = 2 * u;\n";
    text += "}\n";
  }
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "source_diagram";
  fs::create_directories(dir);
  std::ofstream(dir / "nested.dnd") << text;
  std::string dot, errors;
  testing::on_small_stack(testing::kSmallStack, [&] {
    Compilation c({default_library_path(), ""});
    if (c.load(dir / "nested.dnd") && c.check()) dot = c.source_graph("M0", {-1}, {}).value_or("");
    for (const auto& d : c.diagnostics().all()) errors += format_diagnostic(d) + "\n";
  });
  ASSERT_TRUE(errors.empty()) << errors;
  EXPECT_NE(dot.find("subgraph cluster_" + std::to_string(kLevels - 2) + " {"), std::string::npos);
  EXPECT_NE(dot.find("label=\"\u00d7 2\""), std::string::npos);
}

// The examples' diagrams (default depth), against tests/compiler/graph/golden/NAME.dot.
class GraphGolden : public ::testing::TestWithParam<const char*> {};

TEST_P(GraphGolden, MatchesTheCommittedDiagram) {
  const std::string file = GetParam();
  fs::current_path(DYSON_SOURCE_DIR);
  Compilation c({default_library_path(), ""});
  ASSERT_TRUE(c.load(file) && c.check());
  const auto dot = c.source_graph("", {0}, {});
  ASSERT_TRUE(dot.has_value());
  const fs::path golden = fs::path(DYSON_SOURCE_DIR) / "tests/compiler/graph/golden" /
                          (fs::path(file).stem().string() + ".dot");
  if (const char* update = std::getenv("DYSON_UPDATE_GOLDEN"); update && *update == '1') {
    std::ofstream(golden, std::ios::binary) << *dot;
    std::cout << "updated " << golden << "\n";
    return;
  }
  EXPECT_EQ(*dot, test_support::read_text(golden))
      << "the diagram of " << file << " changed; if on purpose, rerun with DYSON_UPDATE_GOLDEN=1 "
      << "and review the diff";
}

INSTANTIATE_TEST_SUITE_P(Examples, GraphGolden,
                         ::testing::Values("examples/pendulum/pendulum.dnd",
                                           "examples/cartpole/cartpole.dnd",
                                           "examples/hopper/hopper.dnd", "examples/biped/biped.dnd",
                                           "tests/compiler/graph/teaching.dnd"),
                         [](const auto& param_info) {
                           return fs::path(param_info.param).stem().string();
                         });

// Drawn by Graphviz, the hopper's whole diagram (every level) names every block of its source:
// each instance, signal, port, machine, state and FOX unit.
TEST(SourceDiagram, TheHoppersPictureNamesEveryBlockOfItsSource) {
  test_support::WorkDirectory work;
  const fs::path svg = work.file("hopper.svg");
  const std::string command = "cd " + test_support::shell_quote(DYSON_SOURCE_DIR) + " && " +
                              test_support::shell_quote(DYSON_EXECUTABLE) +
                              " graph examples/hopper/hopper.dnd --depth -1 -o " +
                              test_support::shell_quote(svg.string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string picture = test_support::read_text(svg);
  std::set<std::string> texts;
  const std::regex text_element("<text[^>]*>([^<]*)</text>");
  for (auto it = std::sregex_iterator(picture.begin(), picture.end(), text_element);
       it != std::sregex_iterator(); ++it) {
    texts.insert((*it)[1].str());
  }
  const std::string source = std::regex_replace(
      test_support::read_text(fs::path(DYSON_SOURCE_DIR) / "examples/hopper/hopper.dnd"),
      std::regex("//[^\n]*"), "");
  const std::regex named(
      "\\b(?:instance|fox|machine|state|signal|output|input)\\s+([A-Za-z_][A-Za-z0-9_]*)");
  int names = 0;
  for (auto it = std::sregex_iterator(source.begin(), source.end(), named);
       it != std::sregex_iterator(); ++it, ++names) {
    const std::string name = (*it)[1].str();
    const std::regex word("(^|[^A-Za-z0-9_])" + name + "([^A-Za-z0-9_]|$)");
    bool shown = false;
    for (const auto& t : texts) shown |= std::regex_search(t, word);
    EXPECT_TRUE(shown) << "'" << name << "' is not in the picture";
  }
  EXPECT_GT(names, 80);
}

}  // namespace
}  // namespace dyson::compiler::graph
