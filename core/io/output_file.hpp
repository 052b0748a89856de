#pragma once
// The end of a text writer's output, shared by the solution and export CSV writers: flush, close when
// the writer owns the stream, and report a failure once as "path: write failed: reason".

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace sd {

inline bool closeOutput(std::FILE*& file, bool owns, bool& failed, std::string& error, const std::string& path) {
  if (!file) return error.empty();
  if (std::fflush(file) != 0) failed = true;
  if (owns && std::fclose(file) != 0) failed = true;
  file = nullptr;
  if (failed && error.empty()) error = path + ": write failed: " + std::strerror(errno);
  return !failed;
}

}  // namespace sd
