// `cpack -G DEB`: the package declares what it needs (the shared libraries' packages, found by
// dpkg-shlibdeps, and the compiler and headers `dyson build` uses), holds the install tree under
// /usr, and, unpacked anywhere, its `dyson` runs an example; where that is safe (root, apt-get,
// no Dyson package installed already), `apt-get install ./dyson_*.deb` installs it, its `dyson`
// runs an example, and the package is purged again.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>

#include "tests/install/install_tree.hpp"

namespace {

namespace fs = std::filesystem;
using dyson::test_install::clean_environment;
using dyson::test_install::quote;
using dyson::test_install::shell;
using dyson::test_install::work_directory;

// The package of this build, made once per test process; empty if cpack failed (it says why).
const fs::path& debian_package() {
  static const fs::path deb = [] {
    const fs::path out = work_directory() / "deb";
    const auto packed =
        shell(std::string(quote(DYSON_CPACK)) + " -G DEB --config " +
                  quote(fs::path(DYSON_BINARY_DIR) / "CPackConfig.cmake") + " -B " + quote(out),
              work_directory() / "cpack.log");
    fs::path found;
    for (const auto& entry : fs::directory_iterator(out)) {
      if (entry.path().extension() == ".deb") found = entry.path();
    }
    if (packed.exit_code != 0 || found.empty()) ADD_FAILURE() << "cpack failed:\n" << packed.text;
    return found;
  }();
  return deb;
}

// `dyson run` of the pendulum example with the `dyson` at `executable`; its exit status.
int run_pendulum(const fs::path& executable, const std::string& name) {
  const auto run =
      shell(clean_environment() + "cd " + quote(DYSON_SOURCE_DIR) + " && " + quote(executable) +
                " run examples/pendulum/pendulum.dnd --until 1 --trace " +
                quote(work_directory() / (name + ".csv")),
            work_directory() / (name + ".log"));
  EXPECT_TRUE(fs::is_regular_file(work_directory() / (name + ".csv"))) << run.text;
  return run.exit_code;
}

TEST(DebianPackage, DeclaresDependenciesAndRunsUnpacked) {
  const fs::path deb = debian_package();
  ASSERT_FALSE(deb.empty());
  EXPECT_EQ(deb.filename().string().rfind(std::string("dyson_") + DYSON_VERSION + "_", 0), 0u)
      << deb;

  const auto info = shell("dpkg-deb -f " + quote(deb) + " Depends", work_directory() / "info.log");
  ASSERT_EQ(info.exit_code, 0) << info.text;
  // By hand: what `dyson build` runs and links; from dpkg-shlibdeps: CVODE, urdfdom, fmt's
  // shared library, the C++ runtime.
  for (const char* package : {"g++", "libfmt-dev", "libeigen3-dev", "libsundials-cvode",
                              "liburdfdom-model", "libstdc++6"}) {
    EXPECT_NE(info.text.find(package), std::string::npos) << package << " in " << info.text;
  }

  const auto contents = shell("dpkg-deb -c " + quote(deb), work_directory() / "contents.log");
  for (const char* file :
       {"./usr/bin/dyson", "./usr/lib/cmake/Dyson/DysonConfig.cmake",
        "./usr/lib/cmake/Dyson/DysonNetwork.cmake", "./usr/share/dyson/lib/lljc.dnd",
        "./usr/share/dyson/viewer/index.html", "./usr/include/dyson/runtime/network.hpp"}) {
    EXPECT_NE(contents.text.find(file), std::string::npos) << file;
  }

  const fs::path root = work_directory() / "unpacked";
  ASSERT_EQ(
      shell("dpkg-deb -x " + quote(deb) + " " + quote(root), work_directory() / "x.log").exit_code,
      0);
  EXPECT_EQ(run_pendulum(root / "usr" / "bin" / "dyson", "unpacked"), 0);
}

// What a user does on a clean Debian 12 machine. Only where it changes nothing lasting: as
// root, with apt-get, no Dyson package installed before (the package is purged after, whatever
// happened), and not turned off by DYSON_TEST_NO_APT_INSTALL=1. Nothing else runs meanwhile
// (the CTest test is RUN_SERIAL), and Dyson's tests use the build tree's dyson, never /usr's.
TEST(DebianPackage, InstallsWithAptGetAndRuns) {
  if (const char* off = std::getenv("DYSON_TEST_NO_APT_INSTALL"); off && *off == '1') {
    GTEST_SKIP() << "DYSON_TEST_NO_APT_INSTALL=1";
  }
  if (::geteuid() != 0) GTEST_SKIP() << "apt-get install needs root";
  const fs::path log = work_directory() / "apt.log";
  if (shell("command -v apt-get", log).exit_code != 0) GTEST_SKIP() << "no apt-get";
  if (shell("dpkg-query -W -f='${Status}' dyson | grep -q 'install ok installed'", log).exit_code ==
      0) {
    GTEST_SKIP() << "a dyson package is installed already; it is left as it is";
  }
  const fs::path deb = debian_package();
  ASSERT_FALSE(deb.empty());
  struct Purge {
    fs::path log;
    ~Purge() {
      shell("DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=120 purge -y -qq dyson",
            log);
    }
  } purge{work_directory() / "purge.log"};
  // apt-get reads a local package only from a path that starts with '/' or "./".
  const auto installed =
      shell("DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=120 install -y -qq " +
                quote(fs::absolute(deb)),
            work_directory() / "apt-install.log");
  ASSERT_EQ(installed.exit_code, 0) << installed.text;
  const auto version = shell("/usr/bin/dyson --version", work_directory() / "apt-version.log");
  EXPECT_EQ(version.text,
            std::string("dyson ") + DYSON_VERSION + " (git " + DYSON_GIT_REVISION + ")\n");
  EXPECT_EQ(run_pendulum("/usr/bin/dyson", "apt"), 0);
}

}  // namespace
