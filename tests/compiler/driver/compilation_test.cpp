// Loading a program (issue 12, class 1): imports are followed without recursion, so a chain of
// 5,000 files that each import the next loads on a small stack; the main file comes first and
// every file once.
#include "compiler/driver/compilation.hpp"
#include "tests/compiler/small_stack.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

TEST(Compilation, LongImportChainLoadsWithoutRecursion) {
  const int files = 5000;
  const fs::path dir = fs::path(DYSON_TEST_WORK_DIR) / "import_chain";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int k = 1; k < files; ++k) {
    std::ofstream(dir / ("m" + std::to_string(k) + ".dnd"))
        << (k + 1 < files ? "import \"m" + std::to_string(k + 1) + ".dnd\";\n" : "") << "module M"
        << k << " {\n  input u: real;\n  output y: real = u + " << k << ";\n}\n";
  }
  std::ofstream(dir / "main.dnd") << "import \"m1.dnd\";\nsystem S(a: real = 1) {\n"
                                  << "  instance i = M" << files - 1
                                  << "(a);\n  output x: real = i.y;\n}\n";
  bool elaborated = false;
  std::size_t modules = 0;
  std::string first_module;
  dyson::compiler::testing::on_small_stack(dyson::compiler::testing::kSmallStack, [&] {
    dyson::compiler::Compilation c({dyson::compiler::default_library_path(), ""});
    elaborated = c.load(dir / "main.dnd") && c.check() && c.network().has_value();
    modules = c.program().modules.size();
    if (modules > 0) first_module = c.program().modules.front()->name;
  });
  EXPECT_TRUE(elaborated);
  EXPECT_EQ(modules, static_cast<std::size_t>(files));
  EXPECT_EQ(first_module, "S");
}

}  // namespace
