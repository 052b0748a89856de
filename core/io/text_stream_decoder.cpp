#include "core/io/text_stream_decoder.hpp"

#include <cmath>

#include "core/io/text_fields.hpp"
#include "core/io/vectornav.hpp"
#include "core/nav/axes_map.hpp"

namespace sd {

namespace {

// Printable ASCII and tab, or well-formed UTF-8 without control characters (a header may say "°/s").
// Anything else is what a wrong baud rate or line noise produces.
bool isText(std::string_view s, std::string& why) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\t' || (c >= 0x20 && c < 0x7F)) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) len = 3;
    else if (c >= 0xF0 && c <= 0xF4) len = 4;
    bool good = len > 0 && i + len <= s.size();
    for (std::size_t k = 1; good && k < len; ++k) good = (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80;
    if (!good) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s byte 0x%02X at column %zu (wrong baud rate or line noise?)",
                    c < 0x20 || c == 0x7F ? "control" : "non-UTF-8", c, i + 1);
      why = buf;
      return false;
    }
    i += len;
  }
  return true;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

}  // namespace

TextStreamDecoder::TextStreamDecoder(Options options) : options_(std::move(options)) {
  parser_.setNegateAccel(options_.negate_accel);
  if (!options_.axes.empty()) {
    C_body_sensor_ = parseAxesSpec(options_.axes, error_);
    if (!C_body_sensor_) return;
  }
  if (options_.protocol == Protocol::VectorNav) {
    if (!(options_.sample_rate_hz > 0.0)) {
      error_ = "VectorNav sentences carry no time: give the unit's output rate (--sample-rate HZ)";
    }
    mapping_source_ = "vectornav";
    return;
  }
  if (!options_.columns.empty()) {
    names_ = splitHeader(options_.columns);
    if (!parser_.setColumns(names_, options_.units, options_.g_m_s2, options_.sample_rate_hz, error_)) {
      error_ = "--columns: " + error_;
      return;
    }
    mapping_source_ = "operator";
    mapping_changed_ = true;
  }
}

std::string TextStreamDecoder::mapping() const {
  if (options_.protocol == Protocol::VectorNav) return "$VNIMU/$VNYMR";
  return joined(names_);
}

void TextStreamDecoder::bad(std::string reason, bool row_like) {
  ++counters_.bad_lines;
  // A rejected row stood for a sample: count-timed streams keep their clock by giving it its index.
  if (row_like) ++row_index_;
  problems_.add({options_.source_name, line_number_, line_offset_, std::move(reason)});
}

void TextStreamDecoder::feed(const std::uint8_t* data, std::size_t n, double host_time_s) {
  const std::uint64_t base = counters_.bytes;
  counters_.bytes += n;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n' || c == '\r') {
      if (!overlong_ && !partial_.empty()) onLine(partial_, false, host_time_s);
      overlong_ = false;
      partial_.clear();
      line_offset_ = base + i + 1;
      continue;
    }
    if (overlong_) continue;
    if (partial_.size() >= options_.max_line_bytes) {
      overlong_ = true;
      partial_.clear();
      ++line_number_;
      ++counters_.lines;
      ++counters_.overlong_lines;
      bad("line longer than " + std::to_string(options_.max_line_bytes) + " bytes (no line end: wrong protocol?)",
          false);
      continue;
    }
    partial_ += c;
  }
}

void TextStreamDecoder::endDatagram(double host_time_s) {
  if (!options_.datagram_ends_line) return;
  if (!overlong_ && !partial_.empty()) onLine(partial_, false, host_time_s);
  overlong_ = false;
  partial_.clear();
  line_offset_ = counters_.bytes;
}

void TextStreamDecoder::markGap() {
  if (!partial_.empty() && !overlong_) {
    ++line_number_;
    ++counters_.lines;
    ++counters_.cut_lines;
    bad("line cut by the link loss (" + std::to_string(partial_.size()) + " bytes dropped)", true);
  }
  partial_.clear();
  overlong_ = false;
  line_offset_ = counters_.bytes;
  if (jump_held_) {  // no row after it: a gap, as at the end of a file
    jump_held_ = false;
    take(jumped_.s, jumped_.host_s);
  }
  if (held_ && parser_.countTimed()) {
    held_row_.dt_s = 1.0 / options_.sample_rate_hz;
    held_ = false;
    if (plausible(held_row_, held_row_.dt_s)) deliver(held_row_);
  }
  gap_pending_ = have_row_host_;
}

void TextStreamDecoder::finish(double host_time_s) {
  if (!overlong_ && !partial_.empty()) onLine(partial_, true, host_time_s);
  partial_.clear();
  overlong_ = false;
  if (jump_held_) {
    jump_held_ = false;
    take(jumped_.s, jumped_.host_s);
  }
  if (held_) {
    held_ = false;
    problems_.add({options_.source_name, line_number_, line_offset_,
                   "only one data row: the sample interval cannot be known"});
    ++counters_.bad_lines;
  }
}

bool TextStreamDecoder::next(ImuSample& out) {
  if (ready_.empty()) return false;
  out = ready_.front();
  ready_.pop_front();
  return true;
}

void TextStreamDecoder::onLine(std::string_view line, bool unterminated, double host_time_s) {
  const std::string_view t = text::trim(line);
  if (t.empty()) return;
  ++line_number_;
  ++counters_.lines;
  std::string why;
  if (!isText(t, why)) {
    ++counters_.non_text_lines;
    bad(why, false);
    return;
  }
  if (options_.protocol == Protocol::VectorNav) {
    onSentence(t, host_time_s);  // a cut sentence fails its checksum
  } else {
    onTextLine(t, unterminated, host_time_s);
  }
}

void TextStreamDecoder::onTextLine(std::string_view t, bool unterminated, double host_time_s) {
  const bool comment = t.front() == '#';
  std::string_view first[1];
  text::splitFields(comment ? t.substr(1) : t, first, 1);
  double v = 0.0;
  const bool numeric = !comment && text::parseDouble(first[0], v) != text::NumberStatus::NotANumber;
  if (!numeric) {
    // A header (or a '#' comment that names the columns, EuRoC style)?
    const auto names = splitHeader(t);
    TextLineParser candidate;
    std::string error;
    if (!candidate.setColumns(names, options_.units, options_.g_m_s2, options_.sample_rate_hz, error)) {
      if (comment) return;  // an ordinary comment
      bad("neither a data row nor a header whose columns can be mapped: " + error, false);
      return;
    }
    ++counters_.header_lines;
    if (mapping_source_ == "operator") {
      if (candidate.fieldCount() != parser_.fieldCount()) {
        warnings_.add({options_.source_name, line_number_, line_offset_,
                       "the device's header has " + std::to_string(candidate.fieldCount()) + " columns, --columns " +
                           std::to_string(parser_.fieldCount()) + ": --columns is used"});
      }
      return;
    }
    if (names != names_) {
      names_ = names;
      candidate.setNegateAccel(options_.negate_accel);
      parser_ = candidate;
      mapping_source_ = "device header";
      mapping_changed_ = true;
    }
    return;
  }
  if (!parser_.mapped()) {
    ++counters_.unmapped_lines;
    bad("a data row before any header, and no --columns: the columns are unknown", false);
    return;
  }
  if (gap_pending_ && parser_.countTimed() && have_row_host_) {
    // The rows the outage swallowed: host time elapsed at the stream's rate.
    const double missed = std::round((host_time_s - last_row_host_s_) * options_.sample_rate_hz) - 1.0;
    if (missed > 0.0 && missed < 1e12) row_index_ += static_cast<std::uint64_t>(missed);
  }
  ImuSample s;
  std::string reason;
  const auto r = parser_.parse(t, s, reason);
  if (r == TextLineParser::Result::Skip) return;
  if (r == TextLineParser::Result::Bad) {
    bad(reason, true);
    return;
  }
  const std::size_t last_len = text::lastFieldLength(t);
  if (unterminated && prev_last_field_len_ > 0 && last_len < prev_last_field_len_) {
    ++counters_.cut_lines;
    bad("truncated last line: its last number has " + std::to_string(last_len) + " characters where the row before had " +
            std::to_string(prev_last_field_len_),
        true);
    return;
  }
  prev_last_field_len_ = last_len;
  // No time column: the row's place in the stream at the rate (a counter column is not used live).
  if (parser_.countTimed()) s.time_s = static_cast<double>(row_index_) / options_.sample_rate_hz;
  ++row_index_;
  onRow(s, host_time_s);
}

void TextStreamDecoder::onSentence(std::string_view t, double host_time_s) {
  const std::size_t start = t.rfind("$VN");
  if (start != std::string_view::npos && start > 0) {
    ++counters_.resyncs;  // garbage before the sentence on the same line (a partial sentence, noise)
    t = t.substr(start);
  }
  vectornav::Sentence vn;
  std::string reason;
  bool checksum_failure = false;
  const auto st = vectornav::parse(t, vn, reason, checksum_failure);
  if (st == vectornav::Status::OtherSentence) {
    ++counters_.other_sentences;
    return;
  }
  if (gap_pending_ && have_row_host_) {
    const double missed = std::round((host_time_s - last_row_host_s_) * options_.sample_rate_hz) - 1.0;
    if (missed > 0.0 && missed < 1e12) row_index_ += static_cast<std::uint64_t>(missed);
  }
  if (st == vectornav::Status::Bad) {
    if (checksum_failure) ++counters_.checksum_failures;
    bad(reason, t.substr(0, 3) == "$VN");
    return;
  }
  ImuSample s;
  s.time_s = static_cast<double>(row_index_) / options_.sample_rate_hz;
  ++row_index_;
  s.gyro_rad_s = vn.gyro_rad_s;
  s.accel_m_s2 = (options_.negate_accel ? -1.0 : 1.0) * vn.accel_m_s2;
  if (vn.kind == vectornav::Kind::Imu) s.temperature_c = vn.temperature_c;
  onRow(s, host_time_s);
}

void TextStreamDecoder::onRow(ImuSample& s, double host_time_s) {
  const bool after_gap = gap_pending_;
  gap_pending_ = false;
  if (after_gap) {
    s.flags |= sample_flags::kGap;
    const bool count_timed = options_.protocol == Protocol::VectorNav || parser_.countTimed();
    if (count_timed) {
      s.flags |= sample_flags::kHostTime;
    } else if (sequencer_.started() && !(s.time_s + time_offset_s_ > sequencer_.lastTime())) {
      // The device's clock restarted (a board reset by the replug): continue from the last time plus
      // the host time elapsed, instead of rejecting every row until the clock passes the old one.
      const double host_gap_s = std::max(host_time_s - last_row_host_s_, 1e-9);
      time_offset_s_ = sequencer_.lastTime() + host_gap_s - s.time_s;
      s.flags |= sample_flags::kHostTime;
      warnings_.add({options_.source_name, line_number_, line_offset_,
                     "device time restarted after the link loss: re-based on host time"});
    }
  }
  s.time_s += time_offset_s_;
  if (!plausible(s, sequencer_.started() ? s.time_s - sequencer_.lastTime() : 0.0)) {
    if (after_gap) gap_pending_ = true;
    return;
  }
  if (jump_held_) {  // the row before jumped ahead: this one tells a bad stamp from a gap
    jump_held_ = false;
    std::string why;
    if (sequencer_.loneJump(jumped_.s.time_s, s.time_s, why)) {
      ++counters_.time_anomalies;
      ++counters_.bad_lines;
      problems_.add({options_.source_name, jumped_.line, jumped_.offset, why});
    } else {
      take(jumped_.s, jumped_.host_s);
    }
  }
  std::string reason;
  const auto step = sequencer_.check(s, reason);
  if (step == RowSequencer::Step::Back) {
    ++counters_.time_anomalies;
    if (after_gap) gap_pending_ = true;
    bad(reason, false);
    return;
  }
  if (step == RowSequencer::Step::Jump && !after_gap) {  // after a link loss a jump is expected
    jumped_ = {s, host_time_s, line_number_, line_offset_};
    jump_held_ = true;
    return;
  }
  take(s, host_time_s);
}

void TextStreamDecoder::take(ImuSample& s, double host_time_s) {
  sequencer_.accept(s);
  last_row_host_s_ = host_time_s;
  have_row_host_ = true;
  if (s.dt_s == 0.0) {  // the very first row: its interval is the second's
    held_row_ = s;
    held_ = true;
    return;
  }
  if (held_) {
    held_ = false;
    held_row_.dt_s = s.dt_s;
    if (plausible(held_row_, held_row_.dt_s)) deliver(held_row_);  // increments: checked once dt is known
  }
  deliver(s);
}

bool TextStreamDecoder::rates() const { return options_.protocol == Protocol::VectorNav || parser_.map().rates; }

bool TextStreamDecoder::plausible(const ImuSample& s, double dt_s) {
  std::string why;
  if (plausibleSample(s, rates(), dt_s, options_.range, why)) return true;
  ++counters_.implausible_lines;
  bad(why, false);  // its row index is taken already
  return false;
}

void TextStreamDecoder::deliver(ImuSample& s) {
  std::string gap;
  sequencer_.finish(s, rates(), gap);
  // As every command applies --axes to what it reads (app/cli/input_options.hpp).
  if (C_body_sensor_) applyAxes(s, *C_body_sensor_);
  if (!gap.empty()) warnings_.add({options_.source_name, line_number_, line_offset_, gap});
  if (s.has(sample_flags::kGap) && sequencer_.nominalInterval() > 0.0) {
    const double missed = std::round(s.dt_s / sequencer_.nominalInterval()) - 1.0;
    if (missed > 0.0 && missed < 1e12) counters_.lost_samples += static_cast<std::uint64_t>(missed);
  }
  ++counters_.samples;
  ready_.push_back(s);
}

}  // namespace sd
