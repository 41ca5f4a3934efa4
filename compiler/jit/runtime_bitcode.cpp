#include "compiler/jit/runtime_bitcode.hpp"

#include "compiler/driver/content_hash.hpp"

#include <llvm/Bitcode/BitcodeReader.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/Linker/Linker.h>
#include <llvm/Support/MemoryBuffer.h>
#include <llvm/Transforms/IPO/Internalize.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace dyson::compiler::jit {

// The bytes, in a source file that CMake writes from the bitcode (jit/embed_bitcode.cmake).
extern const unsigned char kRuntimeBitcode[];
extern const std::size_t kRuntimeBitcodeSize;

namespace {

// The module, its functions' bodies read only when the linker takes them.
llvm::Expected<std::unique_ptr<llvm::Module>> parse(llvm::LLVMContext& context) {
  return llvm::getLazyBitcodeModule(
      llvm::MemoryBufferRef(llvm::StringRef(runtime_bitcode().data(), runtime_bitcode().size()),
                            "runtime/dnd_abi.cpp"),
      context);
}

// The functions the bitcode defines, read once, so that a module calling none of them is left
// alone without reading the bitcode; or why the bitcode cannot be read.
struct Definitions {
  std::vector<std::string> names;
  std::string error;
};

const Definitions& definitions() {
  static const Definitions found = [] {
    Definitions d;
    llvm::LLVMContext context;
    auto runtime = parse(context);
    if (!runtime) {
      d.error = llvm::toString(runtime.takeError());
      return d;
    }
    for (const llvm::Function& f : **runtime) {
      if (!f.isDeclaration()) d.names.push_back(f.getName().str());
    }
    return d;
  }();
  return found;
}

llvm::Error failure(const std::string& what) {
  return llvm::make_error<llvm::StringError>("the runtime's bitcode: " + what,
                                             llvm::inconvertibleErrorCode());
}

}  // namespace

std::string_view runtime_bitcode() {
  return {reinterpret_cast<const char*>(kRuntimeBitcode), kRuntimeBitcodeSize};
}

const std::string& runtime_bitcode_hash() {
  static const std::string hash = hex(fnv1a(runtime_bitcode()));
  return hash;
}

llvm::Error link_runtime(llvm::Module& module) {
  const Definitions& defined = definitions();
  if (!defined.error.empty()) return failure(defined.error);
  const bool needed = std::any_of(defined.names.begin(), defined.names.end(), [&](const auto& n) {
    const llvm::Function* f = module.getFunction(n);
    return f != nullptr && f->isDeclaration();
  });
  if (!needed) return llvm::Error::success();
  auto parsed = parse(module.getContext());
  if (!parsed) return parsed.takeError();
  llvm::Module& runtime = **parsed;
  // Compiled as the kernels are, for the host: without clang's string attributes (its target CPU
  // and features for baseline x86-64, its minimum vector width, ...), which would keep the
  // functions from inlining into kernels for a newer CPU and cost each module a target of their
  // own; and with the module's target, which also spares the linker's warning about two triples.
  runtime.setTargetTriple(module.getTargetTriple());
  runtime.setDataLayout(module.getDataLayout());
  // clang's module flags (PIC and PIE levels, unwind tables) say how clang compiled its own
  // object, not how the JIT compiles the kernels.
  if (llvm::NamedMDNode* flags = runtime.getModuleFlagsMetadata()) {
    runtime.eraseNamedMetadata(flags);
  }
  for (llvm::Function& f : runtime) {
    const llvm::AttributeSet clang_attributes = f.getAttributes().getFnAttrs();
    for (const llvm::Attribute& a : clang_attributes) {
      if (a.isStringAttribute()) f.removeFnAttr(a.getKindAsString());
    }
    if (!f.isDeclaration()) {
      f.removeFnAttr(llvm::Attribute::NoInline);
      f.removeFnAttr(llvm::Attribute::OptimizeNone);
      f.addFnAttr(llvm::Attribute::AlwaysInline);
    }
  }
  // Only what the module calls, made internal: each module has its own copy (modules are
  // compiled apart, on threads, each in its own context), and a copy inlined everywhere is
  // deleted.
  const bool failed =
      llvm::Linker::linkModules(module, std::move(*parsed), llvm::Linker::LinkOnlyNeeded,
                                [](llvm::Module& linked, const llvm::StringSet<>& from_runtime) {
                                  llvm::internalizeModule(linked, [&](const llvm::GlobalValue& g) {
                                    return !g.hasName() || !from_runtime.count(g.getName());
                                  });
                                });
  if (failed) {
    return failure("linking it into module '" + module.getModuleIdentifier() + "' failed");
  }
  return llvm::Error::success();
}

}  // namespace dyson::compiler::jit
