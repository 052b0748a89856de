#pragma once
// Reads the decoded samples of a run folder back (samples.csv, format 1) as a SampleReader, so a run
// replays through the same Pipeline as any file. Every number reads back bit-identical to what the
// live session processed. An interrupted run (state "recording") opens too: its cut-off last row is
// dropped and noted as a problem.

#include <memory>
#include <string>

#include "core/io/line_reader.hpp"
#include "core/io/run_format.hpp"
#include "core/io/sample_reader.hpp"

namespace sd {

class RunReader : public SampleReader {
 public:
  explicit RunReader(const std::string& run_dir, ErrorPolicy policy = ErrorPolicy::SkipAndCount);

  bool isOpen() const { return open_; }
  const RunInfo& info() const { return info_; }
  // Host clock of the sample last returned by next().
  double lastHostTime() const { return last_host_time_s_; }

 protected:
  bool read(ImuSample& out) override;

 private:
  std::unique_ptr<LineReader> lines_;
  RunInfo info_;
  bool open_ = false;
  double last_host_time_s_ = 0.0;
};

// nullptr with `error` set when `run_dir` is not a readable run.
std::unique_ptr<SampleReader> openRunReader(const std::string& run_dir, std::string& error,
                                            ErrorPolicy policy = ErrorPolicy::SkipAndCount);

}  // namespace sd
