#include "core/io/text_sample_reader.hpp"

namespace sd {

TextSampleReader::TextSampleReader(const std::string& path, ErrorPolicy policy) : lines_(path) {
  source_name_ = path;
  policy_ = policy;
  if (!lines_.isOpen()) failOpen("cannot open file");
}

bool TextSampleReader::readRow(Row_& r) {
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
    if (kind == Row::Bad) {
      if (!problem(reason)) return false;
      continue;
    }
    std::string why;
    if (!sequencer_.accept(s, why)) {
      if (!problem(why)) return false;
      continue;
    }
    r.line = lines_.lineNumber();
    r.offset = lines_.lineOffset();
    return true;
  }
  return false;
}

void TextSampleReader::finish(Row_& r) {
  ImuSample& s = r.s;
  std::string gap;
  sequencer_.finish(s, rates_, gap);
  if (!gap.empty()) warn({source_name_, r.line, r.offset, gap});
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
