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

}  // namespace
