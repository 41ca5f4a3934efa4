// Models shared by the benchmarks (aba_bench, dynamics_bench), as URDF text.
#pragma once

#include <string>

namespace dyson::bench {

// A 7-DOF arm: alternating y/x hinges, 0.3 m links, inertias like uniform rods.
std::string seven_link_urdf();

}  // namespace dyson::bench
