#include "core/sim/scenarios.hpp"

#include <cmath>

namespace sd::sim {

namespace {

using Eigen::Vector3d;
using units::degToRad;

constexpr double kRestStart_s = 10.0;  // bias capture and alignment
constexpr double kRestEnd_s = 10.0;

EulerAngles yaw(double rad) {
  return {0.0, 0.0, rad};
}

// One stop-and-go rectangle lap: each side at walking speed (minimum-jerk, peak 1.875 x mean speed,
// here 1.56 and 1.34 m/s), then a 5 s corner stop in which the cart turns 90 deg right on the spot.
void rectangleLap(TrajectoryBuilder& b) {
  for (int side = 0; side < 4; ++side) {
    const bool long_side = side % 2 == 0;
    b.forward(long_side ? 10.0 : 5.0, long_side ? 12.0 : 7.0);
    b.rest(1.5).rotate(yaw(degToRad(90.0)), 2.0).rest(1.5);
  }
}

void mixedRun(TrajectoryBuilder& b) {
  // The seed's push and return, then a turn on the spot and a straight run.
  b.forward(1.0, 2.0).rest(3.0).forward(-1.0, 2.0).rest(3.0);
  b.rotate(yaw(degToRad(90.0)), 3.0).rest(2.0).forward(8.0, 8.0);
  // A right-hand arc while driving (no side-slip), then up a 5 deg ramp (4 m on, 0.35 m up) and off.
  b.arc(3.0, degToRad(90.0), 6.0);
  b.rotate({0.0, degToRad(5.0), 0.0}, 1.0);
  const double psi = b.endAttitude().yaw_rad;
  b.move(Vector3d(4.0 * std::cos(psi), 4.0 * std::sin(psi), -0.35), 4.0);
  b.rotate({0.0, degToRad(-5.0), 0.0}, 1.0);
  b.rest(3.0);
  // Roll the cart 10 deg onto one side and back, then a full pitch loop (the cart on a rotating table).
  b.rotate({degToRad(10.0), 0.0, 0.0}, 2.0).rotate({degToRad(-10.0), 0.0, 0.0}, 2.0).rest(2.0);
  b.rotate({0.0, degToRad(360.0), 0.0}, 8.0).rest(5.0);
  // A left half-circle, a turn on the spot, a straight run with a yaw wobble (side-slip), one lap.
  b.arc(2.0, degToRad(-180.0), 8.0).rest(3.0);
  b.rotate(yaw(degToRad(-90.0)), 3.0).rest(2.0);
  b.moveAndRotate(Vector3d(3.0, -3.0, 0.0), yaw(degToRad(15.0)), 5.0);
  b.moveAndRotate(Vector3d(1.0, -1.0, 0.0), yaw(degToRad(-15.0)), 2.0).rest(5.0);
  rectangleLap(b);
}

// Multi-position calibration (imu_tk style, >= 12 distinct static poses): 18 attitudes (roll, pitch in
// degrees, absolute), each reached in 3 s and held for 6 s, so gravity points along 18 body directions.
void multiPosition(TrajectoryBuilder& b) {
  constexpr double kPoses[][2] = {{90, 0},   {180, 0},   {-90, 0},  {0, 0},     {0, 80},    {0, -80},
                                  {45, 0},   {-45, 0},   {0, 45},   {0, -45},   {45, 45},   {-45, 45},
                                  {45, -45}, {-45, -45}, {135, 30}, {-135, 30}, {135, -30}, {0, 0}};
  for (const auto& pose : kPoses) {
    const EulerAngles now = b.endAttitude();
    b.rotate({degToRad(pose[0]) - now.roll_rad, degToRad(pose[1]) - now.pitch_rad, 0.0}, 3.0).rest(6.0);
  }
}

}  // namespace

std::vector<std::string> scenarioNames() {
  return {"static", "seed_push", "yaw360", "pitch360", "rectangle", "mixed", "robot", "multi_position"};
}

std::optional<Scenario> makeScenario(std::string_view name, const ScenarioOptions& o, std::string& error) {
  if (!(std::abs(o.origin.lat_rad) < degToRad(89.0))) {
    error = "latitude must be within (-89, 89) deg (the cart's east axis is undefined at the poles)";
    return std::nullopt;
  }
  if (!std::isfinite(o.origin.lon_rad) || !std::isfinite(o.origin.height_m) ||
      std::abs(o.origin.height_m) > 10000.0) {
    error = "longitude must be finite and height within +-10 km";
    return std::nullopt;
  }
  TrajectoryBuilder b(o.origin, yaw(o.initial_yaw_rad));
  Scenario s;
  s.name = std::string(name);
  if (name == "static") {
    if (!(o.duration_s >= 1.0 && o.duration_s <= 86400.0)) {
      error = "static duration must be within [1, 86400] s";
      return std::nullopt;
    }
    b.rest(o.duration_s);
    s.description = "at rest";
  } else if (name == "seed_push") {
    b.rest(kRestStart_s).move(Vector3d(1.0, 0.0, 0.0), 2.0).rest(5.0).move(Vector3d(-1.0, 0.0, 0.0), 2.0);
    b.rest(kRestEnd_s);
    s.description = "1 m north in 2 s, 5 s stop, 1 m back in 2 s";
  } else if (name == "yaw360") {
    b.rest(kRestStart_s).rotate(yaw(2.0 * units::kPi), 8.0).rest(kRestEnd_s);
    s.description = "360 deg yaw on the spot in 8 s";
  } else if (name == "pitch360") {
    b.rest(kRestStart_s).rotate({0.0, 2.0 * units::kPi, 0.0}, 8.0).rest(kRestEnd_s);
    s.description = "360 deg pitch loop on the spot in 8 s";
  } else if (name == "rectangle") {
    if (o.laps < 1 || o.laps > 1000) {
      error = "laps must be within [1, 1000]";
      return std::nullopt;
    }
    b.rest(kRestStart_s);
    for (int i = 0; i < o.laps; ++i) rectangleLap(b);
    b.rest(kRestEnd_s - 1.5);  // the last corner already ends with 1.5 s at rest
    s.description = std::to_string(o.laps) + " stop-and-go laps of a 10 m x 5 m rectangle";
  } else if (name == "mixed") {
    b.rest(kRestStart_s + 5.0);
    mixedRun(b);
    b.rest(kRestEnd_s);
    s.description = "pushes, turns, arcs, a ramp, tilts, a pitch loop and a rectangle lap";
  } else if (name == "robot") {
    b.rest(kRestStart_s);
    for (int i = 0; i < 3; ++i) {
      b.forward(1.68, 6.0).rest(1.0).rotate(yaw(degToRad(180.0)), 4.0).rest(1.0);
    }
    b.rest(kRestEnd_s - 1.0);
    s.description = "three slow out-and-backs of 1.68 m, turning 180 deg on the spot";
  } else if (name == "multi_position") {
    b.rest(kRestStart_s);
    multiPosition(b);
    b.rest(kRestEnd_s - 6.0);  // the last pose is level and already held 6 s
    s.description = "18 static poses for multi-position calibration, 6 s each";
  } else {
    error = "unknown scenario '" + std::string(name) + "'";
    return std::nullopt;
  }
  s.trajectory = b.build();
  return s;
}

}  // namespace sd::sim
