#include "runtime/solver/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "runtime/run_error.hpp"

namespace dyson::runtime::solver {

// All SUNDIALS objects of one integrator, created in the order of the examples and freed in the
// reverse order.
struct CvodeIntegrator::Solver {
  OdeSystem& system;
  SolverKind kind;
  std::size_t n;
  // CVODE needs one state at least: a system of none that has event functions (time events of a
  // network without integrators) is integrated as one constant dummy state.
  std::size_t vector_size;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  void* cvode = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  SUNNonlinearSolver nonlinear_solver = nullptr;
  std::vector<int> roots_found;  // CVodeGetRootInfo's output, preallocated
  std::vector<double> last_x;    // the state the last advance returned
  double last_time = 0.0;
  std::string last_message;  // from the error handler, for the RunError
  // A right-hand side that was not finite, for the message if CVODE then gives up.
  std::size_t bad_state = 0;
  double bad_value = 0.0;
  double bad_time = 0.0;
  bool bad_derivative = false;

  Solver(OdeSystem& s, SolverKind k)
      : system(s), kind(k), n(s.size()), vector_size(n > 0 ? n : 1) {}
  ~Solver() {
    // The reverse of creation (cvRoberts_dns.c's cleanup).
    if (cvode != nullptr) CVodeFree(&cvode);
    if (nonlinear_solver != nullptr) SUNNonlinSolFree(nonlinear_solver);
    if (linear_solver != nullptr) SUNLinSolFree(linear_solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  // The examples' check_retval: a negative return (or a null object) is a failure.
  void check(int retval, const char* function, double t) {
    if (retval >= 0) return;
    std::string reason;
    if (bad_derivative) {
      reason = fmt::format("; the derivative of state '{}' is {} at t = {} s",
                           system.state_name(bad_state), std::isnan(bad_value) ? "NaN" : "infinite",
                           bad_time);
    } else if (!last_message.empty()) {
      reason = "; " + last_message;
    }
    char* name = CVodeGetReturnFlagName(retval);  // malloc'd by SUNDIALS
    const std::string flag = name != nullptr ? name : std::to_string(retval);
    std::free(name);
    throw RunError(fmt::format("{}: {} failed at t = {} s ({}){}", solver_name(kind), function, t,
                               flag, reason));
  }
  void check_created(const void* object, const char* function) {
    if (object == nullptr) {
      throw RunError(fmt::format("{}: {} failed (out of memory)", solver_name(kind), function));
    }
  }
};

namespace {

using Solver = CvodeIntegrator::Solver;

// f(t, y) for CVODE. A non-finite derivative is a recoverable failure (return 1): CVODE retries
// with a smaller step, which helps when only a trial point is bad, and reports it otherwise.
int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto& solver = *static_cast<Solver*>(user_data);
  double* dxdt = N_VGetArrayPointer(ydot);
  if (solver.n == 0) {
    dxdt[0] = 0.0;  // the dummy state
    return 0;
  }
  solver.system.rhs(t, N_VGetArrayPointer(y), dxdt);
  for (std::size_t i = 0; i < solver.n; ++i) {
    if (!std::isfinite(dxdt[i])) {
      solver.bad_derivative = true;
      solver.bad_state = i;
      solver.bad_value = dxdt[i];
      solver.bad_time = t;
      return 1;
    }
  }
  return 0;
}

// g(t, y): the system's event functions.
int cvode_roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data) {
  auto& solver = *static_cast<Solver*>(user_data);
  solver.system.roots(t, N_VGetArrayPointer(y), g);
  return 0;
}

// CVODE's messages go into the RunError rather than to stderr. Warnings (error_code > 0) are
// dropped: the run's outcome is judged by return values.
void cvode_error_handler(int error_code, const char* module, const char* function, char* message,
                         void* user_data) {
  if (error_code > 0) return;
  auto& solver = *static_cast<Solver*>(user_data);
  solver.last_message = fmt::format("{} in {}: {}", module, function, message);
}

}  // namespace

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, const SolverSettings& settings)
    : solver_(std::make_unique<Solver>(system, settings.kind)) {
  Solver& s = *solver_;
  s.last_x.assign(s.n, 0.0);
  // Nothing to integrate and nothing to locate: advance only moves time.
  if (s.n == 0 && system.num_roots() == 0) return;
  if (!(settings.rtol > 0.0) || !(settings.atol > 0.0)) {
    throw RunError(fmt::format("{}: --rtol and --atol must be positive (got {} and {})",
                               solver_name(s.kind), settings.rtol, settings.atol));
  }
  const auto n = static_cast<sunindextype>(s.vector_size);

  s.check(SUNContext_Create(nullptr, &s.context), "SUNContext_Create", 0.0);
  s.y = N_VNew_Serial(n, s.context);
  s.check_created(s.y, "N_VNew_Serial");
  N_VConst(0.0, s.y);

  const bool bdf = s.kind == SolverKind::cvode_bdf;
  s.cvode = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, s.context);
  s.check_created(s.cvode, "CVodeCreate");
  s.check(CVodeSetErrHandlerFn(s.cvode, cvode_error_handler, &s), "CVodeSetErrHandlerFn", 0.0);
  s.check(CVodeInit(s.cvode, cvode_rhs, 0.0, s.y), "CVodeInit", 0.0);
  s.check(CVodeSetUserData(s.cvode, &s), "CVodeSetUserData", 0.0);
  s.check(CVodeSStolerances(s.cvode, settings.rtol, settings.atol), "CVodeSStolerances", 0.0);
  // One CVode call covers one output interval; the default limit of 500 internal steps is too
  // low for stiff contact at tight tolerances.
  s.check(CVodeSetMaxNumSteps(s.cvode, 100000), "CVodeSetMaxNumSteps", 0.0);

  const std::size_t num_roots = system.num_roots();
  s.roots_found.assign(num_roots, 0);
  if (num_roots > 0) {
    s.check(CVodeRootInit(s.cvode, static_cast<int>(num_roots), cvode_roots), "CVodeRootInit", 0.0);
  }

  if (bdf) {
    // BDF for stiff systems: Newton iteration (CVODE's default nonlinear solver) with a dense
    // direct solver and a difference-quotient Jacobian, as in cvRoberts_dns.c without
    // CVodeSetJacFn.
    s.matrix = SUNDenseMatrix(n, n, s.context);
    s.check_created(s.matrix, "SUNDenseMatrix");
    s.linear_solver = SUNLinSol_Dense(s.y, s.matrix, s.context);
    s.check_created(s.linear_solver, "SUNLinSol_Dense");
    s.check(CVodeSetLinearSolver(s.cvode, s.linear_solver, s.matrix), "CVodeSetLinearSolver", 0.0);
  } else {
    // Adams for non-stiff systems: fixed-point (functional) iteration needs no Jacobian.
    s.nonlinear_solver = SUNNonlinSol_FixedPoint(s.y, 0, s.context);
    s.check_created(s.nonlinear_solver, "SUNNonlinSol_FixedPoint");
    s.check(CVodeSetNonlinearSolver(s.cvode, s.nonlinear_solver), "CVodeSetNonlinearSolver", 0.0);
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::reset(double t0, const double* x0) {
  Solver& s = *solver_;
  s.last_time = t0;
  if (s.cvode == nullptr) return;
  if (s.n == 0) {
    N_VConst(0.0, s.y);  // the dummy state
  } else {
    std::memcpy(N_VGetArrayPointer(s.y), x0, s.n * sizeof(double));
    std::memcpy(s.last_x.data(), x0, s.n * sizeof(double));
  }
  s.bad_derivative = false;
  s.check(CVodeReInit(s.cvode, t0, s.y), "CVodeReInit", t0);
}

StepEnd CvodeIntegrator::advance(double t0, double t1, double* x, const double* /*dxdt_t0*/) {
  Solver& s = *solver_;
  if (s.cvode == nullptr) return {t1, false};
  // The caller moved the state (a clamp, a renormalised quaternion) or the time: restart there.
  if (t0 != s.last_time ||
      (s.n > 0 && std::memcmp(x, s.last_x.data(), s.n * sizeof(double)) != 0)) {
    reset(t0, x);
  }
  // An event located a few ulps before t1 leaves an interval CVODE refuses (CV_TOO_CLOSE); the
  // state cannot move in it beyond rounding.
  if (t1 - t0 <=
      4 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t0), std::abs(t1))) {
    s.last_time = t1;
    return {t1, false};
  }
  double t_reached = t0;
  const int retval = CVode(s.cvode, t1, s.y, &t_reached, CV_NORMAL);
  s.check(retval, "CVode", t_reached);
  bool event = false;
  if (retval == CV_ROOT_RETURN) {
    s.check(CVodeGetRootInfo(s.cvode, s.roots_found.data()), "CVodeGetRootInfo", t_reached);
    event = true;
  } else {
    t_reached = t1;  // CV_NORMAL interpolates to t1 exactly; keep the grid time bit-exact
  }
  if (s.n > 0) {
    std::memcpy(x, N_VGetArrayPointer(s.y), s.n * sizeof(double));
    std::memcpy(s.last_x.data(), x, s.n * sizeof(double));
  }
  s.last_time = t_reached;
  return {t_reached, event, event ? s.roots_found.data() : nullptr};
}

long CvodeIntegrator::steps_taken() const {
  long steps = 0;
  if (solver_->cvode != nullptr) CVodeGetNumSteps(solver_->cvode, &steps);
  return steps;
}

}  // namespace dyson::runtime::solver
