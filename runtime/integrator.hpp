// Time integration of the simulator's state equation, behind a narrow seam (STYLE.md, convention
// 7): classic RK4 now; SUNDIALS CVODE can implement the same `Integrator` later.
#pragma once

#include <cstddef>
#include <vector>

namespace dyson::runtime {

// The right-hand side dx/dt = f(t, x) of an ODE of fixed size.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual std::size_t size() const = 0;
  // Writes f(t, x) into dxdt; both arrays hold size() values. Must not allocate.
  virtual void rhs(double t, const double* x, double* dxdt) = 0;
};

// Advances the state between consecutive output times of a fixed grid. A one-step method (RK4)
// takes exactly one step per call; an adaptive solver (CVODE) may take as many internal steps as
// its tolerances need and return at t1 (CV_NORMAL). `reset` is where CVODE would re-initialise.
class Integrator {
 public:
  virtual ~Integrator() = default;
  // Called before the first `advance` of a run, and whenever the state jumps.
  virtual void reset(double t0, const double* x0) = 0;
  // Advances x in place from t0 to t1 > t0. `dxdt_t0` is f(t0, x) if the caller has already
  // computed it (the simulator has: it evaluates the network at each step's start to log its
  // signals), or nullptr; a method that can use it saves one evaluation of f per step.
  virtual void advance(double t0, double t1, double* x, const double* dxdt_t0) = 0;
};

// The classic fourth-order Runge-Kutta method (Hairer, Norsett & Wanner, Solving ODEs I, table
// 1.2, "the" Runge-Kutta method): four evaluations per step, global error O(h^4). All scratch is
// allocated here, so `advance` allocates nothing.
class Rk4Integrator final : public Integrator {
 public:
  explicit Rk4Integrator(OdeSystem& system);

  void reset(double t0, const double* x0) override;
  void advance(double t0, double t1, double* x, const double* dxdt_t0) override;

 private:
  OdeSystem& system_;
  std::vector<double> k1_, k2_, k3_, k4_, stage_;
};

}  // namespace dyson::runtime
