#pragma once
// Every file a command writes goes through here (docs/cli.md, "Outputs").
//
// OutputFile: an output that appears only when complete. The bytes go to a hidden partial file next to
// the target (".NAME.partial-PID-N", same directory, so the rename cannot cross file systems) and
// commit() flushes, syncs and renames it onto the target; an output never committed (an error, an
// exception, a kill) leaves the previous file, if any, untouched and no half file. "-" is stdout,
// written directly. An existing target that is not a regular file (/dev/null, a FIFO, a terminal) is
// written directly too: a rename would replace the device node instead of writing to it.
//
// checkOutputs: the refusals every command makes before it reads or writes anything: an output that is
// one of the inputs (same resolved path or same device and inode, so links and /dev/stdout count), lies
// inside a run folder (a run is written only by the recorder), is given twice, is a directory, or sits
// in a directory that does not exist or cannot be written.

#include <cstdio>
#include <string>
#include <vector>

namespace sd {

class OutputFile {
 public:
  OutputFile() = default;
  explicit OutputFile(const std::string& path, bool binary = false) { open(path, binary); }
  ~OutputFile() { discard(); }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Opens the partial file (or stdout for "-"); false with error() set ("PATH: cannot open for writing: reason").
  bool open(const std::string& path, bool binary = false);
  std::FILE* get() const { return file_; }
  bool ok() const { return file_ != nullptr && error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }
  // Records a failed stdio call (false from the caller) as "PATH: write failed: reason"; returns ok().
  bool check(bool good);
  // Makes the output whole and visible; false with error() set, and then nothing is left behind.
  // Idempotent: a second call returns the first call's verdict.
  bool commit();
  // Closes and removes the partial file (the destructor's action when commit() was not called).
  void discard();

 private:
  std::FILE* file_ = nullptr;
  std::string path_, partial_;  // partial_ empty: written in place (stdout, a device, a FIFO)
  std::string error_;
  bool owns_ = false, done_ = false;
};

// The partial path OutputFile would use for `path`, for writers that must be given a path (Qt's PDF
// writer): write there, then renameIntoPlace(). Empty when `path` is written in place.
std::string partialPathFor(const std::string& path);
// Renames a finished partial file onto `path` (after syncing it); on failure removes it and sets `error`.
bool renameIntoPlace(const std::string& partial, const std::string& path, std::string& error);

struct OutputSpec {
  std::string option;   // how the user named it, for the message: "--output", "--csv"
  std::string path;     // "-" is stdout
  bool directory = false;  // a folder the command fills (--png DIR); created when missing
};

// False with `error` = "OPTION PATH: reason" for the first refused output. `inputs` are the files and
// run folders the command reads.
bool checkOutputs(const std::vector<std::string>& inputs, const std::vector<OutputSpec>& outputs, std::string& error);

// Why `path` cannot be read as an input file, in the system's words ("is a directory", "Permission
// denied", "No such file or directory"); empty when it can be opened. Does not read it.
std::string unreadableReason(const std::string& path);

}  // namespace sd

namespace sd {

// The end of a text writer's output, shared by the solution and export CSV writers: commits `out`
// unless a write failed (then the partial file is dropped), and reports a failure once as
// "path: write failed: reason".
inline bool closeOutput(OutputFile& out, std::FILE*& file, bool failed, std::string& error) {
  if (!file) return error.empty();
  file = nullptr;
  if (failed) {
    out.check(false);
    out.discard();
  } else {
    out.commit();
  }
  if (error.empty()) error = out.error();
  return error.empty();
}

}  // namespace sd
