#pragma once
// Pipes, FIFOs and character devices (`convert <(cat f.txt)`, /dev/stdin) can be read only once, but
// format detection inspects the start and the csv reader reads its header before the rows. Such an
// input is copied once, whole, into an unlinked temporary file, and every reader reads that copy from
// its start, so nothing the detection looked at is lost. Regular files and folders are read in place.

#include <memory>
#include <string>

namespace sd {

struct InputSpool {
  std::string read_path;  // what to open: the input itself, or /proc/self/fd/N of the copy
  std::shared_ptr<void> keep_alive;  // holds the copy's descriptor while a reader needs it (null: none)
  bool spooled() const { return keep_alive != nullptr; }
};

// The path to read `path` from; false with `error` ("path: reason") when a stream cannot be copied.
bool spoolInput(const std::string& path, InputSpool& out, std::string& error);

}  // namespace sd
