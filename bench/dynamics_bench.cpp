// dyson against MuJoCo, in the same run, on the thesis' biped and monoped and a 7-link arm
// (issue 3's speed goal: ABA <= 0.65 of MuJoCo's forward dynamics, a full 1 ms step <= 0.55 of
// MuJoCo's penalty step). MuJoCo's copy of each model comes from tests/dynamics/mujoco_model.hpp.
//  * Forward dynamics: dyson's aba() against MuJoCo's smallest equivalent path, mj_kinematics,
//    mj_comPos, mj_crb, mj_factorM, mj_comVel, mj_rne (bias) and mj_solveM.
//  * Step: dyson's step() (kinematics, contact forces, joint limits and friction, ABA,
//    semi-implicit Euler) against mj_step (Euler, contacts disabled) with the same penalty ground
//    contact applied in mjcb_passive: normal spring-damper N = max(0, k_n d - d_n v_n) and, with
//    table 7.1's k_p = 0, a planar damper -d_p v_t capped at mu_s N. Both engines run runs of
//    kStepsPerRun consecutive steps from the same standing state (a simulation's steady state:
//    dyson's commit at a step's end computes the kinematics its next step starts from), the
//    restart's cost included in the time per step.
// The ratios dyson/MuJoCo (of CPU time per call) are printed after the table.
#include <mujoco/mujoco.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_models.hpp"
#include "dynamics/aba.hpp"
#include "dynamics/configuration.hpp"
#include "dynamics/data.hpp"
#include "dynamics/step.hpp"
#include "dynamics/terrain.hpp"
#include "dynamics/urdf_loader.hpp"
#include "tests/dynamics/mujoco_model.hpp"

namespace {

using namespace dyson::dynamics;
using dyson::bench::seven_link_urdf;
using dyson::dynamics::testing::MujocoModel;

enum class Robot { biped, monoped, arm7 };

Model load(Robot robot) {
  switch (robot) {
    case Robot::biped: {
      Model model = load_urdf_file(DYSON_EXAMPLES_DIR "/biped/biped.urdf");
      // Table 7.2's body breaks the triangle inequality, which MuJoCo rejects (see
      // examples/biped/README.md): both engines run the corrected body.
      Body& body = model.bodies[model.find_body("body")];
      body.inertia.inertia_com(1, 1) =
          body.inertia.inertia_com(0, 0) + body.inertia.inertia_com(2, 2);
      body.I = body.inertia.matrix();
      return model;
    }
    case Robot::monoped: return load_urdf_file(DYSON_EXAMPLES_DIR "/hopper/hopper.urdf");
    case Robot::arm7: return load_urdf(seven_link_urdf(), "arm7.urdf");
  }
  return {};
}

// A standing state: the base a few millimetres into the ground (near its resting sink), at rest.
Eigen::VectorXd standing(const Model& model, Robot robot) {
  Eigen::VectorXd q = neutral_configuration(model);
  if (robot == Robot::biped) q[2] = 0.92 - 0.006;
  if (robot == Robot::monoped) q[2] = 0.765 - 0.003;
  if (robot == Robot::arm7) q = Eigen::VectorXd::LinSpaced(7, -1.0, 1.2);
  return q;
}

// Both engines on one robot.
struct Bench {
  explicit Bench(Robot r)
      : robot(r),
        model(load(r)),
        data(model),
        mujoco(model),
        q(standing(model, r)),
        v(Eigen::VectorXd::LinSpaced(model.nv, 0.3, -0.4)),
        tau(Eigen::VectorXd::LinSpaced(model.nv, 2.0, -1.0)) {}
  Robot robot;
  Model model;
  Data data;
  MujocoModel mujoco;
  Eigen::VectorXd q, v, tau;
};

// The penalty contact for MuJoCo's passive callback (one robot at a time).
struct PenaltyContact {
  std::vector<int> body;            // MuJoCo body id per point
  std::vector<Eigen::Vector3d> at;  // point in body coordinates
  ContactParameters ground;
};
PenaltyContact* g_contact = nullptr;

void penalty_contact(const mjModel* m, mjData* d) {
  if (!g_contact) return;
  const ContactParameters& k = g_contact->ground;
  for (std::size_t i = 0; i < g_contact->body.size(); ++i) {
    const int b = g_contact->body[i];
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * b);
    const Eigen::Vector3d p = Eigen::Vector3d(d->xpos + 3 * b) + R * g_contact->at[i];
    if (p.z() >= 0.0) continue;
    // cvel: [angular; linear] at the subtree COM of the body's root, world axes (mj_comVel).
    const Eigen::Vector3d w(d->cvel + 6 * b), v_com(d->cvel + 6 * b + 3);
    const Eigen::Vector3d c(d->subtree_com + 3 * m->body_rootid[b]);
    const Eigen::Vector3d vp = v_com + w.cross(p - c);
    const double normal = std::max(0.0, -k.normal_stiffness * p.z() - k.normal_damping * vp.z());
    Eigen::Vector3d force(-k.planar_damping * vp.x(), -k.planar_damping * vp.y(), normal);
    const double planar = force.head<2>().norm(), limit = k.static_friction * normal;
    if (planar > limit) force.head<2>() *= limit / planar;
    const double torque[3] = {0.0, 0.0, 0.0};
    mj_applyFT(m, d, force.data(), torque, p.data(), b, d->qfrc_passive);
  }
}

Bench& bench(Robot robot) {
  static std::map<Robot, std::unique_ptr<Bench>> benches;
  auto& b = benches[robot];
  if (!b) b = std::make_unique<Bench>(robot);
  return *b;
}

void BM_DysonAba(benchmark::State& state, Robot robot) {
  Bench& b = bench(robot);
  for (auto _ : state) {
    aba(b.model, b.data, b.q, b.v, b.tau);
    benchmark::DoNotOptimize(b.data.qdd.data());
    benchmark::ClobberMemory();
  }
}

void BM_MujocoForwardDynamics(benchmark::State& state, Robot robot) {
  Bench& b = bench(robot);
  mjModel* m = b.mujoco.model();
  mjData* d = b.mujoco.data();
  b.mujoco.set_state(b.q, b.v, b.tau);
  for (auto _ : state) {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_factorM(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
    for (int i = 0; i < m->nv; ++i) d->qfrc_smooth[i] = d->qfrc_applied[i] - d->qfrc_bias[i];
    mj_solveM(m, d, d->qacc, d->qfrc_smooth, 1);
    benchmark::DoNotOptimize(d->qacc);
    benchmark::ClobberMemory();
  }
}

// Steps between restarts from the standing state: 0.1 s, in which neither robot moves far.
constexpr int kStepsPerRun = 100;

void BM_DysonStep(benchmark::State& state, Robot robot) {
  Bench& b = bench(robot);
  const Terrain terrain;
  const ContactModel contacts(b.model, terrain.ground);
  const MultibodySystem system{b.model, terrain, contacts, {}};
  StepWorkspace workspace(system);
  MultibodyState start = make_state(system, workspace);
  start.q = b.q;
  start.v.setZero();
  commit_contacts(system, workspace, start);
  MultibodyState s = start;
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(b.model.nv);
  int steps = 0;
  for (auto _ : state) {
    if (steps++ % kStepsPerRun == 0) {
      s.q = start.q;  // same-size copies: no allocation
      s.v = start.v;
      s.contact.points = start.contact.points;
    }
    step(system, workspace, s, tau, 1e-3, IntegratorKind::semi_implicit_euler);
    benchmark::DoNotOptimize(s.q.data());
    benchmark::ClobberMemory();
  }
  state.counters["contacts"] = static_cast<double>(contacts.num_points());
}

void BM_MujocoStep(benchmark::State& state, Robot robot) {
  Bench& b = bench(robot);
  mjModel* m = b.mujoco.model();
  mjData* d = b.mujoco.data();
  m->opt.timestep = 1e-3;
  m->opt.integrator = mjINT_EULER;
  PenaltyContact contact;
  for (const ContactPoint& point : b.model.contact_points) {
    contact.body.push_back(mj_name2id(m, mjOBJ_BODY, b.model.bodies[point.body].name.c_str()));
    contact.at.push_back(point.point);
  }
  g_contact = &contact;
  mjcb_passive = penalty_contact;
  b.mujoco.set_state(b.q, Eigen::VectorXd::Zero(b.model.nv), Eigen::VectorXd::Zero(b.model.nv));
  std::vector<double> qpos(d->qpos, d->qpos + m->nq), qvel(d->qvel, d->qvel + m->nv);
  int steps = 0;
  for (auto _ : state) {
    if (steps++ % kStepsPerRun == 0) {
      mju_copy(d->qpos, qpos.data(), m->nq);
      mju_copy(d->qvel, qvel.data(), m->nv);
    }
    mj_step(m, d);
    benchmark::DoNotOptimize(d->qpos);
    benchmark::ClobberMemory();
  }
  mjcb_passive = nullptr;
  g_contact = nullptr;
}

constexpr std::pair<Robot, const char*> kRobots[] = {
    {Robot::biped, "biped"}, {Robot::monoped, "monoped"}, {Robot::arm7, "arm7"}};

// Collects per-call times so that the ratios can be printed after the table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs)
      if (run.aggregate_name.empty() || run.aggregate_name == "median")
        times_[run.run_name.str()] = run.GetAdjustedCPUTime();  // CPU: the machine is shared
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const auto& [robot, name] : kRobots) {
      const std::string n = name;
      print(n + " forward dynamics: dyson ABA / MuJoCo", "BM_DysonAba/" + n,
            "BM_MujocoForwardDynamics/" + n, 0.65);
      print(n + " 1 ms step: dyson / MuJoCo", "BM_DysonStep/" + n, "BM_MujocoStep/" + n, 0.55);
    }
  }

 private:
  void print(const std::string& what, const std::string& dyson, const std::string& mujoco,
             double goal) {
    const auto a = times_.find(dyson), b = times_.find(mujoco);
    if (a == times_.end() || b == times_.end() || b->second <= 0.0) return;
    std::printf("%-40s %8.1f ns / %8.1f ns = %.2f (goal <= %.2f)\n", what.c_str(), a->second,
                b->second, a->second / b->second, goal);
  }
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  mju_user_warning = nullptr;
  for (const auto& [robot, name] : kRobots) {
    const Robot r = robot;
    const std::string n = name;
    benchmark::RegisterBenchmark(("BM_DysonAba/" + n).c_str(),
                                 [r](benchmark::State& s) { BM_DysonAba(s, r); });
    benchmark::RegisterBenchmark(("BM_MujocoForwardDynamics/" + n).c_str(),
                                 [r](benchmark::State& s) { BM_MujocoForwardDynamics(s, r); });
    benchmark::RegisterBenchmark(("BM_DysonStep/" + n).c_str(),
                                 [r](benchmark::State& s) { BM_DysonStep(s, r); });
    benchmark::RegisterBenchmark(("BM_MujocoStep/" + n).c_str(),
                                 [r](benchmark::State& s) { BM_MujocoStep(s, r); });
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
