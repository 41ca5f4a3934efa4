#include "compiler/jit/object_cache.hpp"

#include "compiler/driver/content_hash.hpp"
#include "compiler/version.hpp"

#include <llvm/Bitcode/BitcodeWriter.h>
#include <llvm/Config/llvm-config.h>
#include <llvm/Object/ObjectFile.h>
#include <llvm/Support/Host.h>
#include <llvm/Support/raw_ostream.h>

#include <unistd.h>

#include <atomic>
#include <fstream>

namespace dyson::compiler::jit {

namespace fs = std::filesystem;

namespace {

std::string host() {
  std::string text = llvm::sys::getHostCPUName().str();
  llvm::StringMap<bool> features;
  if (llvm::sys::getHostCPUFeatures(features)) {
    for (const auto& f : features) text += (f.getValue() ? " +" : " -") + f.getKey().str();
  }
  return text;
}

}  // namespace

ObjectCache::ObjectCache(fs::path directory, std::string settings)
    : directory_(std::move(directory)),
      settings_(std::move(settings) + " llvm " LLVM_VERSION_STRING " dyson " + kVersion + " " +
                host()) {}

std::string ObjectCache::key(llvm::Module& module) const {
  // The module as bitcode: all of it, written several times faster than as text.
  llvm::SmallVector<char, 0> bitcode;
  llvm::raw_svector_ostream out(bitcode);
  llvm::WriteBitcodeToFile(module, out);
  const std::string_view text(bitcode.data(), bitcode.size());
  const std::string k = hex(fnv1a(text, fnv1a(settings_))) + "-" + std::to_string(text.size());
  module.setModuleIdentifier(k);
  return k;
}

std::unique_ptr<llvm::MemoryBuffer> ObjectCache::find(const std::string& key) const {
  auto buffer = llvm::MemoryBuffer::getFile((directory_ / (key + ".o")).string());
  if (!buffer) return nullptr;
  // A file that is no object file (damaged by hand) is no entry.
  auto object = llvm::object::ObjectFile::createObjectFile((*buffer)->getMemBufferRef());
  if (!object) {
    llvm::consumeError(object.takeError());
    return nullptr;
  }
  return std::move(*buffer);
}

void ObjectCache::notifyObjectCompiled(const llvm::Module* module, llvm::MemoryBufferRef object) {
  static std::atomic<unsigned> counter{0};
  const std::string key = module->getModuleIdentifier();
  if (key.empty()) return;
  std::error_code ec;
  fs::create_directories(directory_, ec);
  const fs::path final_path = directory_ / (key + ".o");
  const fs::path partial = directory_ / (key + ".o." + std::to_string(::getpid()) + "." +
                                         std::to_string(counter++) + ".partial");
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out.write(object.getBufferStart(), static_cast<std::streamsize>(object.getBufferSize()));
    out.close();
    if (!out) {
      fs::remove(partial, ec);
      return;
    }
  }
  fs::rename(partial, final_path, ec);
  if (ec) fs::remove(partial, ec);
}

}  // namespace dyson::compiler::jit
