// A folder of this process's own in the temporary directory, for fuzz inputs that Dyson reads
// from a path (a DND file, a checkpoint), and for the example files they may refer to.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace dyson::fuzz {

class ScratchFolder {
 public:
  ScratchFolder()
      : path_(std::filesystem::temp_directory_path() /
              ("dyson-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }

  const std::filesystem::path& path() const { return path_; }

  // Writes `size` bytes to the file `name` in the folder; returns its path.
  std::filesystem::path write(const std::string& name, const std::uint8_t* data,
                              std::size_t size) const {
    const auto file = path_ / name;
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return file;
  }

  // Makes `source` visible in the folder under its own name (a symbolic link).
  void link(const std::filesystem::path& source) const {
    std::error_code ignored;
    std::filesystem::create_symlink(source, path_ / source.filename(), ignored);
  }

 private:
  std::filesystem::path path_;
};

}  // namespace dyson::fuzz
