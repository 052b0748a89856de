#pragma once
// Splitting and number parsing shared by the text readers (whitespace, comma or tab separated).

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>

namespace sd::text {

inline bool isSeparator(char c) { return c == ' ' || c == '\t' || c == ',' || c == ';'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Splits into at most `max` fields; returns the number of fields found (which may exceed max: then only
// the first max are stored and the return value tells there were more).
inline std::size_t splitFields(std::string_view line, std::string_view* out, std::size_t max) {
  std::size_t n = 0, i = 0;
  const std::size_t len = line.size();
  while (i < len) {
    while (i < len && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= len) break;
    std::size_t j = i;
    while (j < len && !isSeparator(line[j])) ++j;
    if (n < max) out[n] = line.substr(i, j - i);
    ++n;
    // Skip trailing blanks and at most one explicit delimiter.
    while (j < len && (line[j] == ' ' || line[j] == '\t')) ++j;
    if (j < len && (line[j] == ',' || line[j] == ';')) ++j;
    i = j;
  }
  return n;
}

// The length of a row's last field (its sign not counted), for the truncated-last-line rule: a writer
// cut off inside the last number leaves a shorter field that still parses ("0.83122" -> "0.83").
inline std::size_t lastFieldLength(std::string_view line) {
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r')) line.remove_suffix(1);
  std::size_t i = line.size();
  while (i > 0 && !isSeparator(line[i - 1])) --i;
  std::size_t n = line.size() - i;
  if (n > 0 && (line[i] == '-' || line[i] == '+')) --n;  // "-0.49" and "0.83" are equally complete
  return n;
}

// A field as messages echo it: whole when short, else its first 40 bytes and its length, so a 10 MB
// token makes a one-line message (control bytes as '?', so a message stays one line).
inline std::string echo(std::string_view field) {
  constexpr std::size_t kMax = 40;
  std::string out(field.substr(0, kMax));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  if (field.size() > kMax) out += "...' (" + std::to_string(field.size()) + " bytes)";
  else out += "'";
  return out;
}

enum class NumberStatus { Ok, NotANumber, NotFinite };

// Parses a whole field as a double. "nan", "inf" parse but are reported as NotFinite.
inline NumberStatus parseDouble(std::string_view f, double& out) {
  const char* b = f.data();
  const char* e = b + f.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  if (r.ec != std::errc() || r.ptr != e) {
    if (r.ec == std::errc::result_out_of_range) return NumberStatus::NotFinite;
    return NumberStatus::NotANumber;
  }
  if (!(out - out == 0.0)) return NumberStatus::NotFinite;
  return NumberStatus::Ok;
}

// One pass over a row of numbers (the hot path of the ASCII readers): fields as splitFields cuts them,
// each parsed as by parseDouble into out[0..max). Fields past `max` are only counted.
struct NumberRow {
  std::size_t fields = 0;
  std::size_t bad = static_cast<std::size_t>(-1);  // index of the first field that is no finite number
  NumberStatus status = NumberStatus::Ok;          // and why
  std::string_view bad_text;
};

inline NumberRow parseNumberRow(std::string_view line, double* out, std::size_t max) {
  NumberRow row;
  const char* const begin = line.data();
  const char* const end = begin + line.size();
  const char* p = begin;
  auto blank = [](char c) { return c == ' ' || c == '\t'; };
  while (p < end) {
    while (p < end && blank(*p)) ++p;
    if (p >= end) break;
    const char* field = p;
    NumberStatus st = NumberStatus::Ok;
    double v = 0.0;
    const char* num = (*p == '+') ? p + 1 : p;
    const auto r = std::from_chars(num, end, v);
    const char* q = r.ptr;
    if (q == num || (q < end && !isSeparator(*q))) {
      st = NumberStatus::NotANumber;
      q = p;
      while (q < end && !isSeparator(*q)) ++q;
    } else if (r.ec == std::errc::result_out_of_range || !(v - v == 0.0)) {
      st = NumberStatus::NotFinite;
    } else if (r.ec != std::errc()) {
      st = NumberStatus::NotANumber;
    }
    if (row.fields < max) out[row.fields] = v;
    if (st != NumberStatus::Ok && row.bad == static_cast<std::size_t>(-1)) {
      row.bad = row.fields;
      row.status = st;
      row.bad_text = std::string_view(field, static_cast<std::size_t>(q - field));
    }
    ++row.fields;
    p = q;
    while (p < end && blank(*p)) ++p;
    if (p < end && (*p == ',' || *p == ';')) ++p;
  }
  return row;
}

}  // namespace sd::text
