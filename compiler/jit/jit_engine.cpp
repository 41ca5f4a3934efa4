#include "compiler/jit/jit_engine.hpp"

#include <llvm/ExecutionEngine/Orc/ExecutionUtils.h>
#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/ExecutionEngine/Orc/ThreadSafeModule.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>
#include <llvm/IR/Verifier.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Support/raw_ostream.h>
#include <llvm/Target/TargetMachine.h>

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
T take(llvm::Expected<T> value, const char* doing) {
  if (!value) throw JitError(std::string("JIT: ") + doing + ": " + message(value.takeError()));
  return std::move(*value);
}

void initialise_llvm() {
  static std::once_flag once;
  std::call_once(once, [] {
    llvm::InitializeNativeTarget();
    llvm::InitializeNativeTargetAsmPrinter();
  });
}

}  // namespace

struct JitEngine::State {
  std::unique_ptr<llvm::orc::LLJIT> jit;
  std::unique_ptr<llvm::TargetMachine> target;  // for the optimiser's cost model
};

JitEngine::JitEngine() : state_(std::make_unique<State>()) {
  initialise_llvm();
  auto machine = take(llvm::orc::JITTargetMachineBuilder::detectHost(), "detecting the host");
  state_->target = take(machine.createTargetMachine(), "creating the target machine");
  state_->jit = take(llvm::orc::LLJITBuilder().setJITTargetMachineBuilder(machine).create(),
                     "creating the JIT");
  // Generated code calls libm and the runtime's C ABI: the process's own symbols.
  state_->jit->getMainJITDylib().addGenerator(
      take(llvm::orc::DynamicLibrarySearchGenerator::GetForCurrentProcess(
               state_->jit->getDataLayout().getGlobalPrefix()),
           "finding the process's symbols"));
}

JitEngine::~JitEngine() = default;

void JitEngine::add(std::unique_ptr<llvm::Module> module,
                    std::unique_ptr<llvm::LLVMContext> context) {
  module->setDataLayout(state_->jit->getDataLayout());
  module->setTargetTriple(state_->jit->getTargetTriple().str());
  std::string problems;
  llvm::raw_string_ostream problem_stream(problems);
  if (llvm::verifyModule(*module, &problem_stream)) {
    throw JitError("JIT: the generated module is not valid LLVM IR: " + problem_stream.str());
  }
  llvm::LoopAnalysisManager loops;
  llvm::FunctionAnalysisManager functions;
  llvm::CGSCCAnalysisManager cgscc;
  llvm::ModuleAnalysisManager modules;
  llvm::PassBuilder builder(state_->target.get());
  builder.registerModuleAnalyses(modules);
  builder.registerCGSCCAnalyses(cgscc);
  builder.registerFunctionAnalyses(functions);
  builder.registerLoopAnalyses(loops);
  builder.crossRegisterProxies(loops, functions, cgscc, modules);
  builder.buildPerModuleDefaultPipeline(llvm::OptimizationLevel::O2).run(*module, modules);
  if (auto error = state_->jit->addIRModule(
          llvm::orc::ThreadSafeModule(std::move(module), std::move(context)))) {
    throw JitError("JIT: adding a module: " + message(std::move(error)));
  }
}

void JitEngine::define(const std::string& name, void* address) {
  llvm::orc::SymbolMap symbols;
  symbols[state_->jit->mangleAndIntern(name)] = llvm::JITEvaluatedSymbol(
      llvm::pointerToJITTargetAddress(address),
      llvm::JITSymbolFlags::Exported | llvm::JITSymbolFlags::Callable);
  if (auto error = state_->jit->getMainJITDylib().define(llvm::orc::absoluteSymbols(symbols))) {
    throw JitError("JIT: defining '" + name + "': " + message(std::move(error)));
  }
}

void* JitEngine::lookup(const std::string& name) {
  const auto symbol = take(state_->jit->lookup(name), ("looking up '" + name + "'").c_str());
  return reinterpret_cast<void*>(symbol.getAddress());
}

}  // namespace dyson::compiler::jit
