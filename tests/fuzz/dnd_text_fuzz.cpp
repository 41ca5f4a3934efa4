// Fuzz target: any bytes as a DND file, through every step `dyson emit` and `dyson graph` take
// (parse, check, elaborate, schedule, emit C++ and DOT). A user error must come out as
// diagnostics; a crash, a hang, a leak or an escaping exception (InternalError included) is a
// finding. The file sits beside the examples' models and terrains, so that inputs grown from the
// examples reach plant lowering, and imports find the block library.
#include "compiler/driver/compilation.hpp"
#include "tests/fuzz/scratch_folder.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <sstream>

namespace {

struct ExampleFolder {
  dyson::fuzz::ScratchFolder scratch;
  ExampleFolder() {
    for (const char* example : {"hopper", "pendulum", "cartpole", "biped"}) {
      const auto dir = std::filesystem::path(DYSON_SOURCE_DIR) / "examples" / example;
      for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const auto extension = entry.path().extension();
        if (extension == ".urdf" || extension == ".json") scratch.link(entry.path());
      }
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ExampleFolder folder;
  const auto file = folder.scratch.write("input.dnd", data, size);
  dyson::compiler::CompileOptions options;
  options.library_path = {std::filesystem::path(DYSON_SOURCE_DIR) / "lib"};
  dyson::compiler::Compilation compilation(options);
  if (compilation.load(file) && compilation.check()) {
    if (auto network = compilation.network()) {
      const std::string cpp = compilation.emit(*network);
      const std::string dot = compilation.emit_graph(*network);
      const auto source_dot = compilation.source_graph("", {-1}, {});
      (void)cpp;
      (void)dot;
      (void)source_dot;
    }
  }
  std::ostringstream messages;
  compilation.diagnostics().print(messages);
  return 0;
}
