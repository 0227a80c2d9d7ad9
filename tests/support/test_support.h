#pragma once
// What every test suite shares: the real scenes (tests that need them skip cleanly when the
// folder is absent), small built-in scenes and temporary files.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace epobvh::test {

// The shared scene folder, or "" when it is absent. EPOBVH_SCENES (environment) overrides the
// configured path.
inline std::string scenes_dir() {
  const char* env = std::getenv("EPOBVH_SCENES");
  const std::string dir = env ? env : EPOBVH_SCENES_DIR;
  return std::filesystem::is_directory(dir) ? dir : std::string();
}

// Path of a shared scene file, or "" (and the caller skips) when it is not there.
inline std::string shared_scene(const std::string& file) {
  const std::string dir = scenes_dir();
  if (dir.empty()) return {};
  const std::string path = dir + "/" + file;
  return std::filesystem::exists(path) ? path : std::string();
}

#define EPOBVH_REQUIRE_SHARED_SCENE(var, file)                \
  const std::string var = ::epobvh::test::shared_scene(file); \
  if (var.empty()) GTEST_SKIP() << "shared scene " << (file) << " not available"

// A file of the source tree (docs/cli.md), as text; "" when it cannot be read.
inline std::string source_text(const std::string& relative) {
  std::ifstream in(std::string(EPOBVH_SOURCE_DIR) + "/" + relative, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh temporary directory per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("epobvh_test_" + std::string(info ? info->name() : "x") + "_" +
             std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace epobvh::test
