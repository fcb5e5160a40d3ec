#pragma once
// Whole-file read and write for test fixtures (configuration copies, logs). Header-only.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace kvp::test {

/// The file's whole content ("" when it cannot be read).
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Replaces the file's content with `text`.
inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
}

}  // namespace kvp::test
