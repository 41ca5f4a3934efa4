// The ground's contact constants (thesis table 7.1, figure 7.1): a normal and a planar
// spring-damper between the point of first contact and the body point, and static and kinetic
// Coulomb friction. The defaults are table 7.1's values.
#pragma once

namespace dyson::dynamics {

struct ContactParameters {
  double normal_stiffness = 10000.0;  // k_n, N/m
  double normal_damping = 250.0;      // d_n, Ns/m
  double planar_stiffness = 0.0;      // k_p, N/m (0: sticking is purely viscous)
  double planar_damping = 250.0;      // d_p, Ns/m
  double static_friction = 2.5;       // mu_s
  double kinetic_friction = 1.8;      // mu_k (<= mu_s)
};

}  // namespace dyson::dynamics
