#include "core/io/text_sample_reader.hpp"

#include <cmath>
#include <cstdio>

#include "core/io/text_fields.hpp"

namespace sd {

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
    const std::size_t last_len = text::lastFieldLength(line);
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
    if (!plausibleSample(s, rates_, 0.0, range_, reason)) {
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
    auto problem = [&](const std::string& why) { return report({source_name_, r.line, r.offset, why}); };
    ImuSample& s = r.s;
    const auto step = seq_.check(s, reason_);
    if (step == RowSequencer::Step::Back) {
      if (!problem(reason_)) return false;
      continue;
    }
    if (step == RowSequencer::Step::Jump) {
      // A real gap when the next row follows it, one implausible stamp when it does not.
      Row_ after;
      if (nextCandidate(after)) {
        lookahead_ = after;
        have_lookahead_ = true;
        if (seq_.loneJump(s.time_s, after.s.time_s, reason_)) {
          if (!problem(reason_)) return false;
          continue;
        }
      } else if (stopped_on_error_) {
        return false;
      }
    }
    if (seq_.started() && !plausibleSample(s, rates_, s.time_s - seq_.lastTime(), range_, reason_)) {
      if (!problem(reason_)) return false;
      continue;
    }
    seq_.accept(s);
    return true;
  }
  return false;
}

void TextSampleReader::finish(Row_& r) {
  ImuSample& s = r.s;
  // Gap flag and increments: RowSequencer::finish, shared with the live text source.
  std::string gap;
  seq_.finish(s, rates_, gap);
  if (!gap.empty()) warn({source_name_, r.line, r.offset, gap});
  std::string warning;
  if (sign_check_ && !sign_check_->done() && sign_check_->add(inBodyAxes(s), warning)) warn({source_name_, r.line, r.offset, warning});
}

bool TextSampleReader::read(ImuSample& out) {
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
    if (plausibleSample(row.s, rates_, row.s.dt_s, range_, reason_)) {
      have_pending_ = true;
    } else {  // increments: the first row's rates are known only now
      if (!report({source_name_, row.line, row.offset, reason_})) return false;
      row = pending_;  // the second row is the first; its interval is still the step from the dropped one
    }
  }
  finish(row);
  out = row.s;
  return true;
}

}  // namespace sd
