// The install tree, moved after `cmake --install`: it holds no path of the build, its `dyson`
// finds the block library, headers and libraries from where it now is, and a user's CMake
// project builds against it with find_package(Dyson) and dyson_add_network().
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include "tests/install/install_tree.hpp"
#include "tests/support/dyson_run.hpp"

namespace {

namespace fs = std::filesystem;
using dyson::test_install::clean_environment;
using dyson::test_install::moved_prefix;
using dyson::test_install::quote;
using dyson::test_install::shell;
using dyson::test_install::work_directory;

// The work folder goes when every test passed; a failure keeps it for inspection.
class RemoveWorkWhenPassed : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(work_directory());
  }
};
[[maybe_unused]] const auto* const remove_work =
    ::testing::AddGlobalTestEnvironment(new RemoveWorkWhenPassed);

// Configures and builds a CMake project against the moved prefix; returns the build's output. A
// sanitized Dyson's libraries need the sanitizers' runtime: the project then compiles and links
// with the same -fsanitize flags, as `dyson build` does.
dyson::test_install::Output build_project(const fs::path& source, const fs::path& build) {
  const std::string flags = DYSON_SANITIZER_FLAGS;
  const std::string extra = flags.empty() ? std::string()
                                          : "-DCMAKE_CXX_FLAGS=" + quote(flags) +
                                                " -DCMAKE_EXE_LINKER_FLAGS=" + quote(flags);
  const std::string configure = std::string(quote(DYSON_CMAKE)) + " -S " + quote(source) + " -B " +
                                quote(build) +
                                " -G Ninja -DCMAKE_MAKE_PROGRAM=" + quote(DYSON_MAKE_PROGRAM) +
                                " -DCMAKE_CXX_COMPILER=" + quote(DYSON_CXX) +
                                " -DCMAKE_PREFIX_PATH=" + quote(moved_prefix()) + " " + extra;
  const auto configured = shell(clean_environment() + configure, build.string() + ".configure.log");
  if (configured.exit_code != 0) return configured;
  return shell(clean_environment() + quote(DYSON_CMAKE) + " --build " + quote(build),
               build.string() + ".build.log");
}

// Every installed file, searched for this build's source and build folders.
TEST(InstallTree, HoldsNoPathOfTheBuild) {
#ifdef DYSON_DEBUG_INFO
  GTEST_SKIP() << "this build's debug information (-g) names its source files";
#endif
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(moved_prefix())) {
    if (!entry.is_regular_file()) continue;
    ++files;
    const std::string text = dyson::test_install::read_text(entry.path());
    for (const std::string path : {DYSON_SOURCE_DIR, DYSON_BINARY_DIR}) {
      EXPECT_EQ(text.find(path), std::string::npos) << entry.path() << " holds " << path;
    }
  }
  for (const char* expected :
       {"bin/dyson", "share/dyson/lib/lljc.dnd", "include/dyson/runtime/network.hpp",
        "include/dyson/runtime/embedding/controller.hpp", "include/dyson/dynamics/model.hpp"}) {
    EXPECT_TRUE(fs::is_regular_file(moved_prefix() / expected)) << expected;
  }
  EXPECT_GT(files, 50u);
}

TEST(InstallTree, VersionNamesTheRevision) {
  const auto out = shell(quote(moved_prefix() / "bin" / "dyson") + " --version",
                         work_directory() / "version.log");
  EXPECT_EQ(out.exit_code, 0);
  EXPECT_EQ(out.text,
            std::string("dyson ") + DYSON_VERSION + " (git " + DYSON_GIT_REVISION + ")\n");
}

// `dyson view --html` from the moved prefix: the viewer's bundle found in share/dyson/viewer.
TEST(InstallTree, ViewerPageFromTheMovedPrefix) {
  const fs::path work = work_directory();
  const std::string dyson = quote(moved_prefix() / "bin" / "dyson");
  const auto out = shell(clean_environment() + "cd " + quote(DYSON_SOURCE_DIR) + " && " + dyson +
                             " run examples/pendulum/pendulum.dnd --until 0.2 --record " +
                             quote(work / "run.dysonrec") + " && " + dyson + " view " +
                             quote(work / "run.dysonrec") + " --html " + quote(work / "run.html"),
                         work / "view.log");
  ASSERT_EQ(out.exit_code, 0) << out.text;
  const std::string html = dyson::test_install::read_text(work / "run.html");
  EXPECT_NE(html.find("id=\"dyson-recording\""), std::string::npos);
  EXPECT_GT(html.size(), 10000u);  // the bundle inlined
}

// examples/embedding (the pendulum's controller in a program of its own, with a pendulum model
// written by hand) against `dyson run` of examples/pendulum/pendulum.dnd, both from the moved
// prefix: the same controller, the same physics, the same RK4 on the same grid.
TEST(InstallTree, EmbeddedControllerMatchesTheSimulator) {
  const fs::path work = work_directory();
  const auto built =
      build_project(fs::path(DYSON_SOURCE_DIR) / "examples" / "embedding", work / "embedding");
  ASSERT_EQ(built.exit_code, 0) << built.text;
  const std::string gain = "gain=80";
  const auto embedded = shell(quote(work / "embedding" / "pendulum_embedding") + " 5 0.001 " +
                                  gain + " > " + quote(work / "embedded.csv"),
                              work / "embedded.log");
  ASSERT_EQ(embedded.exit_code, 0) << embedded.text;
  const auto simulated =
      shell(clean_environment() + "cd " + quote(DYSON_SOURCE_DIR) + " && " +
                quote(moved_prefix() / "bin" / "dyson") +
                " run examples/pendulum/pendulum.dnd --until 5 --dt 0.001 --set " + gain +
                " --signals theta,omega,hold.force --trace " + quote(work / "simulated.csv"),
            work / "simulated.log");
  ASSERT_EQ(simulated.exit_code, 0) << simulated.text;

  const auto ours = dyson::test_support::read_trace(work / "embedded.csv");
  const auto theirs = dyson::test_support::read_trace(work / "simulated.csv");
  ASSERT_EQ(ours.columns, theirs.columns);
  ASSERT_EQ(ours.rows.size(), theirs.rows.size());
  ASSERT_EQ(ours.rows.size(), 5001u);
  double worst = 0.0;
  for (std::size_t r = 0; r < ours.rows.size(); ++r) {
    EXPECT_EQ(ours.rows[r][0], theirs.rows[r][0]) << "time of row " << r;
    for (std::size_t c = 1; c < ours.columns.size(); ++c) {
      worst = std::max(worst, std::abs(ours.rows[r][c] - theirs.rows[r][c]));
    }
  }
  EXPECT_LE(worst, 1e-12);
  std::cout << "largest difference from the simulator's trace: " << worst << "\n";
  // It ran: the LLJC pulled the pendulum from 0 to its equilibrium near ref = 0.5 rad, where
  // gain (ref - theta) = m g l sin theta.
  const double theta = ours.column("theta").back();
  EXPECT_NEAR(80 * (0.5 - theta), 9.81 * 0.5 * std::sin(theta), 1e-3);
}

// A user's project: dyson_add_network() with an import from IMPORT_DIRS. An edit to the import
// emits and builds again; an error in the DND file fails the build with dyson's message.
TEST(InstallTree, AddNetworkFollowsImportsAndReportsErrors) {
  const fs::path project = work_directory() / "project";
  const fs::path build = work_directory() / "project-build";
  fs::create_directories(project / "blocks");
  // The first files as they are written; an edit dated past the last build, whatever the file
  // system's time resolution. (Dating the first files ahead too would leave a fast build's
  // outputs older than their inputs, and CMake's own input ahead of the build.ninja it
  // generates has ninja re-run CMake until it gives up.)
  const auto write = [](const fs::path& path, const std::string& text, bool edit = false) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    if (edit) {
      fs::last_write_time(path, fs::file_time_type::clock::now() + std::chrono::seconds(2));
    }
  };
  write(project / "CMakeLists.txt",
        "cmake_minimum_required(VERSION 3.25)\nproject(user LANGUAGES CXX)\n"
        "set(CMAKE_CXX_STANDARD 20)\nfind_package(Dyson REQUIRED)\n"
        "add_executable(app main.cpp)\n"
        "dyson_add_network(app control.dnd SYSTEM Control IMPORT_DIRS blocks)\n");
  // The plant-less use: a controller's signals stepped by step(), its integrator by RK4.
  write(project / "main.cpp",
        "#include <cstdio>\n#include \"runtime/embedding/controller.hpp\"\n"
        "int main() {\n"
        "  dyson::runtime::embedding::Controller c(dyson_make_network());\n"
        "  c.start(0.1);\n"
        "  const double* y = c.signal(\"y\");\n  const double* ramp = c.signal(\"ramp\");\n"
        "  for (int k = 0; k <= 10; ++k) c.step(0.1 * k);\n"
        "  std::printf(\"%.17g %.17g\\n\", *y, *ramp);\n}\n");
  write(project / "blocks" / "scale.dnd",
        "module Scale(k: real = 3) {\n  input u: real;\n  output y: real;\n  y = k * u;\n}\n");
  const std::string control =
      "import \"scale.dnd\";\n"
      "system Control(rate: real = 2) {\n"
      "  output ramp: real = integrate(rate);\n"
      "  instance s = Scale()(u = 1);\n"
      "  output y: real = s.y;\n"
      "}\n";
  write(project / "control.dnd", control);
  const auto run_app = [&] {
    return shell(quote(build / "app"), work_directory() / "app.log").text;
  };

  auto out = build_project(project, build);
  ASSERT_EQ(out.exit_code, 0) << out.text;
  EXPECT_EQ(run_app(), "3 2\n");  // y = 3 u; the ramp integrated 2 / s to t = 1 s
  const auto ninja_dry_run = [&] {
    return shell(quote(DYSON_MAKE_PROGRAM) + " -C " + quote(build) + " -n",
                 work_directory() / "dry.log")
        .text;
  };
  EXPECT_NE(ninja_dry_run().find("no work to do"), std::string::npos);

  write(project / "blocks" / "scale.dnd",
        "module Scale(k: real = 3) {\n  input u: real;\n  output y: real;\n  y = k * u + 1;\n}\n",
        true);
  EXPECT_NE(ninja_dry_run().find("dyson emit"), std::string::npos);
  out = shell(std::string(quote(DYSON_CMAKE)) + " --build " + quote(build),
              work_directory() / "rebuild.log");
  ASSERT_EQ(out.exit_code, 0) << out.text;
  EXPECT_NE(out.text.find("Compiling the DND system of control.dnd"), std::string::npos)
      << out.text;
  EXPECT_EQ(run_app(), "4 2\n");

  // Line 5, column 20: an unknown name.
  write(project / "control.dnd",
        "import \"scale.dnd\";\n"
        "system Control(rate: real = 2) {\n"
        "  output ramp: real = integrate(rate);\n"
        "  instance s = Scale()(u = 1);\n"
        "  output y: real = sy;\n"
        "}\n",
        true);
  out = shell(std::string(quote(DYSON_CMAKE)) + " --build " + quote(build),
              work_directory() / "error.log");
  EXPECT_NE(out.exit_code, 0);
  EXPECT_NE(out.text.find("control.dnd:5:20: error:"), std::string::npos) << out.text;
}

}  // namespace
