// A pendulum written by hand, held by the DND controller of examples/pendulum/pendulum.dnd.
//
// The plant is a point of view the controller does not see: it gets the hinge's angle and
// velocity and answers with a torque. Here the plant is the rod of examples/pendulum/
// pendulum.urdf (1 kg, its centre of mass 0.5 m below the hinge, 0.0833333333333333 kg m^2
// about it), integrated with classic RK4 on the same grid as `dyson run`, the controller
// evaluated at every stage as Dyson's simulator does; so this program's trace is the
// simulator's to rounding (tests/install/ checks it to 1e-12).
//
// Usage: pendulum_embedding [UNTIL [DT [gain=VALUE ...]]] > trace.csv
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "runtime/embedding/controller.hpp"
#include "runtime/run_error.hpp"

namespace {

// The rod of pendulum.urdf about its hinge (the y axis; q = 0 hangs straight down).
struct Pendulum {
  double mass = 1.0;                        // kg
  double com = 0.5;                         // hinge to centre of mass, m
  double inertia_com = 0.0833333333333333;  // about the centre of mass (URDF iyy), kg m^2
  double gravity = 9.81;                    // m/s^2, Dyson's default world

  // Euler's equation about the hinge: (I_com + m l^2) qdd = tau - m g l sin q.
  double acceleration(double q, double tau) const {
    return (tau - mass * gravity * com * std::sin(q)) / (inertia_com + mass * com * com);
  }
};

struct State {
  double q, v;
};

}  // namespace

int main(int argc, char** argv) try {
  const double until = argc > 1 ? std::atof(argv[1]) : 5.0;
  const double dt = argc > 2 ? std::atof(argv[2]) : 0.001;

  dyson::runtime::embedding::Controller controller(dyson_make_network());
  for (int i = 3; i < argc; ++i) {
    const std::string assignment = argv[i];
    const auto equals = assignment.find('=');
    if (equals == std::string::npos) throw dyson::runtime::RunError("expected NAME=VALUE");
    controller.set_parameter(assignment.substr(0, equals),
                             std::atof(assignment.c_str() + equals + 1));
  }
  controller.start(dt);
  const double* theta = controller.signal("theta");
  const double* omega = controller.signal("omega");
  const double* force = controller.signal("hold.force");

  const Pendulum pendulum;
  State x{controller.q()[0], controller.v()[0]};  // hinge.q0 and v0 from the DND
  // The controller at one RK4 stage: sensors in, torque out; d(q, v)/dt.
  const auto f = [&](double t, State s) {
    controller.q()[0] = s.q;
    controller.v()[0] = s.v;
    const double tau = controller.evaluate(t)[0];
    return State{s.v, pendulum.acceleration(s.q, tau)};
  };
  const auto row = [&](double t) {
    std::printf("%.17g,%.17g,%.17g,%.17g\n", t, *theta, *omega, *force);
  };

  std::printf("time,theta,omega,hold.force\n");
  f(0.0, x);
  row(0.0);
  // As `dyson run --until UNTIL --dt DT`: steps at k dt, the last one at UNTIL.
  const double ratio = until / dt;
  const double nearest = std::round(ratio);
  const auto steps = static_cast<long>(
      std::abs(ratio - nearest) <= 1e-9 * std::max(1.0, ratio) ? nearest : std::ceil(ratio));
  double t = 0.0;
  for (long k = 1; k <= steps; ++k) {
    const double t1 = k == steps ? until : static_cast<double>(k) * dt;
    // The discrete blocks step at the start of each control period (none in this network).
    if (controller.update(t)) f(t, x);
    const double h = t1 - t, half = 0.5 * h, tm = t + half;
    const State k1 = f(t, x);
    const State k2 = f(tm, {x.q + half * k1.q, x.v + half * k1.v});
    const State k3 = f(tm, {x.q + half * k2.q, x.v + half * k2.v});
    const State k4 = f(t1, {x.q + h * k3.q, x.v + h * k3.v});
    const double sixth = h / 6.0;
    x.q += sixth * (k1.q + 2.0 * (k2.q + k3.q) + k4.q);
    x.v += sixth * (k1.v + 2.0 * (k2.v + k3.v) + k4.v);
    t = t1;
    f(t, x);  // the signals at the step's end, for the row
    row(t);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "pendulum_embedding: %s\n", e.what());
  return 1;
}
