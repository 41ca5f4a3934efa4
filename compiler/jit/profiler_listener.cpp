#include "compiler/jit/profiler_listener.hpp"

#include <llvm/ExecutionEngine/JITEventListener.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/ExecutionEngine/Orc/RTDyldObjectLinkingLayer.h>
#include <llvm/Object/ObjectFile.h>
#include <llvm/Object/SymbolSize.h>
#include <llvm/Support/Casting.h>
#include <llvm/Support/Error.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <string_view>

namespace dyson::compiler::jit {

namespace {

void warn(const std::string& text) {
  const std::string line = "dyson: warning: " + text + "\n";
  std::fwrite(line.data(), 1, line.size(), stderr);
}

// The value, or nothing (an error LLVM returns is dropped: a symbol it cannot describe is left
// unnamed).
template <typename T>
bool get(llvm::Expected<T> value, T& out) {
  if (!value) {
    llvm::consumeError(value.takeError());
    return false;
  }
  out = std::move(*value);
  return true;
}

// perf's map of code outside any file (tools/perf/Documentation/jit-interface.txt): a line
// "START SIZE name" per function, in hex, in /tmp/perf-<pid>.map. perf reads it when it reports,
// so that it only has to be complete by then; it is flushed after each object all the same, in
// case the process dies. LLVM's own perf listener writes perf's jitdump format instead, which
// needs `perf record -k mono` and `perf inject --jit`, and keeps the pid it first saw, which a
// forked child (--watch) does not share; this map needs nothing but `perf record`.
class PerfMapListener final : public llvm::JITEventListener {
 public:
  void notifyObjectLoaded(ObjectKey, const llvm::object::ObjectFile& object,
                          const llvm::RuntimeDyld::LoadedObjectInfo& loaded) override {
    std::string lines;
    for (const auto& [symbol, size] : llvm::object::computeSymbolSizes(object)) {
      // A function's one symbol (the ABI names are the JIT's aliases, not the code's:
      // jit_engine.hpp), so one line per function, under the name that says what it is.
      llvm::object::SymbolRef::Type type{};
      if (size == 0 || !get(symbol.getType(), type) ||
          type != llvm::object::SymbolRef::ST_Function) {
        continue;
      }
      llvm::StringRef name;
      llvm::object::section_iterator section = object.section_end();
      std::uint64_t offset = 0;
      if (!get(symbol.getName(), name) || !get(symbol.getSection(), section) ||
          section == object.section_end() || !get(symbol.getAddress(), offset)) {
        continue;
      }
      const std::uint64_t base = loaded.getSectionLoadAddress(*section);
      if (base == 0) continue;  // a section that was not loaded
      char range[48];
      std::snprintf(range, sizeof range, "%" PRIx64 " %" PRIx64 " ",
                    base + offset - section->getAddress(), size);
      lines += range;
      lines += name.str();
      lines += '\n';
    }
    append(lines);
  }

 private:
  void append(const std::string& lines) {
    std::lock_guard lock(mutex_);
    const pid_t pid = ::getpid();
    struct stat status {};
    const bool deleted =
        file_ != nullptr && ::fstat(::fileno(file_), &status) == 0 && status.st_nlink == 0;
    if (pid != pid_ || deleted) {
      // The first object of this process, or of a forked child, which maps its own code: a new
      // map, replacing one a process of the same pid left. A map deleted meanwhile (a test that
      // read it) is begun again, not written on unseen.
      if (file_ != nullptr) std::fclose(file_);  // the parent's copy, flushed: nothing is lost
      const std::string path = "/tmp/perf-" + std::to_string(pid) + ".map";
      file_ = std::fopen(path.c_str(), "w");
      pid_ = pid;
      if (file_ == nullptr) {
        warn("cannot write " + path + " ($DYSON_JIT_PROFILE=perf): " + std::strerror(errno));
      }
    }
    if (file_ == nullptr) return;
    std::fwrite(lines.data(), 1, lines.size(), file_);
    std::fflush(file_);
  }

  std::mutex mutex_;  // objects are loaded on the compile threads, of several engines
  pid_t pid_ = 0;     // whose map file_ is
  std::FILE* file_ = nullptr;
};

}  // namespace

JitProfiling JitProfiling::from_environment() {
  JitProfiling profiling;
  const char* value = std::getenv("DYSON_JIT_PROFILE");
  if (value == nullptr) return profiling;
  const std::string_view list(value);
  std::string unknown;
  for (std::size_t start = 0; start <= list.size();) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string_view word = list.substr(start, comma - start);
    if (word == "perf" || word == "all") profiling.perf_map = true;
    if (word == "gdb" || word == "all") profiling.gdb = true;
    if (!word.empty() && word != "perf" && word != "gdb" && word != "all") {
      unknown = std::string(word);
    }
    start = comma + 1;
  }
  if (!unknown.empty()) {
    static std::once_flag once;
    std::call_once(once, [&] {
      warn("$DYSON_JIT_PROFILE: '" + unknown + "' is not perf, gdb or all; it is ignored");
    });
  }
  return profiling;
}

void attach_profilers(llvm::orc::LLJIT& jit, const JitProfiling& profiling) {
  if (!profiling.perf_map && !profiling.gdb) return;
  // LLJIT links with RuntimeDyld on ELF hosts (LLVM 14 uses JITLink only on Mach-O), whose
  // layer is the one that tells JITEventListeners.
  auto* layer = llvm::dyn_cast<llvm::orc::RTDyldObjectLinkingLayer>(&jit.getObjLinkingLayer());
  if (layer == nullptr) {
    warn("$DYSON_JIT_PROFILE: this JIT's linker cannot tell a profiler about its code");
    return;
  }
  if (profiling.perf_map) {
    // Never destroyed: an engine may be torn down after static destructors have run, and its
    // layer would tell a destroyed listener.
    static auto* perf_map = new PerfMapListener;
    layer->registerJITEventListener(*perf_map);
  }
  // LLVM's: one per process, which gdb's JIT interface (__jit_debug_register_code) expects.
  if (profiling.gdb) {
    layer->registerJITEventListener(*llvm::JITEventListener::createGDBRegistrationListener());
  }
}

}  // namespace dyson::compiler::jit
