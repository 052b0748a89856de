#pragma once
// SampleReader over a recorded raw DMU byte file, decoded by the same DmuDecoder as live bytes.
// Problems carry byte offsets; lost packets and timer anomalies become warnings (samples kept, kGap).

#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/io/dmu_decoder.hpp"
#include "core/io/sample_reader.hpp"
#include "core/io/sign_check.hpp"

namespace sd {

class DmuFileReader : public SampleReader {
 public:
  DmuFileReader(const std::string& path, DmuDecoder::Options options, ErrorPolicy policy = ErrorPolicy::SkipAndCount);
  ~DmuFileReader() override;
  DmuFileReader(const DmuFileReader&) = delete;
  DmuFileReader& operator=(const DmuFileReader&) = delete;

  const DmuDecoder::Counters& counters() const { return decoder_.counters(); }

 protected:
  bool read(ImuSample& out) override;

 private:
  bool readChunk();  // false once the file is exhausted (the decoder is then finished)
  void collectProblems();

  std::FILE* file_ = nullptr;
  DmuDecoder decoder_;
  SignCheck sign_check_;
  std::vector<std::uint8_t> chunk_;
  bool finished_ = false;
  std::uint64_t problems_seen_ = 0, notes_seen_ = 0;
  std::uint64_t stop_offset_ = std::numeric_limits<std::uint64_t>::max();
};

}  // namespace sd
