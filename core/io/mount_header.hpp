#pragma once
// The sensor axes and the mount as export headers and run metadata write them (degrees at the edge), so
// the command line, the window and the run folder say the same thing.

#include <cstdio>
#include <string>

#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"

namespace sd {

// "settings.axes = x,-y,-z (...)": the sensor -> body axes map the samples were read with.
inline std::string axesHeaderLine(const std::string& spec) {
  return "settings.axes = " + (spec.empty() ? std::string("x,y,z") : spec) +
         " (sensor -> body axes map; gyro and accel columns are in body axes)";
}

// "settings.mount_rpy_deg = R, P, Y (...)" or "... = auto (...)": one export header comment line.
inline std::string mountHeaderLine(const EulerAngles& mount, bool estimated) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.12g, %.12g, %.12g", units::radToDeg(mount.roll_rad),
                units::radToDeg(mount.pitch_rad), units::radToDeg(mount.yaw_rad));
  if (estimated) {
    return std::string("settings.mount_rpy_deg = auto from ") + buf +
           " (the IMU's pitch and yaw on the vehicle estimated through the NHC; roll, pitch, yaw columns are "
           "the vehicle's, gyro and accel columns the IMU's)";
  }
  return std::string("settings.mount_rpy_deg = ") + buf +
         " (the IMU's attitude on the vehicle; roll, pitch, yaw columns are the vehicle's, gyro and accel "
         "columns the IMU's)";
}

// The run.json "mount" section: {"roll_deg": R, "pitch_deg": P, "yaw_deg": Y, "estimated": false}.
inline std::string mountJsonSection(const EulerAngles& mount, bool estimated) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "{\"roll_deg\": %.12g, \"pitch_deg\": %.12g, \"yaw_deg\": %.12g, \"estimated\": %s}",
                units::radToDeg(mount.roll_rad), units::radToDeg(mount.pitch_rad), units::radToDeg(mount.yaw_rad),
                estimated ? "true" : "false");
  return buf;
}

}  // namespace sd
