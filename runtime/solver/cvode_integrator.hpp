// SUNDIALS CVODE behind the Integrator seam: variable-order, variable-step BDF (stiff: Newton
// iteration with a dense direct linear solver) or Adams-Moulton (non-stiff: fixed-point
// iteration), with scalar relative and absolute tolerances, and root finding on the system's
// event functions. The SUNDIALS headers stay in the .cpp; nothing else in Dyson sees them.
//
// Use follows the SUNDIALS examples (cvRoberts_dns.c, cvDisc_dns.c): create the context, the
// vector and the solver, CVodeInit, tolerances, CVodeRootInit, the linear or nonlinear solver;
// then CVode(CV_NORMAL) to each output time, a root return handled by the caller, CVodeReInit at
// every discontinuity. Every return value is checked; a failure is a RunError naming the SUNDIALS
// function, its return code, the time and the method.
#pragma once

#include <memory>

#include "runtime/solver/integrator.hpp"

namespace dyson::runtime::solver {

class CvodeIntegrator final : public Integrator {
 public:
  // settings.kind is cvode_bdf or cvode_adams; rtol > 0, atol > 0.
  CvodeIntegrator(OdeSystem& system, const SolverSettings& settings);
  ~CvodeIntegrator() override;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // CVodeReInit at (t0, x0): the solver restarts at order one, forgetting its history.
  void reset(double t0, const double* x0) override;
  // CVode(t1, CV_NORMAL): internal steps past t1 as the tolerances allow, x interpolated at t1;
  // or the first root of the event functions before t1 (CV_ROOT_RETURN), x there. If x is not
  // what the last call returned (the caller changed the state), re-initialises first. `dxdt_t0`
  // is not used. Allocates nothing.
  StepEnd advance(double t0, double t1, double* x, const double* dxdt_t0) override;

  // Internal steps taken since construction (CVodeGetNumSteps), for tests and benchmarks.
  long steps_taken() const;

  // The SUNDIALS objects, defined in the .cpp (public only for its C callbacks).
  struct Solver;

 private:
  std::unique_ptr<Solver> solver_;
};

}  // namespace dyson::runtime::solver
