#include "compiler/jit/object_cache.hpp"

#include "compiler/version.hpp"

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

// 64-bit FNV-1a: a cache key, not a security measure.
std::uint64_t fnv1a(std::string_view text, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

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
  std::string text;
  llvm::raw_string_ostream out(text);
  module.print(out, nullptr);
  out.flush();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(fnv1a(text, fnv1a(settings_))));
  const std::string k = std::string(hex) + "-" + std::to_string(text.size());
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
