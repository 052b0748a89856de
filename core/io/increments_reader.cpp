#include "core/io/increments_reader.hpp"

#include <cmath>

#include "core/io/text_fields.hpp"

namespace sd {

IncrementsReader::IncrementsReader(const std::string& path, ErrorPolicy policy) : lines_(path) {
  source_name_ = path;
  policy_ = policy;
  if (!lines_.isOpen()) failOpen("cannot open file");
}

bool IncrementsReader::readRow(ImuSample& s) {
  std::string_view line;
  std::string_view f[8];
  while (lines_.next(line)) {
    const std::string_view t = text::trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::size_t n = text::splitFields(t, f, 8);
    auto problem = [&](std::string reason) {
      return report({source_name_, lines_.lineNumber(), lines_.lineOffset(), std::move(reason)});
    };
    if (n != 7) {
      const std::string why = "expected 7 columns (time, 3 dtheta, 3 dvel), found " + std::to_string(n);
      if (!problem(lines_.lastLineUnterminated() ? why + " (truncated last line)" : why)) return false;
      continue;
    }
    double v[7];
    bool ok = true;
    for (int i = 0; i < 7 && ok; ++i) {
      const auto st = text::parseDouble(f[i], v[i]);
      if (st != text::NumberStatus::Ok) {
        ok = false;
        const std::string what = st == text::NumberStatus::NotFinite ? "non-finite value '" : "not a number: '";
        if (!problem("column " + std::to_string(i + 1) + ": " + what + text::echo(f[i]))) return false;
      }
    }
    if (!ok) continue;
    if (started_ && !(v[0] > last_time_s_)) {
      const std::string why = v[0] == last_time_s_ ? "duplicate time " : "time goes backwards to ";
      if (!problem(why + std::string(f[0]) + " s after " + std::to_string(last_time_s_) + " s")) return false;
      continue;
    }
    s = ImuSample{};
    s.time_s = v[0];
    s.dt_s = started_ ? v[0] - last_time_s_ : 0.0;
    s.dtheta_rad = {v[1], v[2], v[3]};
    s.dvel_m_s = {v[4], v[5], v[6]};
    incrementToRate(s);
    last_time_s_ = v[0];
    started_ = true;
    return true;
  }
  return false;
}

bool IncrementsReader::next(ImuSample& out) {
  if (stopped_on_error_) return false;
  if (have_pending_) {
    out = pending_;
    have_pending_ = false;
    return true;
  }
  if (!started_) {
    ImuSample first;
    if (!readRow(first)) return false;
    if (!readRow(pending_)) {
      failOpen("only one data row: the sample interval cannot be known");
      return false;
    }
    first.dt_s = pending_.dt_s;
    incrementToRate(first);
    have_pending_ = true;
    out = first;
    return true;
  }
  return readRow(out);
}

}  // namespace sd
