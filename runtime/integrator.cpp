#include "runtime/integrator.hpp"

namespace dyson::runtime {

Rk4Integrator::Rk4Integrator(OdeSystem& system)
    : system_(system),
      k1_(system.size()),
      k2_(system.size()),
      k3_(system.size()),
      k4_(system.size()),
      stage_(system.size()) {}

void Rk4Integrator::reset(double /*t0*/, const double* /*x0*/) {
  // A one-step method keeps no history between steps.
}

void Rk4Integrator::advance(double t0, double t1, double* x, const double* dxdt_t0) {
  const std::size_t n = k1_.size();
  const double h = t1 - t0;
  const double half = 0.5 * h;
  const double tm = t0 + half;

  // k1 = f(t0, x), unless the caller already has it.
  const double* k1 = dxdt_t0;
  if (k1 == nullptr) {
    system_.rhs(t0, x, k1_.data());
    k1 = k1_.data();
  }
  // k2 = f(t0 + h/2, x + h/2 k1)
  for (std::size_t i = 0; i < n; ++i) stage_[i] = x[i] + half * k1[i];
  system_.rhs(tm, stage_.data(), k2_.data());
  // k3 = f(t0 + h/2, x + h/2 k2)
  for (std::size_t i = 0; i < n; ++i) stage_[i] = x[i] + half * k2_[i];
  system_.rhs(tm, stage_.data(), k3_.data());
  // k4 = f(t1, x + h k3); t1 rather than t0 + h so that the last stage sits on the output time.
  for (std::size_t i = 0; i < n; ++i) stage_[i] = x[i] + h * k3_[i];
  system_.rhs(t1, stage_.data(), k4_.data());
  // x(t1) = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
  const double sixth = h / 6.0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += sixth * (k1[i] + 2.0 * (k2_[i] + k3_[i]) + k4_[i]);
  }
}

}  // namespace dyson::runtime
