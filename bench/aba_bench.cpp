// ABA (O(n)) against the textbook O(n^3) forward dynamics, CRBA + LDLT solve + RNEA bias, on a
// 7-link revolute chain loaded from URDF and on an 18-joint floating-base humanoid tree (24 DOF).
// Both run in the same process on the same states; the ratio baseline/ABA is printed as a summary
// line after the table.
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Cholesky>

#include "bench/bench_models.hpp"
#include "dynamics/aba.hpp"
#include "dynamics/configuration.hpp"
#include "dynamics/crba.hpp"
#include "dynamics/data.hpp"
#include "dynamics/rnea.hpp"
#include "dynamics/urdf_loader.hpp"

namespace {

using namespace dyson::dynamics;
using dyson::bench::seven_link_urdf;

// A humanoid-shaped tree: a floating torso, two 6-joint legs and two 3-joint arms (the biped's
// 18 joints), hinges about alternating axes, 0.3 m links.
std::string floating_tree_urdf() {
  std::ostringstream urdf;
  urdf << "<robot name='tree18' xmlns:dyson='urn:dyson:urdf:1'><dyson:base type='floating'/>"
       << "<link name='torso'><inertial><mass value='10'/>"
       << "<inertia ixx='0.3' ixy='0' ixz='0' iyy='0.25' iyz='0' izz='0.1'/></inertial></link>";
  const char* axes[] = {"1 0 0", "0 1 0", "0 0 1"};
  auto limb = [&](const std::string& name, int joints, const char* origin) {
    std::string parent = "torso";
    for (int j = 0; j < joints; ++j) {
      std::ostringstream child;
      child << name << j;
      urdf << "<link name='" << child.str() << "'><inertial><origin xyz='0 0 -0.15'/>"
           << "<mass value='1.5'/><inertia ixx='0.012' ixy='0' ixz='0' iyy='0.012' iyz='0' "
           << "izz='0.002'/></inertial></link><joint name='" << child.str()
           << "_joint' type='continuous'><parent link='" << parent << "'/><child link='"
           << child.str() << "'/><origin xyz='" << (j == 0 ? origin : "0 0 -0.3")
           << "'/><axis xyz='" << axes[j % 3] << "'/></joint>";
      parent = child.str();
    }
  };
  limb("left_leg", 6, "0 0.1 -0.3");
  limb("right_leg", 6, "0 -0.1 -0.3");
  limb("left_arm", 3, "0 0.2 0.3");
  limb("right_arm", 3, "0 -0.2 0.3");
  urdf << "</robot>";
  return urdf.str();
}

struct Fixture {
  explicit Fixture(const std::string& urdf)
      : model(load_urdf(urdf, "bench.urdf")),
        data(model),
        q(neutral_configuration(model)),
        v(Eigen::VectorXd::LinSpaced(model.nv, 0.5, -0.7)),
        tau(Eigen::VectorXd::LinSpaced(model.nv, 2.0, -1.0)),
        zero(Eigen::VectorXd::Zero(model.nv)),
        ldlt(model.nv),
        qdd(Eigen::VectorXd::Zero(model.nv)) {
    // Every joint away from zero, and a tilted floating base (unit quaternion).
    for (int i = 0; i < model.num_bodies(); ++i) {
      const Joint& joint = model.bodies[i].joint;
      if (joint.nq == 1) q[joint.q_index] = -1.0 + 2.2 * i / model.num_bodies();
    }
    if (model.base == BaseType::floating) {
      q.segment<7>(0) << 0.1, -0.2, 1.0, 0.9, 0.1, -0.3, 0.2;
      normalize_configuration(model, q);
    }
  }
  Model model;
  Data data;
  Eigen::VectorXd q, v, tau, zero;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  Eigen::VectorXd qdd;
};

Fixture& chain7() {
  static Fixture fixture(seven_link_urdf());
  return fixture;
}
Fixture& tree18() {
  static Fixture fixture(floating_tree_urdf());
  return fixture;
}

void run_aba(benchmark::State& state, Fixture& f) {
  for (auto _ : state) {
    aba(f.model, f.data, f.q, f.v, f.tau);
    benchmark::DoNotOptimize(f.data.qdd.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

void run_crba_ldlt_rnea(benchmark::State& state, Fixture& f) {
  for (auto _ : state) {
    rnea(f.model, f.data, f.q, f.v, f.zero);  // bias C(q, v) + g(q)
    crba(f.model, f.data, f.q);
    f.ldlt.compute(f.data.M);
    f.qdd = f.tau - f.data.tau;
    f.ldlt.solveInPlace(f.qdd);
    benchmark::DoNotOptimize(f.qdd.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Aba(benchmark::State& state) {
  run_aba(state, chain7());
}
void BM_CrbaLdltRnea(benchmark::State& state) {
  run_crba_ldlt_rnea(state, chain7());
}
void BM_AbaFloating18(benchmark::State& state) {
  run_aba(state, tree18());
}
void BM_CrbaLdltRneaFloating18(benchmark::State& state) {
  run_crba_ldlt_rnea(state, tree18());
}

BENCHMARK(BM_Aba);
BENCHMARK(BM_CrbaLdltRnea);
BENCHMARK(BM_AbaFloating18);
BENCHMARK(BM_CrbaLdltRneaFloating18);

// Collects per-call times from the console reporter so the ratio can be printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    // One figure per benchmark: the single run, or the median when repetitions are asked for.
    // CPU time, not wall time: on a shared machine the wall time includes time descheduled.
    for (const Run& run : runs)
      if (run.aggregate_name.empty() || run.aggregate_name == "median")
        times_[run.run_name.function_name] = run.GetAdjustedCPUTime();
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    summary("7-link chain", "BM_Aba", "BM_CrbaLdltRnea");
    summary("floating 18-joint tree", "BM_AbaFloating18", "BM_CrbaLdltRneaFloating18");
  }

 private:
  void summary(const char* title, const std::string& aba_name, const std::string& base_name) {
    const auto aba = times_.find(aba_name), base = times_.find(base_name);
    if (aba != times_.end() && base != times_.end() && aba->second > 0.0)
      std::printf("%s: ABA %.1f ns, CRBA+LDLT+RNEA %.1f ns, baseline/ABA = %.2fx\n", title,
                  aba->second, base->second, base->second / aba->second);
  }
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
