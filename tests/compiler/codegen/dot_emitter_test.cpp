// The block diagram of the default example: one cluster per instance, edges along the data
// flow, the plant with its sensors and its actuator.
#include "compiler/driver/compilation.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace {

std::string graph_of(const std::string& file) {
  std::filesystem::current_path(DYSON_SOURCE_DIR);
  dyson::compiler::Compilation c({dyson::compiler::default_library_path(), ""});
  EXPECT_TRUE(c.load(file) && c.check());
  auto network = c.network();
  EXPECT_TRUE(network.has_value());
  return network ? c.emit_graph(*network) : "";
}

// Shows each instance as a cluster and every read as an edge, in the direction data flows.
TEST(DotEmitter, PendulumHasInstanceClusterPlantAndDataFlowEdges) {
  const std::string dot = graph_of("examples/pendulum/pendulum.dnd");
  EXPECT_NE(dot.find("subgraph \"cluster_hold.\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("label=\"hold: LLJC\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("plant [shape=box3d"), std::string::npos) << dot;
  // theta (signal 0) feeds hold.pos; the plant feeds theta; hold.force drives the plant.
  EXPECT_NE(dot.find("s0 -> s4;"), std::string::npos) << dot;
  EXPECT_NE(dot.find("plant -> s0"), std::string::npos) << dot;
  EXPECT_NE(dot.find("s6 -> plant [color=\"#3c8d2f\", label=\"hinge.torque\""), std::string::npos)
      << dot;
  EXPECT_NE(dot.find("force\\n= hold.gain * (hold.ref - hold.pos)"), std::string::npos) << dot;
}

// Nested instances are nested clusters.
TEST(DotEmitter, NestedInstancesAreNestedClusters) {
  const std::string dot = graph_of("tests/compiler/golden/nested_instances.dnd");
  const auto outer = dot.find("subgraph \"cluster_amp.\"");
  const auto inner = dot.find("subgraph \"cluster_amp.first.\"");
  ASSERT_NE(outer, std::string::npos) << dot;
  ASSERT_NE(inner, std::string::npos) << dot;
  EXPECT_LT(outer, inner);
  EXPECT_NE(dot.find("label=\"amp.first: Gain\""), std::string::npos) << dot;
}

// Integrators show what they integrate, with the derivative's inputs dashed.
TEST(DotEmitter, IntegratorsShowTheirDerivative) {
  const std::string dot = graph_of("tests/compiler/golden/harmonic_oscillator.dnd");
  EXPECT_NE(dot.find("x\\n= integrate(v)"), std::string::npos) << dot;
  EXPECT_NE(dot.find("label=\"d/dt\""), std::string::npos) << dot;
}

// A state machine is drawn as a state diagram in its own cluster: its states (the initial one
// doubled and pointed at), its transitions labelled with their guards as written, its signals;
// a nested machine inside its parent's cluster, tied to the state it runs in.
TEST(DotEmitter, MachinesAreStateDiagrams) {
  const std::string dot = graph_of("tests/compiler/golden/nested_machine.dnd");
  const auto gait = dot.find("subgraph \"cluster_gait\"");
  const auto stride = dot.find("subgraph \"cluster_stride\"");
  ASSERT_NE(gait, std::string::npos) << dot;
  ASSERT_NE(stride, std::string::npos) << dot;
  EXPECT_LT(gait, stride);
  EXPECT_NE(dot.find("m0_0 [shape=ellipse, style=filled, fillcolor=\"#fff3d6\", label=\"stand\", "
                     "peripheries=2]"),
            std::string::npos)
      << dot;
  EXPECT_NE(dot.find("m0_start -> m0_0"), std::string::npos) << dot;
  EXPECT_NE(dot.find("m0_0 -> m0_1 [label=\"when time > level\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("m0_1 -> m0_0 [label=\"after 2 s\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("m1_1 -> m1_0 [label=\"after 0.4 s\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("m0_1 -> m1_start [style=dotted"), std::string::npos) << dot;
  // The machine's signals sit in its cluster: stride.swing after the stride cluster opens.
  EXPECT_GT(dot.find("stride.swing\\n="), stride) << dot;
}

}  // namespace
