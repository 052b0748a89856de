#pragma once
// The per-row time rules every row-per-sample text source shares (the file readers through
// TextSampleReader, the live text source through TextStreamDecoder), so a recording of a stream and a
// file of the same lines read identically:
//  - time must increase: a duplicate or backward time rejects the row (it is not data);
//  - a row's interval is the step from the previous accepted row (the first row's is the second's,
//    which the caller supplies by holding it back one row);
//  - a step above 1.5 nominal intervals keeps the row, flags it kGap and says so; the nominal interval
//    follows slow rate changes (5 % per row);
//  - rates become increments by the one rule (rateToIncrement), increments get their mean rates.

#include <cmath>
#include <cstdio>
#include <string>

#include "core/nav/imu_sample.hpp"

namespace sd {

class RowSequencer {
 public:
  // Checks s.time_s against the previous accepted row and sets s.dt_s (0 for the very first row).
  // False with `reason` for a duplicate or backward time (the row is then not counted as accepted).
  bool accept(ImuSample& s, std::string& reason) {
    if (started_ && !(s.time_s > last_time_s_)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s %.9g s after %.9g s",
                    s.time_s == last_time_s_ ? "duplicate time" : "time goes backwards to", s.time_s, last_time_s_);
      reason = buf;
      return false;
    }
    s.dt_s = started_ ? s.time_s - last_time_s_ : 0.0;
    last_time_s_ = s.time_s;
    started_ = true;
    return true;
  }

  // Gap flag and increments for an accepted row whose dt_s is final. `gap_warning` is set (else left
  // empty) when the row follows a gap.
  void finish(ImuSample& s, bool rates, std::string& gap_warning) {
    gap_warning.clear();
    if (nominal_dt_s_ > 0.0 && s.dt_s > 1.5 * nominal_dt_s_) {
      s.flags |= sample_flags::kGap;
      char buf[160];
      // In double: a wild time (1e300 s) must not overflow an integer (found by fuzz_reader_gyroview).
      std::snprintf(buf, sizeof buf, "gap of %.6g s before this row (about %.6g samples missing)", s.dt_s,
                    std::round(s.dt_s / nominal_dt_s_) - 1.0);
      gap_warning = buf;
    } else if (s.dt_s > 0.0) {
      nominal_dt_s_ = nominal_dt_s_ > 0.0 ? 0.95 * nominal_dt_s_ + 0.05 * s.dt_s : s.dt_s;
    }
    const std::uint32_t keep = s.flags;
    if (rates) {
      rateToIncrement(s);
    } else {
      incrementToRate(s);
    }
    s.flags |= keep;
  }

  bool started() const { return started_; }
  double lastTime() const { return last_time_s_; }
  double nominalInterval() const { return nominal_dt_s_; }

 private:
  bool started_ = false;
  double last_time_s_ = 0.0, nominal_dt_s_ = 0.0;
};

}  // namespace sd
