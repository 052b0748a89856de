#include "core/io/text_sample_reader.hpp"

#include <cmath>
#include <cstdio>

namespace sd {

namespace {
// The last field of a row (after its last separator), for the truncated-last-line check.
std::size_t lastFieldLength(std::string_view line) {
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r')) line.remove_suffix(1);
  std::size_t i = line.size();
  while (i > 0 && line[i - 1] != ' ' && line[i - 1] != '\t' && line[i - 1] != ',' && line[i - 1] != ';') --i;
  std::size_t n = line.size() - i;
  if (n > 0 && (line[i] == '-' || line[i] == '+')) --n;  // "-0.49" and "0.83" are equally complete
  return n;
}
}  // namespace

TextSampleReader::TextSampleReader(const std::string& path, ErrorPolicy policy) : lines_(path) {
  source_name_ = path;
  policy_ = policy;
  if (!lines_.isOpen()) failOpen("cannot open file");
}

void TextSampleReader::setTimeBase(TimeBase base, double rate_hz, bool stamps_in_file) {
  base_ = base;
  rate_hz_ = rate_hz;
  stamps_in_file_ = stamps_in_file;
}

bool TextSampleReader::plausible(const ImuSample& s, double dt_s, std::string& why) const {
  char buf[200];
  if (!(std::abs(s.time_s) <= range_.max_abs_time_s)) {
    std::snprintf(buf, sizeof buf, "implausible time %.6g s (beyond %.3g s)", s.time_s, range_.max_abs_time_s);
    why = buf;
    return false;
  }
  Eigen::Vector3d w = s.gyro_rad_s, f = s.accel_m_s2;
  if (!rates_) {
    if (!(dt_s > 0.0)) return true;  // the first row of an increments file: checked once its interval is known
    w = s.dtheta_rad / dt_s;
    f = s.dvel_m_s / dt_s;
  }
  const double wmax = w.cwiseAbs().maxCoeff(), fmax = f.cwiseAbs().maxCoeff();
  if (!(wmax <= range_.max_rate_rad_s)) {
    // In rad/s: 1e308 rad/s in deg/s would print as inf.
    std::snprintf(buf, sizeof buf, "implausible angular rate %.3g rad/s (no IMU reads beyond %.3g deg/s)", wmax,
                  range_.max_rate_rad_s * 57.29577951308232);
    why = buf;
    return false;
  }
  if (!(fmax <= range_.max_accel_m_s2)) {
    std::snprintf(buf, sizeof buf, "implausible acceleration %.3g m/s^2 (no IMU reads beyond %.3g m/s^2)", fmax,
                  range_.max_accel_m_s2);
    why = buf;
    return false;
  }
  return true;
}

bool TextSampleReader::nextCandidate(Row_& r) {
  if (have_lookahead_) {
    have_lookahead_ = false;
    r = lookahead_;
    return true;
  }
  std::string_view line;
  std::string reason;
  while (lines_.next(line)) {
    auto problem = [&](std::string why) {
      if (lines_.lastLineUnterminated()) why += " (truncated last line)";
      return report({source_name_, lines_.lineNumber(), lines_.lineOffset(), std::move(why)});
    };
    ImuSample& s = r.s;
    s = ImuSample{};
    const Row kind = parseLine(line, s, reason);
    if (kind == Row::Skip) continue;
    ++slot_;
    if (kind == Row::Bad) {
      if (!problem(reason)) return false;
      continue;
    }
    // A writer cut off inside the last number leaves a shorter field that still parses ("0.83122"
    // -> "0.83"): an unterminated last line whose last field is shorter than the row before's is cut.
    const std::size_t last_len = lastFieldLength(line);
    if (lines_.lastLineUnterminated() && prev_last_field_len_ > 0 && last_len < prev_last_field_len_) {
      if (!report({source_name_, lines_.lineNumber(), lines_.lineOffset(),
                   "truncated last line: its last number has " + std::to_string(last_len) +
                       " characters where the row before had " + std::to_string(prev_last_field_len_)}))
        return false;
      continue;
    }
    prev_last_field_len_ = last_len;
    // The time base.
    if (base_ == TimeBase::Index) {
      const double stamp = s.time_s;
      if (stamps_in_file_) {
        if (!base_started_) {
          first_stamp_ = stamp;
          first_slot_ = slot_;
        } else {
          ++stamp_steps_;
          const double step = stamp - prev_stamp_, nominal = 1.0 / rate_hz_;
          if (!(step > 0.0)) ++stamp_repeats_;
          else if (std::abs(step - nominal) > 0.1 * nominal) ++stamp_irregular_;
        }
        prev_stamp_ = stamp;
      }
      if (!stamps_in_file_ && !base_started_) first_slot_ = 1;
      base_started_ = true;
      s.time_s = (stamps_in_file_ ? first_stamp_ : 0.0) + (static_cast<double>(slot_) - static_cast<double>(first_slot_)) / rate_hz_;
    } else if (base_ == TimeBase::Counter) {
      const double c = s.time_s;
      if (!base_started_) {
        counter_first_ = c;
        base_started_ = true;
      } else if (c < counter_prev_ && counter_prev_ >= 255.0) {
        // A wrapped unsigned counter (8, 16, 24 or 32 bits): the smallest power of two above it.
        const double modulus = std::exp2(std::ceil(std::log2(counter_prev_ + 1.0)));
        if (counter_prev_ - c > 0.5 * modulus) counter_offset_ += modulus;
      }
      counter_prev_ = c;
      s.time_s = (c + counter_offset_ - counter_first_) / rate_hz_;
    }
    if (!plausible(s, 0.0, reason)) {
      if (!problem(reason)) return false;
      continue;
    }
    r.line = lines_.lineNumber();
    r.offset = lines_.lineOffset();
    return true;
  }
  if (base_ == TimeBase::Index && !index_reported_) reportIndexTime();
  return false;
}

void TextSampleReader::reportIndexTime() {
  index_reported_ = true;
  char buf[400];
  if (stamps_in_file_) {
    std::snprintf(buf, sizeof buf,
                  "time taken from the sample index at %.6g Hz, not from the file's time stamps: of %llu steps, %llu "
                  "repeat a stamp and %llu differ from the %.6g s step by more than 10 %%",
                  rate_hz_, static_cast<unsigned long long>(stamp_steps_),
                  static_cast<unsigned long long>(stamp_repeats_), static_cast<unsigned long long>(stamp_irregular_),
                  1.0 / rate_hz_);
  } else {
    std::snprintf(buf, sizeof buf, "no time column: time taken from the sample index at %.6g Hz (%llu rows)", rate_hz_,
                  static_cast<unsigned long long>(slot_));
  }
  warn({source_name_, 0, 0, buf});
}

bool TextSampleReader::readRow(Row_& r) {
  while (nextCandidate(r)) {
    const std::uint64_t line = r.line;
    auto problem = [&](const std::string& why) { return report({source_name_, line, r.offset, why}); };
    ImuSample& s = r.s;
    char buf[240];
    if (started_ && !(s.time_s > last_time_s_)) {
      std::snprintf(buf, sizeof buf, "%s %.9g s after %.9g s",
                    s.time_s == last_time_s_ ? "duplicate time" : "time goes backwards to", s.time_s, last_time_s_);
      if (!problem(buf)) return false;
      continue;
    }
    const double step = started_ ? s.time_s - last_time_s_ : 0.0;
    if (started_ && step_ref_s_ > 0.0 && step > 1.5 * step_ref_s_) {
      // A jump ahead: a real gap when the next row follows it, one implausible stamp when the next row
      // carries on from before the jump (one bad row must not throw away the rest of the run).
      Row_ after;
      if (nextCandidate(after)) {
        lookahead_ = after;
        have_lookahead_ = true;
        if (after.s.time_s > last_time_s_ && after.s.time_s < s.time_s) {
          std::snprintf(buf, sizeof buf,
                        "implausible time %.9g s: a jump of %.6g s after %.9g s that the next row (%.9g s) does not "
                        "follow; row rejected",
                        s.time_s, step, last_time_s_, after.s.time_s);
          if (!problem(buf)) return false;
          continue;
        }
      } else if (stopped_on_error_) {
        return false;
      }
    } else if (step > 0.0) {
      step_ref_s_ = step_ref_s_ > 0.0 ? 0.95 * step_ref_s_ + 0.05 * step : step;
    }
    if (started_ && !plausible(s, step, reason_)) {
      if (!problem(reason_)) return false;
      continue;
    }
    s.dt_s = step;
    last_time_s_ = s.time_s;
    started_ = true;
    return true;
  }
  return false;
}

void TextSampleReader::finish(Row_& r) {
  ImuSample& s = r.s;
  // A step above 1.5 nominal intervals means missing rows: keep the sample (its interval spans the
  // gap), flag it, and say so. The nominal interval follows slow rate changes (5 % per row).
  if (nominal_dt_s_ > 0.0 && s.dt_s > 1.5 * nominal_dt_s_) {
    s.flags |= sample_flags::kGap;
    char buf[160];
    // In double: a wild time (1e300 s) must not overflow an integer (found by fuzz_reader_gyroview).
    std::snprintf(buf, sizeof buf, "gap of %.6g s before this row (about %.6g samples missing)", s.dt_s,
                  std::round(s.dt_s / nominal_dt_s_) - 1.0);
    warn({source_name_, r.line, r.offset, buf});
  } else if (s.dt_s > 0.0) {
    nominal_dt_s_ = nominal_dt_s_ > 0.0 ? 0.95 * nominal_dt_s_ + 0.05 * s.dt_s : s.dt_s;
  }
  const std::uint32_t keep = s.flags;
  if (rates_) {
    rateToIncrement(s);
  } else {
    incrementToRate(s);
  }
  s.flags |= keep;
  std::string warning;
  if (sign_check_ && sign_check_->add(s, warning)) warn({source_name_, r.line, r.offset, warning});
}

bool TextSampleReader::next(ImuSample& out) {
  if (stopped_on_error_) return false;
  if (have_pending_) {
    have_pending_ = false;
    finish(pending_);
    out = pending_.s;
    return true;
  }
  Row_ row;
  if (!readRow(row)) return false;
  if (row.s.dt_s == 0.0) {  // the first row: its interval is the second's
    if (!readRow(pending_)) {
      if (!stopped_on_error_) failOpen("only one data row: the sample interval cannot be known");
      return false;
    }
    row.s.dt_s = pending_.s.dt_s;
    have_pending_ = true;
  }
  finish(row);
  out = row.s;
  return true;
}

}  // namespace sd
