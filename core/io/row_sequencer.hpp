#pragma once
// The per-row time rules every row-per-sample text source shares (the file readers through
// TextSampleReader, the live text source through TextStreamDecoder), so a recording of a stream and a
// file of the same lines read identically (docs/formats.md, "Time stamps"):
//  - time must increase: a duplicate or backward time rejects the row (it is not data);
//  - a forward step above 1.5 reference steps is a jump: one implausible stamp when the row after it
//    carries on from before the jump (that row alone is rejected), else a real gap, kept and flagged
//    kGap. The caller holds a jumped row until the next one tells which (loneJump);
//  - a row's interval is the step from the previous accepted row (the first row's is the second's,
//    which the caller supplies by holding it back one row);
//  - the reference step follows slow rate changes (5 % per row that is not a jump);
//  - rates become increments by the one rule (rateToIncrement), increments get their mean rates.

#include <cmath>
#include <cstdio>
#include <string>

#include "core/nav/imu_sample.hpp"

namespace sd {

class RowSequencer {
 public:
  enum class Step { Next, Back, Jump };

  // How s.time_s follows the last accepted row. Back: a duplicate or backward time, with `reason`.
  Step check(const ImuSample& s, std::string& reason) const {
    if (!started_) return Step::Next;
    if (!(s.time_s > last_time_s_)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s %.9g s after %.9g s",
                    s.time_s == last_time_s_ ? "duplicate time" : "time goes backwards to", s.time_s, last_time_s_);
      reason = buf;
      return Step::Back;
    }
    return ref_dt_s_ > 0.0 && s.time_s - last_time_s_ > 1.5 * ref_dt_s_ ? Step::Jump : Step::Next;
  }

  // A row that jumped to `jumped_s` was one bad stamp when the row after it (`next_s`) carries on from
  // before the jump; then `reason` says so.
  bool loneJump(double jumped_s, double next_s, std::string& reason) const {
    if (!(next_s > last_time_s_ && next_s < jumped_s)) return false;
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "implausible time %.9g s: a jump of %.6g s after %.9g s that the next row (%.9g s) does not "
                  "follow; row rejected",
                  jumped_s, jumped_s - last_time_s_, last_time_s_, next_s);
    reason = buf;
    return true;
  }

  // Takes a row that check() did not call Back: s.dt_s = the step from the last accepted row (0 for the
  // very first).
  void accept(ImuSample& s) {
    s.dt_s = started_ ? s.time_s - last_time_s_ : 0.0;
    if (s.dt_s > 0.0 && !(ref_dt_s_ > 0.0 && s.dt_s > 1.5 * ref_dt_s_)) {
      ref_dt_s_ = ref_dt_s_ > 0.0 ? 0.95 * ref_dt_s_ + 0.05 * s.dt_s : s.dt_s;
    }
    last_time_s_ = s.time_s;
    started_ = true;
  }

  // Gap flag and increments for an accepted row whose dt_s is final. `gap_warning` is set (else left
  // empty) when the row follows a gap.
  void finish(ImuSample& s, bool rates, std::string& gap_warning) const {
    gap_warning.clear();
    if (ref_dt_s_ > 0.0 && s.dt_s > 1.5 * ref_dt_s_) {
      s.flags |= sample_flags::kGap;
      char buf[160];
      // In double: a wild time (1e300 s) must not overflow an integer (found by fuzz_reader_gyroview).
      std::snprintf(buf, sizeof buf, "gap of %.6g s before this row (about %.6g samples missing)", s.dt_s,
                    std::round(s.dt_s / ref_dt_s_) - 1.0);
      gap_warning = buf;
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
  double nominalInterval() const { return ref_dt_s_; }

 private:
  bool started_ = false;
  double last_time_s_ = 0.0, ref_dt_s_ = 0.0;
};

}  // namespace sd
