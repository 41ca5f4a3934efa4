#include "compiler/jit/jit_engine.hpp"

#include "compiler/jit/object_cache.hpp"
#include "compiler/jit/runtime_bitcode.hpp"

#include <llvm/ExecutionEngine/Orc/CompileUtils.h>
#include <llvm/ExecutionEngine/Orc/ExecutionUtils.h>
#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/ExecutionEngine/Orc/ThreadSafeModule.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>
#include <llvm/IR/Verifier.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Support/ErrorHandling.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Support/raw_ostream.h>
#include <llvm/Target/TargetMachine.h>
#include <llvm/Transforms/IPO/AlwaysInliner.h>
#include <llvm/Transforms/InstCombine/InstCombine.h>
#include <llvm/Transforms/Scalar/EarlyCSE.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace dyson::compiler::jit {

namespace {

std::string message(llvm::Error error) {
  std::string text;
  llvm::raw_string_ostream out(text);
  out << error;
  return out.str();
}

template <typename T>
T take(llvm::Expected<T> value, const std::string& doing) {
  if (!value) throw JitError("JIT: " + doing + ": " + message(value.takeError()));
  return std::move(*value);
}

// What the JIT is compiling, for a fatal error's message (set by JitEngine's owner).
std::mutex subject_mutex;
std::string subject = "a network";

// LLVM ends the process on an error it cannot return (its fatal errors; exceptions cannot
// cross its frames): then say what failed and where, as an internal error (exit status 2),
// instead of aborting.
void on_fatal_error(void*, const char* reason, bool) {
  std::string text = "dyson: internal error: LLVM failed while compiling ";
  {
    std::lock_guard lock(subject_mutex);
    text += subject;
  }
  text += std::string(": ") + reason +
          "\nPlease report this as a bug in Dyson (`--aot` runs it without the JIT).\n";
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::_Exit(2);
}

void initialise_llvm() {
  static std::once_flag once;
  std::call_once(once, [] {
    llvm::install_fatal_error_handler(on_fatal_error, nullptr);
    llvm::InitializeNativeTarget();
    llvm::InitializeNativeTargetAsmPrinter();
  });
}

// LLVM's -O2 pipeline, with the target's cost model; or, for a quick compile, only what
// removes the loads a statement repeats of what the statements before it stored (early CSE)
// and folds the rest (instcombine): on the 22,000-block chain that compiles in 0.05 s instead
// of -O1's 1.1 s, for steps as fast (docs/jit.md). Both inline the runtime's functions
// (runtime_bitcode.hpp): -O2's inliner, or the quick compile's always-inliner first.
llvm::Error optimise(llvm::Module& module, llvm::orc::JITTargetMachineBuilder machine,
                     bool optimised) {
  auto target = machine.createTargetMachine();
  if (!target) return target.takeError();
  llvm::LoopAnalysisManager loops;
  llvm::FunctionAnalysisManager functions;
  llvm::CGSCCAnalysisManager cgscc;
  llvm::ModuleAnalysisManager modules;
  llvm::PassBuilder builder(target->get());
  builder.registerModuleAnalyses(modules);
  builder.registerCGSCCAnalyses(cgscc);
  builder.registerFunctionAnalyses(functions);
  builder.registerLoopAnalyses(loops);
  builder.crossRegisterProxies(loops, functions, cgscc, modules);
  if (optimised) {
    builder.buildPerModuleDefaultPipeline(llvm::OptimizationLevel::O2).run(module, modules);
    return llvm::Error::success();
  }
  llvm::FunctionPassManager quick;
  quick.addPass(llvm::EarlyCSEPass(/*UseMemorySSA=*/true));
  quick.addPass(llvm::InstCombinePass());
  llvm::ModulePassManager pipeline;
  pipeline.addPass(llvm::AlwaysInlinerPass(/*InsertLifetimeIntrinsics=*/false));
  pipeline.addPass(llvm::createModuleToFunctionPassAdaptor(std::move(quick)));
  pipeline.run(module, modules);
  return llvm::Error::success();
}

// A module's aliases (network_kernels' ABI names) become the JIT's own, ORC re-exports of the
// functions they name, and leave the module: the compiled code then has one symbol per
// function, under its own name, which is the one perf and gdb show (of two symbols at one
// address, gdb shows either).
llvm::Error move_aliases(llvm::orc::LLJIT& jit, llvm::Module& module) {
  llvm::orc::SymbolAliasMap aliases;
  for (auto& alias : llvm::make_early_inc_range(module.aliases())) {
    aliases[jit.mangleAndIntern(alias.getName())] = {
        jit.mangleAndIntern(alias.getAliaseeObject()->getName()),
        llvm::JITSymbolFlags::fromGlobalValue(alias)};
    alias.eraseFromParent();
  }
  if (aliases.empty()) return llvm::Error::success();
  return jit.getMainJITDylib().define(llvm::orc::symbolAliases(std::move(aliases)));
}

}  // namespace

struct JitEngine::State {
  std::unique_ptr<ObjectCache> cache;  // outlives the JIT, whose compilers store into it
  std::unique_ptr<llvm::orc::LLJIT> jit;
  int cached_modules = 0;
};

JitEngine::JitEngine(const JitSettings& settings) : state_(std::make_unique<State>()) {
  initialise_llvm();
  auto machine = take(llvm::orc::JITTargetMachineBuilder::detectHost(), "detecting the host");
  machine.setCodeGenOptLevel(settings.optimised ? llvm::CodeGenOpt::Default
                                                : llvm::CodeGenOpt::None);
  llvm::orc::LLJITBuilder builder;
  builder.setJITTargetMachineBuilder(machine).setNumCompileThreads(
      static_cast<unsigned>(std::max(settings.threads, 0)));
  if (!settings.cache_directory.empty()) {
    // The key hashes a module before the runtime is linked into it: the runtime's own hash
    // stands for it.
    state_->cache = std::make_unique<ObjectCache>(
        settings.cache_directory, std::string(settings.optimised ? "optimised" : "quick") +
                                      " runtime " + runtime_bitcode_hash());
    builder.setCompileFunctionCreator(
        [cache = state_->cache.get()](llvm::orc::JITTargetMachineBuilder target)
            -> llvm::Expected<std::unique_ptr<llvm::orc::IRCompileLayer::IRCompiler>> {
          return std::make_unique<llvm::orc::ConcurrentIRCompiler>(std::move(target), cache);
        });
  }
  state_->jit = take(builder.create(), "creating the JIT");
  attach_profilers(*state_->jit, settings.profiling);
  // Each module gets the runtime's functions it calls, and is optimised, on the thread that
  // compiles it.
  state_->jit->getIRTransformLayer().setTransform(
      [machine, optimised = settings.optimised](llvm::orc::ThreadSafeModule module,
                                                const llvm::orc::MaterializationResponsibility&)
          -> llvm::Expected<llvm::orc::ThreadSafeModule> {
        llvm::Error error = module.withModuleDo([&](llvm::Module& m) -> llvm::Error {
          if (auto linked = link_runtime(m)) return linked;
          return optimise(m, machine, optimised);
        });
        if (error) return error;
        return module;
      });
  // Generated code calls libm: the process's own symbols.
  state_->jit->getMainJITDylib().addGenerator(
      take(llvm::orc::DynamicLibrarySearchGenerator::GetForCurrentProcess(
               state_->jit->getDataLayout().getGlobalPrefix()),
           "finding the process's symbols"));
}

JitEngine::~JitEngine() = default;

void JitEngine::set_subject(const std::string& what) {
  std::lock_guard lock(subject_mutex);
  subject = what;
}

void JitEngine::define(const std::string& name, void* address) {
  llvm::orc::SymbolMap symbols;
  symbols[state_->jit->mangleAndIntern(name)] =
      llvm::JITEvaluatedSymbol(llvm::pointerToJITTargetAddress(address),
                               llvm::JITSymbolFlags::Exported | llvm::JITSymbolFlags::Callable);
  if (auto error = state_->jit->getMainJITDylib().define(llvm::orc::absoluteSymbols(symbols))) {
    throw JitError("JIT: defining '" + name + "': " + message(std::move(error)));
  }
}

void JitEngine::add(std::unique_ptr<llvm::Module> module,
                    std::unique_ptr<llvm::LLVMContext> context) {
  module->setDataLayout(state_->jit->getDataLayout());
  module->setTargetTriple(state_->jit->getTargetTriple().str());
  if (auto error = move_aliases(*state_->jit, *module)) {
    throw JitError("JIT: defining a module's aliases: " + message(std::move(error)));
  }
  if (state_->cache) {
    if (auto object = state_->cache->find(state_->cache->key(*module))) {
      if (auto error = state_->jit->addObjectFile(std::move(object))) {
        throw JitError("JIT: adding a cached object: " + message(std::move(error)));
      }
      ++state_->cached_modules;
      return;
    }
  }
  std::string problems;
  llvm::raw_string_ostream problem_stream(problems);
  if (llvm::verifyModule(*module, &problem_stream)) {
    throw JitError("JIT: the generated module is not valid LLVM IR: " + problem_stream.str());
  }
  if (auto error = state_->jit->addIRModule(
          llvm::orc::ThreadSafeModule(std::move(module), std::move(context)))) {
    throw JitError("JIT: adding a module: " + message(std::move(error)));
  }
}

int JitEngine::cached_modules() const {
  return state_->cached_modules;
}

std::vector<void*> JitEngine::lookup(const std::vector<std::string>& names) {
  // Each name once: ORC's lookup does not expect a symbol twice in one set.
  llvm::orc::SymbolLookupSet wanted;
  llvm::DenseSet<llvm::orc::SymbolStringPtr> seen;
  for (const auto& name : names) {
    auto symbol = state_->jit->mangleAndIntern(name);
    if (seen.insert(symbol).second) wanted.add(std::move(symbol));
  }
  auto& session = state_->jit->getExecutionSession();
  const auto found = take(
      session.lookup(llvm::orc::makeJITDylibSearchOrder(&state_->jit->getMainJITDylib()), wanted),
      "compiling the network's kernels");
  std::vector<void*> addresses;
  for (const auto& name : names) {
    const auto symbol = found.find(state_->jit->mangleAndIntern(name));
    if (symbol == found.end()) throw JitError("JIT: no symbol '" + name + "'");
    addresses.push_back(reinterpret_cast<void*>(symbol->second.getAddress()));
  }
  return addresses;
}

}  // namespace dyson::compiler::jit
