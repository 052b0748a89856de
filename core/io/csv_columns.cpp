#include "core/io/csv_columns.hpp"

#include <algorithm>
#include <cctype>
#include <optional>

#include "core/io/text_fields.hpp"
#include "core/nav/units.hpp"

namespace sd {

namespace {

std::string lower(std::string_view s) {
  std::string out;
  for (char c : s) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
std::string_view trimView(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// Factor to SI of `unit` for quantity q (unit normalised: lower case, no blanks), or nullopt.
std::optional<double> unitFactor(Quantity q, const std::string& unit, double g) {
  auto any = [&](std::initializer_list<const char*> names) {
    return std::find(names.begin(), names.end(), unit) != names.end();
  };
  constexpr double d = units::kRadPerDeg;
  switch (q) {
    case Quantity::Time:
      if (any({"s", "sec", "seconds"})) return 1.0;
      if (any({"ms"})) return 1e-3;
      if (any({"us", "\xC2\xB5s"})) return 1e-6;
      if (any({"ns"})) return 1e-9;
      break;
    case Quantity::Gyro:
      if (any({"rad/s", "rads^-1", "rad_s", "rad/sec", "rps"})) return 1.0;
      if (any({"deg/s", "degs^-1", "deg_s", "dps", "\xC2\xB0/s"})) return d;
      if (any({"deg/h", "deg_h", "dph"})) return d / 3600.0;
      break;
    case Quantity::Accel:
      if (any({"m/s^2", "m/s2", "ms^-2", "m_s2", "m_s^2", "m/s/s", "mps2"})) return 1.0;
      if (any({"g"})) return g;
      if (any({"mg"})) return g * 1e-3;
      break;
    case Quantity::Dtheta:
      if (any({"rad"})) return 1.0;
      if (any({"deg"})) return d;
      break;
    case Quantity::Dvel:
      if (any({"m/s", "ms^-1", "m_s", "mps"})) return 1.0;
      break;
    case Quantity::Temperature:
      if (any({"c", "degc", "deg_c", "\xC2\xB0" "c", "celsius"})) return 1.0;
      break;
    default:
      break;
  }
  return std::nullopt;
}

const char* describe(Quantity q) {
  switch (q) {
    case Quantity::Time: return "a time (s, ms, us, ns)";
    case Quantity::Gyro: return "an angular rate (rad/s, deg/s, deg/h)";
    case Quantity::Accel: return "an acceleration (m/s^2, g, mg)";
    case Quantity::Dtheta: return "an angle increment (rad, deg)";
    case Quantity::Dvel: return "a velocity increment (m/s)";
    case Quantity::Temperature: return "a temperature (C)";
    default: return "this column";
  }
}

struct Stem {
  const char* name;
  Quantity q;
  bool axis;
  // A message's own stamp (ROS's header.stamp): found after leading words ("field.header.stamp") and
  // taken over a recording time ("%time", bagpy's "Time": when the bag wrote the message).
  bool message_stamp = false;
};
// Longest first among stems sharing a prefix, so "a_rs_s" wins over "a".
const Stem kStems[] = {
    {"header_stamp_nsecs", Quantity::TimeNanos, false, true}, {"header_stamp_nanosec", Quantity::TimeNanos, false, true},
    {"header_stamp_secs", Quantity::Time, false, true},       {"header_stamp_sec", Quantity::Time, false, true},
    {"header_stamp", Quantity::Time, false, true},
    {"angular_velocity", Quantity::Gyro, true}, {"angular_rate", Quantity::Gyro, true},
    {"gyroscope", Quantity::Gyro, true},        {"gyro", Quantity::Gyro, true},
    {"gyr", Quantity::Gyro, true},              {"omega", Quantity::Gyro, true},
    {"w_rs_s", Quantity::Gyro, true},           {"rate", Quantity::Gyro, true},
    {"w", Quantity::Gyro, true},                {"g", Quantity::Gyro, true},
    {"accelerometer", Quantity::Accel, true},   {"specific_force", Quantity::Accel, true},
    {"acceleration", Quantity::Accel, true},
    {"accel", Quantity::Accel, true},           {"acc", Quantity::Accel, true},
    {"a_rs_s", Quantity::Accel, true},          {"a", Quantity::Accel, true},
    {"f", Quantity::Accel, true},               {"delta_theta", Quantity::Dtheta, true},
    {"dtheta", Quantity::Dtheta, true},         {"dang", Quantity::Dtheta, true},
    {"delta_v", Quantity::Dvel, true},          {"dvel", Quantity::Dvel, true},
    {"dv", Quantity::Dvel, true},               {"timestamp", Quantity::Time, false},
    {"time", Quantity::Time, false},            {"gtime", Quantity::Time, false},
    {"t", Quantity::Time, false},               {"temperature", Quantity::Temperature, false},
    {"temp", Quantity::Temperature, false},     {"flags", Quantity::Flags, false},
    {"packet_counter", Quantity::Counter, false}, {"packetcounter", Quantity::Counter, false},
    {"sample_counter", Quantity::Counter, false}, {"sample_index", Quantity::Counter, false},
    {"counter", Quantity::Counter, false},      {"index", Quantity::Counter, false},
    {"sequence", Quantity::Counter, false},     {"seq", Quantity::Counter, false},
    {"count", Quantity::Counter, false},        {"sample", Quantity::Counter, false},
};

// Words before a stem that change what it measures: "FreeAcc" is acceleration without gravity, not
// specific force; a gravity or orientation column is no sensor reading.
bool qualifierChangesMeaning(std::string_view word) {
  for (const char* w : {"free", "delta", "gravity", "orientation", "euler", "quat", "quaternion", "mag", "magnetometer"})
    if (word == w) return true;
  return false;
}

// Matches base = stem [ '_' ] [axis] [ '_' unit ]; returns the unit suffix through `suffix`.
bool matchStem(const std::string& base, const Stem& st, int& axis, std::string& suffix) {
  const std::string stem = st.name;
  if (base.compare(0, stem.size(), stem) != 0) return false;
  std::size_t i = stem.size();
  if (st.axis) {
    if (i < base.size() && base[i] == '_') ++i;
    if (i >= base.size() || base[i] < 'x' || base[i] > 'z') return false;
    axis = base[i] - 'x';
    ++i;
  }
  if (i == base.size()) {
    suffix.clear();
    return true;
  }
  if (base[i] != '_' || i + 1 == base.size()) return false;
  suffix = base.substr(i + 1);
  return true;
}

}  // namespace

TimeUnitGuess timeUnitFromStep(double step) {
  if (!(step > 1.0)) return {};
  for (const TimeUnitGuess g : {TimeUnitGuess{1e-3, "ms"}, TimeUnitGuess{1e-6, "us"}})
    if (step * g.to_si <= 0.1) return g;
  return {1e-9, "ns"};
}

std::vector<std::string> splitHeader(std::string_view line) {
  std::vector<std::string> out;
  const char delim = line.find(',') != std::string_view::npos    ? ','
                     : line.find(';') != std::string_view::npos  ? ';'
                     : line.find('\t') != std::string_view::npos ? '\t'
                                                                 : ' ';
  std::size_t i = 0;
  while (i <= line.size()) {
    std::size_t j = line.find(delim, i);
    if (j == std::string_view::npos) j = line.size();
    const std::string_view f = trimView(line.substr(i, j - i));
    if (!(delim == ' ' && f.empty())) out.emplace_back(f);
    i = j + 1;
  }
  while (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

std::vector<std::string> headerNames(const std::vector<std::string>& text_lines) {
  if (text_lines.empty()) return {};
  std::vector<std::string> axis = splitHeader(text_lines.back());
  if (text_lines.size() < 2) return axis;
  const std::string& group_line = text_lines[text_lines.size() - 2];
  std::vector<std::string> group = splitHeader(group_line);
  // A group row leaves cells empty under its spans (RepoIMU's "IMU Acceleration;;;"), an axis row
  // often under the groups of one column (";X;Y;Z"); a title line over a header has neither and is
  // not a group row. A group row has no more cells than the axis row.
  auto blankCell = [](std::string_view line) {
    const std::string_view t = trimView(line);
    if (t.empty()) return false;
    const char d = t.find(',') != std::string_view::npos ? ',' : t.find(';') != std::string_view::npos ? ';' : '\t';
    if (t.front() == d || t.back() == d) return true;
    for (std::size_t i = t.find(d); i != std::string_view::npos; i = t.find(d, i + 1)) {
      std::size_t j = i + 1;
      while (j < t.size() && (t[j] == ' ' || (d != '\t' && t[j] == '\t'))) ++j;
      if (j < t.size() && t[j] == d) return true;
    }
    return false;
  };
  if (group.empty() || group.size() > axis.size() || !(blankCell(group_line) || blankCell(text_lines.back())))
    return axis;
  std::vector<std::string> names(axis.size());
  std::string current;
  for (std::size_t c = 0; c < axis.size(); ++c) {
    if (c < group.size() && !group[c].empty()) current = group[c];
    std::string g = current, unit;
    const auto open = g.find_first_of("[(");
    if (open != std::string::npos) {
      unit = " " + g.substr(open);
      g = std::string(trimView(g.substr(0, open)));
    }
    names[c] = axis[c].empty() ? current : g.empty() ? axis[c] + unit : g + " " + axis[c] + unit;
  }
  return names;
}

bool mapColumns(const std::vector<std::string>& names, const UnitOverrides& overrides, double g_m_s2, ColumnMap& map,
                std::string& error) {
  map = ColumnMap{};
  int gyro[3] = {-1, -1, -1}, accel[3] = {-1, -1, -1}, dth[3] = {-1, -1, -1}, dv[3] = {-1, -1, -1};
  bool time_is_message_stamp = false;
  for (std::size_t c = 0; c < names.size(); ++c) {
    std::string name = lower(trimView(names[c]));
    // '#' opens EuRoC's header, '%' rostopic's ("%time").
    while (!name.empty() && (name.front() == '#' || name.front() == '%')) name.erase(0, 1);
    std::string bracket;
    const auto open = name.find_first_of("[(");
    if (open != std::string::npos) {
      const auto close = name.find_first_of("])", open);
      bracket = name.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1);
      bracket.erase(std::remove(bracket.begin(), bracket.end(), ' '), bracket.end());
      name = name.substr(0, open);
    }
    std::string base(trimView(name));
    std::replace(base.begin(), base.end(), ' ', '_');
    std::replace(base.begin(), base.end(), '-', '_');
    std::replace(base.begin(), base.end(), '.', '_');
    ColumnSpec spec;
    std::string suffix;
    bool message_stamp = false;
    // The whole name first, then without its leading words ("IMU Gyroscope X" -> "gyroscope_x"),
    // unless a dropped word changes the meaning ("Free Acc X").
    for (std::size_t from = 0; from < base.size() && spec.quantity == Quantity::Ignore;) {
      const std::string rest = base.substr(from);
      for (const Stem& st : kStems) {
        int axis = 0;
        // A time must be named as one: "host_time_s" is another clock, "GPS time" too.
        if (from > 0 && st.q == Quantity::Time && !st.message_stamp) continue;
        if (!matchStem(rest, st, axis, suffix)) continue;
        // A suffix must be a unit of that quantity ("rate_x_foo" is not a rate).
        if (!suffix.empty() && !unitFactor(st.q, suffix, g_m_s2) && st.q != Quantity::Temperature &&
            st.q != Quantity::Counter)
          continue;
        spec.quantity = st.q;
        spec.axis = axis;
        message_stamp = st.message_stamp;
        break;
      }
      const auto next = base.find('_', from);
      if (next == std::string::npos || qualifierChangesMeaning(std::string_view(base).substr(from, next - from))) break;
      from = next + 1;
    }
    const std::string column = "column " + std::to_string(c + 1) + " '" + text::echo(names[c]);
    if (spec.quantity == Quantity::Ignore) {
      map.ignored.push_back(names[c]);
      map.columns.push_back(spec);
      continue;
    }
    std::string unit = !bracket.empty() ? bracket : suffix;
    const std::string& forced = spec.quantity == Quantity::Time    ? overrides.time
                                : spec.quantity == Quantity::Gyro  ? overrides.gyro
                                : spec.quantity == Quantity::Accel ? overrides.accel
                                                                   : std::string();
    if (!forced.empty()) unit = lower(forced);
    if (spec.quantity == Quantity::TimeNanos) {
      spec.to_si = 1e-9;
      spec.has_unit = true;
    } else if (!unit.empty() && spec.quantity != Quantity::Flags && spec.quantity != Quantity::Counter) {
      const auto f = unitFactor(spec.quantity, unit, g_m_s2);
      if (!f) {
        error = column + ": unknown unit '" + unit + "' for " + describe(spec.quantity);
        return false;
      }
      spec.to_si = *f;
      spec.has_unit = true;
    }
    int* slot = nullptr;
    switch (spec.quantity) {
      case Quantity::Time: slot = &map.time; break;
      case Quantity::Gyro: slot = &gyro[spec.axis]; break;
      case Quantity::Accel: slot = &accel[spec.axis]; break;
      case Quantity::Dtheta: slot = &dth[spec.axis]; break;
      case Quantity::Dvel: slot = &dv[spec.axis]; break;
      case Quantity::Temperature: slot = &map.temperature; break;
      case Quantity::Counter: slot = &map.counter; break;
      case Quantity::TimeNanos: slot = &map.time_nanos; break;
      default: slot = &map.flags; break;
    }
    if (*slot >= 0 && spec.quantity == Quantity::Time && message_stamp != time_is_message_stamp) {
      // Two clocks: the message's stamp wins, the other is listed as ignored.
      const int loser = message_stamp ? *slot : static_cast<int>(c);
      map.ignored.push_back(names[static_cast<std::size_t>(loser)]);
      if (!message_stamp) {
        map.columns.push_back(ColumnSpec{});
        continue;
      }
      map.columns[static_cast<std::size_t>(loser)] = ColumnSpec{};
      *slot = -1;
    }
    if (spec.quantity == Quantity::Time) time_is_message_stamp = message_stamp;
    if (*slot >= 0) {
      error = column + ": the same quantity as column " + std::to_string(*slot + 1) + " '" +
              text::echo(names[static_cast<std::size_t>(*slot)]);
      return false;
    }
    *slot = static_cast<int>(c);
    map.columns.push_back(spec);
  }
  if (map.time_nanos >= 0 && map.time < 0) {
    error = "column " + std::to_string(map.time_nanos + 1) + " '" + names[static_cast<std::size_t>(map.time_nanos)] +
            "' is the nanoseconds of a stamp whose seconds column is missing";
    return false;
  }
  auto complete = [](const int* a) { return a[0] >= 0 && a[1] >= 0 && a[2] >= 0; };
  if (map.time < 0 && !overrides.time_optional) {
    error = map.counter >= 0
                ? "column " + std::to_string(map.counter + 1) + " '" + names[static_cast<std::size_t>(map.counter)] +
                      "' is a sample counter, not a time; give the sample rate (--sample-rate HZ)"
                : "no time column (names like time_s, 'time [s]', '#timestamp [ns]'); give the sample rate "
                  "(--sample-rate HZ) or name the columns with --columns";
    return false;
  }
  if (complete(dth) && complete(dv)) {
    map.rates = false;
    std::copy(dth, dth + 3, map.angular.begin());
    std::copy(dv, dv + 3, map.linear.begin());
  } else if (complete(gyro) && complete(accel)) {
    std::copy(gyro, gyro + 3, map.angular.begin());
    std::copy(accel, accel + 3, map.linear.begin());
  } else {
    error = "need gyro x, y, z and accel x, y, z columns (or dtheta and dvel x, y, z); name the columns with "
            "--columns";
    return false;
  }
  return true;
}

}  // namespace sd
