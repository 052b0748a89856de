#include "core/io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/io/run_format.hpp"

namespace fs = std::filesystem;

namespace sd {

namespace {

std::string reason() { return std::strerror(errno); }

// An existing path that is not a regular file or directory: written in place, never renamed over.
bool isSpecialFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

fs::path resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? fs::path(path).lexically_normal() : p;
}

struct FileId {
  dev_t dev;
  ino_t ino;
  std::string name;  // the input as given (or the file inside an input run folder)
};

bool sameFile(const struct stat& st, const FileId& id) { return st.st_dev == id.dev && st.st_ino == id.ino; }

}  // namespace

std::string partialPathFor(const std::string& path) {
  if (path == "-" || isSpecialFile(path)) return {};
  static std::atomic<unsigned> counter{0};
  const fs::path p(path);
  const std::string name = "." + p.filename().string() + ".partial-" + std::to_string(::getpid()) + "-" +
                           std::to_string(counter.fetch_add(1));
  return (p.parent_path() / name).string();
}

bool renameIntoPlace(const std::string& partial, const std::string& path, std::string& error) {
  // Sync first: after a power cut the rename must not point at blocks that never reached the disk.
  const int fd = ::open(partial.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!synced || std::rename(partial.c_str(), path.c_str()) != 0) {
    error = path + ": write failed: " + reason();
    ::unlink(partial.c_str());
    return false;
  }
  return true;
}

bool OutputFile::open(const std::string& path, bool binary) {
  discard();
  path_ = path;
  error_.clear();
  done_ = false;
  if (path == "-") {
    file_ = stdout;
    owns_ = false;
    return true;
  }
  owns_ = true;
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) {
    error_ = path + ": cannot open for writing: is a directory";
    return false;
  }
  partial_ = partialPathFor(path);
  if (partial_.empty()) {  // a device or FIFO: in place
    file_ = std::fopen(path.c_str(), binary ? "wb" : "w");
  } else {
    const int fd = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      if (exists) ::fchmod(fd, st.st_mode & 07777);  // the replacement keeps the old file's permissions
      file_ = ::fdopen(fd, binary ? "wb" : "w");
      if (!file_) ::close(fd);
    }
    if (!file_) {
      const int saved = errno;
      ::unlink(partial_.c_str());
      errno = saved;
    }
  }
  if (!file_) {
    error_ = path + ": cannot open for writing: " + reason();
    partial_.clear();
    return false;
  }
  return true;
}

bool OutputFile::check(bool good) {
  if (!good && error_.empty()) error_ = path_ + ": write failed: " + reason();
  return ok();
}

bool OutputFile::commit() {
  if (done_ || !file_) return error_.empty();
  done_ = true;
  errno = 0;
  bool good = std::fflush(file_) == 0 && !std::ferror(file_);
  if (!good && error_.empty()) error_ = path_ + ": write failed: " + (errno ? reason() : std::string("I/O error"));
  if (owns_) {
    if (std::fclose(file_) != 0 && error_.empty()) error_ = path_ + ": write failed: " + reason();
  }
  file_ = nullptr;
  if (!partial_.empty()) {
    if (error_.empty()) renameIntoPlace(partial_, path_, error_);
    else ::unlink(partial_.c_str());
    partial_.clear();
  }
  return error_.empty();
}

void OutputFile::discard() {
  if (file_ && owns_) std::fclose(file_);
  file_ = nullptr;
  if (!partial_.empty()) ::unlink(partial_.c_str());
  partial_.clear();
}

bool checkOutputs(const std::vector<std::string>& inputs, const std::vector<OutputSpec>& outputs, std::string& error) {
  // What is being read: each input, and every file directly inside an input folder (a run's files).
  std::vector<FileId> read;
  std::vector<fs::path> input_paths;
  for (const auto& in : inputs) {
    struct stat st {};
    if (::stat(in.c_str(), &st) != 0) continue;  // the reader reports a missing input
    read.push_back({st.st_dev, st.st_ino, in});
    input_paths.push_back(resolved(in));
    if (S_ISDIR(st.st_mode)) {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(in, ec)) {
        struct stat fst {};
        if (::stat(e.path().c_str(), &fst) == 0) read.push_back({fst.st_dev, fst.st_ino, e.path().string()});
      }
    }
  }
  std::vector<std::pair<fs::path, std::string>> seen;  // resolved output -> its option
  for (const auto& out : outputs) {
    const std::string what = out.option + " " + out.path;
    auto refuse = [&](const std::string& why) {
      error = what + ": " + why;
      return false;
    };
    if (out.path.empty()) return refuse("empty path");
    if (out.path == "-") {
      struct stat st {};
      if (::fstat(STDOUT_FILENO, &st) == 0 && S_ISREG(st.st_mode)) {
        for (const auto& id : read)
          if (sameFile(st, id)) return refuse("stdout is " + id.name + ", which this command reads");
      }
      continue;
    }
    struct stat st {};
    const bool exists = ::stat(out.path.c_str(), &st) == 0;
    if (exists) {
      for (const auto& id : read)
        if (sameFile(st, id)) return refuse("is " + id.name + ", which this command reads (an input is never overwritten)");
      if (!out.directory && S_ISDIR(st.st_mode)) return refuse("is a directory");
      if (out.directory && !S_ISDIR(st.st_mode)) return refuse("exists and is not a directory");
    }
    const fs::path p = resolved(out.path);
    for (const auto& in : input_paths)
      if (p == in) return refuse("is " + in.string() + ", which this command reads (an input is never overwritten)");
    for (const auto& [q, option] : seen)
      if (q == p) return refuse("is also the output of " + option);
    seen.emplace_back(p, out.option);
    for (fs::path a = out.directory ? p : p.parent_path(); !a.empty(); a = a.parent_path()) {
      if (isRunFolder(a.string())) return refuse("is inside the run folder " + a.string() + " (only the recorder writes a run)");
      if (a == a.parent_path()) break;
    }
    if (exists && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) continue;  // a device or FIFO: written in place
    if (exists && !S_ISDIR(st.st_mode) && ::access(out.path.c_str(), W_OK) != 0) return refuse(reason());
    // The directory the file (or the missing folder) is created in.
    fs::path dir = out.directory && exists ? p : p.parent_path();
    std::error_code ec;
    if (out.directory) {
      while (!dir.empty() && !fs::exists(dir, ec) && dir != dir.parent_path()) dir = dir.parent_path();
    }
    if (dir.empty()) dir = ".";
    if (!fs::is_directory(dir, ec)) {
      return refuse(fs::exists(dir, ec) ? dir.string() + " is not a directory" : "no such directory " + dir.string());
    }
    if (::access(dir.c_str(), W_OK | X_OK) != 0) return refuse("cannot write in " + dir.string() + ": " + reason());
  }
  return true;
}

std::string unreadableReason(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return reason();
  if (S_ISDIR(st.st_mode)) return "is a directory";
  // O_NONBLOCK: opening a FIFO for reading must not wait for a writer here.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return reason();
  ::close(fd);
  return {};
}

}  // namespace sd
