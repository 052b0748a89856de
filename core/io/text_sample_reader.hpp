#pragma once
// What every row-per-sample text reader shares (GyroView, delimited text, increments): the streaming
// line loop, the time rules (docs/formats.md, "Time stamps"), the first row's interval (taken equal to
// the second's), gap flags, physical plausibility, the truncated-last-line check, the rate <->
// increment rule and the sign-convention check. Subclasses parse one line.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/io/line_reader.hpp"
#include "core/io/plausible_range.hpp"
#include "core/io/row_sequencer.hpp"
#include "core/io/sample_reader.hpp"
#include "core/io/sign_check.hpp"

namespace sd {

// Where a sample's time comes from. Stamps: the time column. Index: t0 + k / rate, k the row's place
// among the data rows (bad rows included: they were samples too). Counter: (counter - first) / rate,
// which keeps lost samples as gaps.
enum class TimeBase { Stamps, Index, Counter };

class TextSampleReader : public SampleReader {
 protected:
  bool read(ImuSample& out) final;
  TextSampleReader(const std::string& path, ErrorPolicy policy);

  enum class Row { Data, Skip, Bad };
  // Parses one line (without its terminator) into `s`: time_s (the stamp, or the counter value with
  // TimeBase::Counter, ignored with Index) and either rates (gyro_rad_s, accel_m_s2, when
  // ratesFormat()) or increments. Skip for headers, comments and blank lines; Bad with `reason` for a
  // rejected line.
  virtual Row parseLine(std::string_view line, ImuSample& s, std::string& reason) = 0;

  void setRatesFormat(bool rates) { rates_ = rates; }
  void enableSignCheck(bool negated, double g_m_s2) { sign_check_.emplace(negated, g_m_s2); }
  void setPlausibleRange(const PlausibleRange& range) { range_ = range; }
  // `stamps_in_file`: Index time with a time column beside it (its stamps are compared and the
  // differences counted for one message at the end).
  void setTimeBase(TimeBase base, double rate_hz, bool stamps_in_file = false);
  LineReader lines_;

 private:
  struct Row_ {
    ImuSample s;
    std::uint64_t line = 0, offset = 0;
  };
  bool readRow(Row_& r);
  // The next parsed data row, values checked and its time from the time base; no time-order checks.
  bool nextCandidate(Row_& r);
  void finish(Row_& r);
  void reportIndexTime();

  bool rates_ = true;
  std::optional<SignCheck> sign_check_;
  PlausibleRange range_;
  Row_ pending_, lookahead_;
  bool have_pending_ = false, have_lookahead_ = false;
  RowSequencer seq_;  // the time rules, gap flags and rate <-> increment (shared with the live source)
  std::size_t prev_last_field_len_ = 0;
  // Time base.
  TimeBase base_ = TimeBase::Stamps;
  double rate_hz_ = 0.0;
  bool stamps_in_file_ = false, index_reported_ = false;
  std::uint64_t slot_ = 0, first_slot_ = 1;  // data rows seen (good or bad); the first good one's
  bool base_started_ = false;
  double first_stamp_ = 0.0, prev_stamp_ = 0.0, counter_first_ = 0.0, counter_prev_ = 0.0, counter_offset_ = 0.0;
  std::uint64_t stamp_steps_ = 0, stamp_repeats_ = 0, stamp_irregular_ = 0;
  std::string reason_;
};

}  // namespace sd
