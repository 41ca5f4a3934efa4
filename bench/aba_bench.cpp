// ABA (O(n)) against the textbook O(n^3) forward dynamics, CRBA + LDLT solve + RNEA bias, on a
// 7-link revolute chain loaded from URDF. Both run in the same process on the same states; the
// ratio baseline/ABA is printed as a summary line after the table.
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Cholesky>

#include "dynamics/aba.hpp"
#include "dynamics/crba.hpp"
#include "dynamics/data.hpp"
#include "dynamics/rnea.hpp"
#include "dynamics/urdf_loader.hpp"

namespace {

using namespace dyson::dynamics;

// A 7-DOF arm: alternating z/y hinges, 0.3 m links, inertias like uniform rods.
std::string seven_link_urdf() {
  std::ostringstream urdf;
  urdf << "<robot name='arm7'><link name='base'/>";
  for (int i = 1; i <= 7; ++i) {
    std::ostringstream parent;  // built by stream: GCC 12 warns falsely on "l" + to_string()
    if (i == 1)
      parent << "base";
    else
      parent << 'l' << i - 1;
    urdf << "<link name='l" << i << "'><inertial><origin xyz='0 0 0.15'/><mass value='1.5'/>"
         << "<inertia ixx='0.012' ixy='0' ixz='0' iyy='0.012' iyz='0' izz='0.002'/></inertial>"
         << "</link><joint name='j" << i << "' type='revolute'><parent link='" << parent.str()
         << "'/><child link='l" << i << "'/><origin xyz='0 0 " << (i == 1 ? 0.0 : 0.3)
         << "'/><axis xyz='0 " << (i % 2 ? "0 1" : "1 0")
         << "'/><limit lower='-3' upper='3' effort='50' velocity='5'/>"
         << "</joint>";
  }
  urdf << "</robot>";
  return urdf.str();
}

struct Fixture {
  Model model = load_urdf(seven_link_urdf(), "arm7.urdf");
  Data data{model};
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(7, -1.0, 1.2);
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(7, 0.5, -0.7);
  Eigen::VectorXd tau = Eigen::VectorXd::LinSpaced(7, 2.0, -1.0);
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  Eigen::LDLT<Eigen::MatrixXd> ldlt{7};
  Eigen::VectorXd qdd = Eigen::VectorXd::Zero(7);
};

void BM_Aba(benchmark::State& state) {
  Fixture f;
  for (auto _ : state) {
    aba(f.model, f.data, f.q, f.v, f.tau);
    benchmark::DoNotOptimize(f.data.qdd.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_CrbaLdltRnea(benchmark::State& state) {
  Fixture f;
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

BENCHMARK(BM_Aba);
BENCHMARK(BM_CrbaLdltRnea);

// Collects per-call times from the console reporter so the ratio can be printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    // One figure per benchmark: the single run, or the median when repetitions are asked for.
    for (const Run& run : runs)
      if (run.aggregate_name.empty() || run.aggregate_name == "median")
        times_[run.run_name.function_name] = run.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto aba = times_.find("BM_Aba"), base = times_.find("BM_CrbaLdltRnea");
    if (aba != times_.end() && base != times_.end() && aba->second > 0.0)
      std::printf("7-link chain: ABA %.1f ns, CRBA+LDLT+RNEA %.1f ns, baseline/ABA = %.2fx\n",
                  aba->second, base->second, base->second / aba->second);
  }

 private:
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
