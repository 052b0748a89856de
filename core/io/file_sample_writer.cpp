#include "core/io/file_sample_writer.hpp"

namespace sd {

FileSampleWriter::FileSampleWriter(const std::string& path, bool binary) : path_(path) {
  if (out_.open(path, binary)) file_ = out_.get();
  else error_ = out_.error();
}

FileSampleWriter::~FileSampleWriter() = default;  // out_ drops an uncommitted file

bool FileSampleWriter::check(bool good) {
  if (!good && error_.empty()) {
    out_.check(false);
    error_ = out_.error();
  }
  return ok();
}

bool FileSampleWriter::close() {
  if (!file_) return error_.empty();
  file_ = nullptr;
  if (!error_.empty()) {
    out_.discard();
    return false;
  }
  if (!out_.commit()) error_ = out_.error();
  return error_.empty();
}

}  // namespace sd
