#pragma once
// Writes the increments layout read by IncrementsReader (17 significant digits: lossless).

#include <string>

#include "core/io/file_sample_writer.hpp"

namespace sd {

class IncrementsWriter : public FileSampleWriter {
 public:
  IncrementsWriter(const std::string& path, const WriterOptions& options);
  bool write(const ImuSample& s) override;
};

}  // namespace sd
