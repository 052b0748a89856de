#pragma once
// Helpers shared by the GoogleTest suites: scratch files and paths to test data.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace sd::test {

// A file in a per-process scratch directory, removed with the directory at exit of the test binary.
// A directory already named after this pid is a dead process's (pids are reused, and 1.5k stale ones
// made a test find another run's folder where it wrote its own): it is emptied first.
inline std::string scratchPath(const std::string& name) {
  static const struct Scratch {
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("strapdown-test-" + std::to_string(::getpid()));
    Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
      std::filesystem::create_directories(dir);
    }
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } scratch;
  return (scratch.dir / name).string();
}

inline std::string writeFile(const std::string& name, const std::string& content) {
  const std::string path = scratchPath(name);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

inline std::string testData(const std::string& name) { return std::string(STRAPDOWN_TEST_DATA_DIR) + "/" + name; }

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace sd::test
