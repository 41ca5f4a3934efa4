// DND source files and positions in them.
#pragma once

#include <cstddef>
#include <deque>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace dyson::compiler {

class SourceFile;

// A point in a source file; line and column count from 1 (columns in bytes).
struct SourceLocation {
  const SourceFile* file = nullptr;
  int line = 0;
  int column = 0;

  bool valid() const { return file != nullptr; }
  // "file.dnd:12" for generated-code comments, "file.dnd:12:5" for diagnostics.
  std::string line_string() const;
  std::string to_string() const;
};

class SourceFile {
 public:
  // `display_name` is the path as the user gave it (used in messages and generated code);
  // `path` is where the file is, for resolving imports relative to it.
  SourceFile(std::string display_name, std::filesystem::path path, std::string text);

  const std::string& display_name() const { return display_name_; }
  const std::filesystem::path& path() const { return path_; }
  const std::string& text() const { return text_; }

  SourceLocation location(std::size_t offset) const;
  std::string_view line_text(int line) const;

 private:
  std::string display_name_;
  std::filesystem::path path_;
  std::string text_;
  std::vector<std::size_t> line_starts_;
};

// Owns every file of one compilation; locations point into it, so it outlives them.
class SourceManager {
 public:
  // Reads a file; returns nullptr if it cannot be read.
  const SourceFile* load(const std::filesystem::path& path, std::string display_name);
  const SourceFile* add(std::string display_name, std::filesystem::path path, std::string text);
  const SourceFile* find(const std::filesystem::path& canonical_path) const;

 private:
  std::deque<SourceFile> files_;
};

}  // namespace dyson::compiler
