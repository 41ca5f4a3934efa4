// Fuzz target: bytes as the decisions of the valid-program generator (dnd_generator.hpp), so
// that libFuzzer explores valid DND rather than syntax errors. Each program must load and check
// with no error, elaborate into a network, and emit the same C++ in two fresh Compilations. A
// program refused, an emit that differs, or an exception (InternalError included) is a finding:
// the program and its diagnostics are printed before abort(), and the fault is the generator's
// or the compiler's.
#include "compiler/driver/compilation.hpp"
#include "tests/fuzz/dnd_generator.hpp"
#include "tests/fuzz/scratch_folder.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>

namespace {

// The C++ that one fresh Compilation emits for `file`, or nullopt after printing why it failed.
std::optional<std::string> emit(const std::filesystem::path& file, std::string& messages) {
  dyson::compiler::CompileOptions options;
  options.library_path = {std::filesystem::path(DYSON_SOURCE_DIR) / "lib"};
  dyson::compiler::Compilation compilation(options);
  std::optional<std::string> cpp;
  if (compilation.load(file) && compilation.check()) {
    if (auto network = compilation.network()) cpp = compilation.emit(*network);
  }
  std::ostringstream text;
  compilation.diagnostics().print(text);
  messages = text.str();
  if (compilation.diagnostics().error_count() > 0) return std::nullopt;
  return cpp;
}

[[noreturn]] void finding(const char* what, const std::string& program,
                          const std::string& messages) {
  std::fprintf(stderr, "dnd_programs: %s\n---- program ----\n%s---- diagnostics ----\n%s\n", what,
               program.c_str(), messages.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dyson::fuzz::ScratchFolder folder;
  dyson::fuzz::ByteChoices choices(data, size);
  const std::string program = dyson::fuzz::generate_program(choices);
  const auto file = folder.write(
      "generated.dnd", reinterpret_cast<const std::uint8_t*>(program.data()), program.size());
  std::string messages;
  const auto first = emit(file, messages);
  if (!first) finding("a generated program is refused", program, messages);
  const auto second = emit(file, messages);
  if (!second) finding("a generated program is refused the second time", program, messages);
  if (*first != *second) finding("two emits of one program differ", program, messages);
  return 0;
}
