// Time integration of the simulator's state equation, behind a narrow seam (STYLE.md, convention
// 7): the fixed-step RK4 and semi-implicit Euler here, SUNDIALS CVODE in cvode_integrator.hpp.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace dyson::runtime::solver {

// The right-hand side dx/dt = f(t, x) of an ODE of fixed size, with what some methods need
// besides: event functions (CVODE's root finding) and the mechanical layout (semi-implicit Euler).
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual std::size_t size() const = 0;
  // Writes f(t, x) into dxdt; both arrays hold size() values. Must not allocate.
  virtual void rhs(double t, const double* x, double* dxdt) = 0;

  // Event functions g(t, x): a variable-step solver stops where one of them changes sign.
  virtual std::size_t num_roots() const { return 0; }
  virtual void roots(double t, const double* x, double* g) {
    static_cast<void>(t);
    static_cast<void>(x);
    static_cast<void>(g);
  }

  // Where x holds a mechanical system's positions q (nq) followed by its velocities v (nv), and
  // dq/dt from (q, v): semi-implicit Euler integrates q with the new v. nq = nv = 0: none.
  struct Mechanics {
    std::size_t q_offset = 0;
    std::size_t nq = 0;
    std::size_t nv = 0;
  };
  virtual Mechanics mechanics() const { return {}; }
  virtual void position_derivative(const double* q, const double* v, double* dqdt) {
    static_cast<void>(q);
    static_cast<void>(v);
    static_cast<void>(dqdt);
  }

  // The name of x[i], for messages.
  virtual std::string state_name(std::size_t i) const { return "x[" + std::to_string(i) + "]"; }
};

// Where an `advance` stopped: at t1, or earlier at an event (a root of the system's event
// functions, located by a variable-step solver). `event` may also be set with time == t1.
struct StepEnd {
  double time = 0.0;
  bool event = false;
  // At an event: per event function, +1 if it rose through zero, -1 if it fell, 0 if it has no
  // root here (CVodeGetRootInfo); valid until the next `advance` or `reset`.
  const int* roots = nullptr;
};

// Advances the state between consecutive output times of a fixed grid. A one-step method (RK4)
// takes exactly one step per call; an adaptive solver (CVODE) takes as many internal steps as its
// tolerances need and returns at t1 (CV_NORMAL) or at an event before it.
class Integrator {
 public:
  virtual ~Integrator() = default;
  // Called before the first `advance` of a run, and whenever the state or the right-hand side
  // jumps (an event, a discrete update that changed something): CVODE re-initialises here.
  virtual void reset(double t0, const double* x0) = 0;
  // Advances x in place from t0 to t1 > t0, or to an event before t1. `dxdt_t0` is f(t0, x) if
  // the caller has already computed it (the simulator has: it evaluates the network at each
  // step's start to log its signals), or nullptr; a method that can use it saves one evaluation.
  virtual StepEnd advance(double t0, double t1, double* x, const double* dxdt_t0) = 0;
};

// The classic fourth-order Runge-Kutta method (Hairer, Norsett & Wanner, Solving ODEs I, table
// 1.2, "the" Runge-Kutta method): four evaluations per step, global error O(h^4). All scratch is
// allocated here, so `advance` allocates nothing.
class Rk4Integrator final : public Integrator {
 public:
  explicit Rk4Integrator(OdeSystem& system);

  void reset(double t0, const double* x0) override;
  StepEnd advance(double t0, double t1, double* x, const double* dxdt_t0) override;

 private:
  OdeSystem& system_;
  std::vector<double> k1_, k2_, k3_, k4_, stage_;
};

// Semi-implicit (symplectic) Euler (Hairer, Lubich & Wanner, Geometric Numerical Integration,
// eq. I.1.10): the mechanical velocities first, v1 = v0 + h a(q0, v0), then the positions with
// the new velocities, q1 = q0 + h qdot(q0, v1); every other state by explicit Euler. One
// evaluation per step, first order, and it keeps an undamped oscillator's energy bounded.
class SemiImplicitEulerIntegrator final : public Integrator {
 public:
  explicit SemiImplicitEulerIntegrator(OdeSystem& system);

  void reset(double t0, const double* x0) override;
  StepEnd advance(double t0, double t1, double* x, const double* dxdt_t0) override;

 private:
  OdeSystem& system_;
  OdeSystem::Mechanics mechanics_;
  std::vector<double> dxdt_, dqdt_;
};

enum class SolverKind { rk4, euler, cvode_bdf, cvode_adams };

// The --solver names: "rk4", "euler", "cvode-bdf", "cvode-adams".
std::string_view solver_name(SolverKind kind);
// Throws RunError for an unknown name.
SolverKind parse_solver(std::string_view name);

struct SolverSettings {
  SolverKind kind = SolverKind::rk4;
  double rtol = 1e-6;  // CVODE only: relative tolerance
  double atol = 1e-9;  // CVODE only: absolute tolerance, the same for every state
};

// The integrator `settings` names, integrating `system` (which it keeps a reference to).
std::unique_ptr<Integrator> make_integrator(OdeSystem& system, const SolverSettings& settings);

}  // namespace dyson::runtime::solver
