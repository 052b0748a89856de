#pragma once
// The start-state options shared by `process` and `export`: --init-lla, --init-vel, --init-rpy
// (degrees, metres, m/s at the edge; radians inside).

#include <cmath>
#include <string>

#include "app/cli/args.hpp"
#include "core/nav/nav_state.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/pipeline.hpp"

namespace sd::cli {

struct InitialStateDeg {
  double lla[3] = {0.0, 0.0, 0.0};  // lat_deg, lon_deg, height_m
  double vel[3] = {0.0, 0.0, 0.0};  // vel_n_m_s NED
  double rpy[3] = {0.0, 0.0, 0.0};  // roll_deg, pitch_deg, yaw_deg
};

// Overrides `s` (the defaults, e.g. a run's "initial") with the options given. Without --init-lla:
// a UsageError with `missing_lla` when it is not empty, else the default position is kept.
inline InitialStateDeg initialStateFrom(const Args& args, InitialStateDeg s, const std::string& missing_lla = "") {
  auto take = [&](const char* name, double* into) {
    if (!args.has(name)) return false;
    const auto v = args.numberList(name, 3);
    for (std::size_t k = 0; k < 3; ++k) into[k] = v[k];
    return true;
  };
  if (!take("init-lla", s.lla) && !missing_lla.empty()) throw UsageError(missing_lla);
  if (std::abs(s.lla[0]) > 90.0) throw UsageError("--init-lla: latitude must be within [-90, 90] deg");
  take("init-vel", s.vel);
  take("init-rpy", s.rpy);
  return s;
}

// Position, velocity and attitude of `nav` from `s` (the time is the caller's).
inline void applyInitialState(const InitialStateDeg& s, NavState& nav) {
  nav.lat_rad = units::degToRad(s.lla[0]);
  nav.lon_rad = units::degToRad(s.lla[1]);
  nav.height_m = s.lla[2];
  nav.vel_n_m_s = {s.vel[0], s.vel[1], s.vel[2]};
  nav.setAttitude({units::degToRad(s.rpy[0]), units::degToRad(s.rpy[1]), units::degToRad(s.rpy[2])});
}

// Without --init-rpy and without an attitude the input records (a run's "initial"), roll and pitch are
// levelled from the start rest (PipelineOptions::level_from_rest) and yaw is --init-yaw, else 0. The
// one rule of `process` and `export`. True when levelling.
inline bool levelUnlessGiven(const Args& args, bool recorded_attitude, InitialStateDeg& init, PipelineOptions& o) {
  if (args.has("init-rpy") && args.has("init-yaw")) throw UsageError("--init-yaw: give either --init-rpy or --init-yaw");
  if (args.has("init-rpy")) o.level_from_rest = false;  // over a journal's "level from the rest"
  if (args.has("init-rpy") || recorded_attitude) return false;
  o.level_from_rest = true;
  o.user_yaw = args.has("init-yaw");
  init.rpy[0] = init.rpy[1] = 0.0;
  init.rpy[2] = args.number("init-yaw", 0.0);
  return true;
}

}  // namespace sd::cli
