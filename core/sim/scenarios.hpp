#pragma once
// The named test-cart scenarios. Every one starts with a rest of at least 10 s (bias capture and
// alignment) and ends at rest.
//   static     rest for duration_s
//   seed_push  the seed's run: 10 s rest, 1 m north in 2 s, 5 s stop, 1 m back in 2 s, 10 s rest
//   yaw360     10 s rest, 360 deg yaw on the spot in 8 s, 10 s rest
//   pitch360   10 s rest, 360 deg pitch (nose up, over the top) in 8 s, 10 s rest
//   rectangle  10 s rest, laps x (10 m, 5 m, 10 m, 5 m sides at walking speed, each followed by a
//              5 s stop with a 90 deg right turn on the spot in it), 10 s rest; 58 s a lap, 5 laps 308.5 s
//   mixed      a longer run: pushes, turns on the spot, arcs, a ramp, tilts, a pitch loop, a rectangle lap
//   robot      10 s rest, 3 x (1.68 m in 6 s, 1 s stop, 180 deg right turn on the spot in 4 s, 1 s stop),
//              10 s rest: a small robot's out-and-back (55 s)
//   multi_position  10 s rest, then 18 attitudes (roll/pitch up to 180/80 deg) each reached in 3 s and
//              held 6 s, ending level: poses for multi-position accelerometer/gyro calibration (172 s)

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/nav/geodesy.hpp"
#include "core/nav/units.hpp"
#include "core/sim/trajectory.hpp"

namespace sd::sim {

struct ScenarioOptions {
  // Default place: the seed's sample point (40.752169 N, 89.672332 W, 250 m).
  Geodetic origin{units::degToRad(40.752169), units::degToRad(-89.672332), 250.0};
  double initial_yaw_rad = 0.0;
  int laps = 5;              // rectangle: 5 laps, 308.5 s
  double duration_s = 60.0;  // static
};

struct Scenario {
  std::string name;
  std::string description;
  std::shared_ptr<const Trajectory> trajectory;
};

std::vector<std::string> scenarioNames();
// std::nullopt with `error` set when the name is unknown or an option is out of range.
std::optional<Scenario> makeScenario(std::string_view name, const ScenarioOptions& options,
                                     std::string& error);

}  // namespace sd::sim
