#include "compiler/source.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace dyson::compiler {

std::string SourceLocation::line_string() const {
  if (!file) return "<unknown>";
  return file->display_name() + ":" + std::to_string(line);
}

std::string SourceLocation::to_string() const {
  if (!file) return "<unknown>";
  return line_string() + ":" + std::to_string(column);
}

SourceFile::SourceFile(std::string display_name, std::filesystem::path path, std::string text)
    : display_name_(std::move(display_name)), path_(std::move(path)), text_(std::move(text)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
}

SourceLocation SourceFile::location(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const auto line = static_cast<std::size_t>(it - line_starts_.begin());  // 1-based
  const std::size_t column = offset - line_starts_[line - 1] + 1;
  return {this, static_cast<int>(line), static_cast<int>(column)};
}

std::string_view SourceFile::line_text(int line) const {
  if (line < 1 || static_cast<std::size_t>(line) > line_starts_.size()) return {};
  const std::size_t begin = line_starts_[static_cast<std::size_t>(line) - 1];
  std::size_t end = text_.find('\n', begin);
  if (end == std::string::npos) end = text_.size();
  if (end > begin && text_[end - 1] == '\r') --end;
  return std::string_view(text_).substr(begin, end - begin);
}

const SourceFile* SourceManager::load(const std::filesystem::path& path, std::string display_name) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return nullptr;
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return nullptr;
  std::error_code ec;
  auto canonical = std::filesystem::weakly_canonical(path, ec);
  return add(std::move(display_name), ec ? path : canonical, std::move(text).str());
}

const SourceFile* SourceManager::add(std::string display_name, std::filesystem::path path,
                                     std::string text) {
  files_.emplace_back(std::move(display_name), std::move(path), std::move(text));
  return &files_.back();
}

const SourceFile* SourceManager::find(const std::filesystem::path& canonical_path) const {
  for (const auto& f : files_) {
    if (f.path() == canonical_path) return &f;
  }
  return nullptr;
}

}  // namespace dyson::compiler
