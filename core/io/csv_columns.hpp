#pragma once
// Column names of delimited text files -> what each column holds and its factor to SI.
// Accepted names (case-insensitive), with the unit as a suffix or in brackets:
//   time_s, "time [s]", "#timestamp [ns]" (EuRoC), t_ms
//   gyro_x_rad_s, "gyro_x [deg/s]", gx, wx, omega_x, "w_RS_S_x [rad s^-1]"
//   accel_x_m_s2, "accel_x [g]", ax, acc_x, "a_RS_S_x [m s^-2]"
//   dtheta_x_rad, dvel_x_m_s (increments), temperature_c / temp, flags
// Columns with other names are ignored (and listed), a known name with an unknown unit is an error.

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace sd {

// Counter: a packet or sample counter (PacketCounter, sample_index, seq): never a time, but with a
// known sample rate it gives one that keeps gaps (time = (counter - first) / rate).
// TimeNanos: the nanoseconds part of a stamp split in two (ROS's header.stamp.secs / .nsecs).
enum class Quantity { Ignore, Time, Gyro, Accel, Dtheta, Dvel, Temperature, Flags, Counter, TimeNanos };

struct ColumnSpec {
  Quantity quantity = Quantity::Ignore;
  int axis = 0;         // 0, 1, 2 for x, y, z
  double to_si = 1.0;   // SI value = file value * to_si
  bool has_unit = false;
};

struct UnitOverrides {
  std::string time, gyro, accel;  // empty = from the header
  bool time_optional = false;     // a sample rate is known: a file without a time column is usable
};

struct ColumnMap {
  std::vector<ColumnSpec> columns;  // one per file column
  bool rates = true;                // gyro/accel (else dtheta/dvel)
  int time = -1;
  std::array<int, 3> angular{-1, -1, -1}, linear{-1, -1, -1};  // gyro or dtheta; accel or dvel
  int temperature = -1, flags = -1, counter = -1, time_nanos = -1;
  std::vector<std::string> ignored;  // names of ignored columns
};

// Splits a header line: on commas when it has any, else semicolons, else tabs, else runs of blanks.
// Trailing empty names (a line ending in a delimiter) are dropped: data rows never count them.
std::vector<std::string> splitHeader(std::string_view line);

// The column names from the text lines before the first data row (comments excluded). Usually the
// last line; two header rows (a group row with empty cells under each group's span, then an axis row,
// as RepoIMU's "Time (s);IMU Acceleration;;;" over ";X;Y;Z") are combined into one name per column,
// the group filled forward and its unit moved last: "IMU Acceleration X", "Gyroscope X (deg/s)".
std::vector<std::string> headerNames(const std::vector<std::string>& text_lines);

// A time column without a unit is in seconds unless its typical step (`step`, in the file's numbers)
// exceeds 1: no IMU samples slower than 1 Hz, so the step is then in ms, us or ns, whichever is the
// largest that makes it at most 0.1 s (a 10 Hz IMU in ms, 1 kHz in us, rostopic's "%time" in ns).
struct TimeUnitGuess {
  double to_si = 1.0;
  const char* name = "s";
};
TimeUnitGuess timeUnitFromStep(double step);

// Builds the map, or returns false with `error` naming the column and the problem.
bool mapColumns(const std::vector<std::string>& names, const UnitOverrides& units, double g_m_s2, ColumnMap& map,
                std::string& error);

}  // namespace sd
