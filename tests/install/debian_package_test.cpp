// `cpack -G DEB`: the package declares what it needs (the shared libraries' packages, found by
// dpkg-shlibdeps, and the compiler and headers `dyson build` uses), holds the install tree under
// /usr, and, unpacked anywhere, its `dyson` runs an example. (apt-get install of it would
// replace the machine's Dyson for every other test; unpacking shows the same files work.)
#include <gtest/gtest.h>

#include "tests/install/install_tree.hpp"

namespace {

namespace fs = std::filesystem;
using dyson::test_install::clean_environment;
using dyson::test_install::quote;
using dyson::test_install::shell;
using dyson::test_install::work_directory;

TEST(DebianPackage, DeclaresDependenciesAndRunsUnpacked) {
  const fs::path out = work_directory() / "deb";
  const auto packed =
      shell(std::string(quote(DYSON_CPACK)) + " -G DEB --config " +
                quote(fs::path(DYSON_BINARY_DIR) / "CPackConfig.cmake") + " -B " + quote(out),
            work_directory() / "cpack.log");
  ASSERT_EQ(packed.exit_code, 0) << packed.text;
  fs::path deb;
  for (const auto& entry : fs::directory_iterator(out)) {
    if (entry.path().extension() == ".deb") deb = entry.path();
  }
  ASSERT_FALSE(deb.empty()) << packed.text;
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
  const auto run = shell(clean_environment() + "cd " + quote(DYSON_SOURCE_DIR) + " && " +
                             quote(root / "usr" / "bin" / "dyson") +
                             " run examples/pendulum/pendulum.dnd --until 1 --trace " +
                             quote(work_directory() / "deb.csv"),
                         work_directory() / "deb-run.log");
  EXPECT_EQ(run.exit_code, 0) << run.text;
  EXPECT_TRUE(fs::is_regular_file(work_directory() / "deb.csv"));
}

}  // namespace
