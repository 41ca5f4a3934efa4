#include "runtime/solver/integrator.hpp"

#include <fmt/format.h>

#include "runtime/run_error.hpp"
#include "runtime/solver/cvode_integrator.hpp"

namespace dyson::runtime::solver {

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

StepEnd Rk4Integrator::advance(double t0, double t1, double* x, const double* dxdt_t0) {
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
  return {t1, false};
}

SemiImplicitEulerIntegrator::SemiImplicitEulerIntegrator(OdeSystem& system)
    : system_(system), mechanics_(system.mechanics()), dxdt_(system.size()), dqdt_(mechanics_.nq) {}

void SemiImplicitEulerIntegrator::reset(double /*t0*/, const double* /*x0*/) {}

StepEnd SemiImplicitEulerIntegrator::advance(double t0, double t1, double* x,
                                             const double* dxdt_t0) {
  const double h = t1 - t0;
  const double* f = dxdt_t0;
  if (f == nullptr) {
    system_.rhs(t0, x, dxdt_.data());
    f = dxdt_.data();
  }
  const std::size_t q_begin = mechanics_.q_offset;
  const std::size_t q_end = q_begin + mechanics_.nq;
  // Explicit Euler for everything but q, so v1 = v0 + h a(q0, v0).
  for (std::size_t i = 0; i < dxdt_.size(); ++i) {
    if (i < q_begin || i >= q_end) x[i] += h * f[i];
  }
  // q1 = q0 + h qdot(q0, v1).
  if (mechanics_.nq > 0) {
    double* q = x + q_begin;
    system_.position_derivative(q, q + mechanics_.nq, dqdt_.data());
    for (std::size_t i = 0; i < mechanics_.nq; ++i) q[i] += h * dqdt_[i];
  }
  return {t1, false};
}

std::string_view solver_name(SolverKind kind) {
  switch (kind) {
    case SolverKind::rk4: return "rk4";
    case SolverKind::euler: return "euler";
    case SolverKind::cvode_bdf: return "cvode-bdf";
    case SolverKind::cvode_adams: return "cvode-adams";
  }
  return "?";
}

SolverKind parse_solver(std::string_view name) {
  for (SolverKind kind :
       {SolverKind::rk4, SolverKind::euler, SolverKind::cvode_bdf, SolverKind::cvode_adams}) {
    if (name == solver_name(kind)) return kind;
  }
  throw RunError(
      fmt::format("--solver {}: unknown solver (rk4, euler, cvode-bdf, cvode-adams)", name));
}

std::unique_ptr<Integrator> make_integrator(OdeSystem& system, const SolverSettings& settings) {
  switch (settings.kind) {
    case SolverKind::rk4: return std::make_unique<Rk4Integrator>(system);
    case SolverKind::euler: return std::make_unique<SemiImplicitEulerIntegrator>(system);
    case SolverKind::cvode_bdf:
    case SolverKind::cvode_adams: return std::make_unique<CvodeIntegrator>(system, settings);
  }
  throw RunError("unknown solver");
}

}  // namespace dyson::runtime::solver
