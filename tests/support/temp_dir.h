#pragma once
// A scratch folder for a test's input files, removed with the object. Header-only.
//
// Thread safety: one object per test; two objects with the same name share (and remove) one
// folder, so names must differ between tests that run at once in one process.

#include <filesystem>
#include <fstream>
#include <string>

namespace kvp::test {

class TempDir {
 public:
  /// Creates <system temp>/kvp_<name>.
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("kvp_" + name)) {
    std::filesystem::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() { std::filesystem::remove_all(path_); }

  /// Writes `text` to the file `name` in the folder; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace kvp::test
