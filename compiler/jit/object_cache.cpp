#include "compiler/jit/object_cache.hpp"

#include "compiler/driver/content_hash.hpp"
#include "compiler/version.hpp"

#include <llvm/Bitcode/BitcodeWriter.h>
#include <llvm/Config/llvm-config.h>
#include <llvm/Object/ObjectFile.h>
#include <llvm/Support/Host.h>
#include <llvm/Support/raw_ostream.h>

#include <iostream>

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
    : cache_(std::move(directory), cache_size_limit(std::cerr)),
      folder_(cache_.root() / kJitFolder),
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
  const fs::path path = folder_ / (key + ".o");
  auto buffer = llvm::MemoryBuffer::getFile(path.string());
  if (!buffer) return nullptr;
  // A file that is no object file (damaged by hand) is no entry.
  auto object = llvm::object::ObjectFile::createObjectFile((*buffer)->getMemBufferRef());
  if (!object) {
    llvm::consumeError(object.takeError());
    return nullptr;
  }
  mark_used(path);
  return std::move(*buffer);
}

void ObjectCache::notifyObjectCompiled(const llvm::Module* module, llvm::MemoryBufferRef object) {
  const std::string key = module->getModuleIdentifier();
  if (key.empty()) return;
  std::error_code ec;
  fs::create_directories(folder_, ec);
  const fs::path entry = folder_ / (key + ".o");
  if (write_entry_file(entry, {object.getBufferStart(), object.getBufferSize()})) {
    cache_.added(entry, object.getBufferSize());
  }
}

}  // namespace dyson::compiler::jit
