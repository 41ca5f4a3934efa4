// A simulator built the way `dyson build` links one, with a hand-written network in place of
// generated code: for simulator_main_test.
#include "tests/runtime/test_networks.hpp"

std::unique_ptr<dyson::runtime::Network> dyson_make_network() {
  return std::make_unique<dyson::runtime::testing::HarmonicOscillator>();
}
