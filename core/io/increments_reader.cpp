#include "core/io/increments_reader.hpp"

#include "core/io/text_fields.hpp"

namespace sd {

IncrementsReader::IncrementsReader(const std::string& path, ErrorPolicy policy) : TextSampleReader(path, policy) {
  setRatesFormat(false);
}

TextSampleReader::Row IncrementsReader::parseLine(std::string_view line, ImuSample& s, std::string& reason) {
  const std::string_view t = text::trim(line);
  if (t.empty() || t.front() == '#') return Row::Skip;
  std::string_view f[8];
  const std::size_t n = text::splitFields(t, f, 8);
  if (n != 7) {
    reason = "expected 7 columns (time, 3 dtheta, 3 dvel), found " + std::to_string(n);
    return Row::Bad;
  }
  double v[7];
  for (int i = 0; i < 7; ++i) {
    const auto st = text::parseDouble(f[i], v[i]);
    if (st != text::NumberStatus::Ok) {
      reason = "column " + std::to_string(i + 1) + ": " +
               (st == text::NumberStatus::NotFinite ? "non-finite value '" : "not a number: '") + text::echo(f[i]);
      return Row::Bad;
    }
  }
  s.time_s = v[0];
  s.dtheta_rad = {v[1], v[2], v[3]};
  s.dvel_m_s = {v[4], v[5], v[6]};
  return Row::Data;
}

}  // namespace sd
