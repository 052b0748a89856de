#pragma once
// A simulated run folder for the export tests: the seed's push (10 s still, 1 m north in 2 s, 5 s
// stop, 1 m back in 2 s, 10 s still; 29 s at 207 Hz) with IMU300CC errors, written by RunWriter with
// its true start state and a few annotations (markers and a range; one label with XML and CSV
// special characters).

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/io/run_format.hpp"
#include "core/io/run_writer.hpp"
#include "core/nav/units.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/simulate.hpp"
#include "tests/test_util.hpp"

namespace sd::test {

inline constexpr double kSimRunLatDeg = 40.752169, kSimRunLonDeg = -89.672332, kSimRunHeightM = 250.0;

inline std::string writeSimulatedRun(const std::string& name, const std::string& scenario_name = "seed_push") {
  std::string error;
  const auto scenario = sim::makeScenario(scenario_name, {}, error);
  if (!scenario) throw std::runtime_error(error);
  sim::Simulator simulator(*scenario, *sim::imuPreset("imu300cc"), 2003);
  const NavState start = simulator.initialTruth().nav;
  RunMetadata meta;
  meta.source = "test";
  meta.device_port = "/dev/ttyUSB0";
  meta.device_serial_number = "0123456789";
  meta.init_lat_deg = units::radToDeg(start.lat_rad);
  meta.init_lon_deg = units::radToDeg(start.lon_rad);
  meta.init_height_m = start.height_m;
  meta.sections = {{"calibration", "{\"gyro_bias_deg_s\": [0.01, -0.02, 0.005]}"},
                   {"thresholds", "{\"gyro_deg_s\": 0.5, \"accel_g\": 0.01}"}};
  meta.annotations = {{10.0, "push <north> & \"go\""}, {12.0, "stop, wait"}, {14.5, "push back"}};
  meta.counters.gaps = 1;
  meta.counters.checksum_failures = 2;
  const std::string dir = scratchPath(name);
  RunWriter w(dir, meta);
  if (!w.ok()) throw std::runtime_error(w.error());
  for (sim::SimSample s; simulator.next(s);) w.writeSample(s.imu, 0.5 + s.imu.time_s);
  if (!w.close()) throw std::runtime_error(w.error());
  return dir;
}

}  // namespace sd::test
