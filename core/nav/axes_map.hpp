#pragma once
// Sensor -> body axes map (`--axes SPEC`). Our body frame is forward-right-down; most IMUs report in a
// right-handed z-up sensor frame. SPEC names, for body x, y and z in turn, the sensor axis (with sign)
// it equals: "x,-y,-z" means body x = sensor x, body y = -sensor y, body z = -sensor z (180 deg about x).
// The map is applied to angular rates AND specific force alike: only a proper rotation (det +1) keeps
// gyro and accelerometer consistent; a reflection (e.g. negating the accelerations alone, or one axis)
// would mirror the track, so it is refused.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "core/nav/imu_sample.hpp"

namespace sd {

// C_body_sensor from SPEC, or nullopt with `error` saying why (malformed, repeated axis, reflection).
std::optional<Eigen::Matrix3d> parseAxesSpec(const std::string& spec, std::string& error);
// The canonical SPEC of a signed permutation matrix ("x,y,z" for the identity).
std::string axesSpecString(const Eigen::Matrix3d& C_body_sensor);
// The map that reads a unit at rest as forward-right-down, from its mean specific force in the sensor
// frame (f points up at rest): the sensor axis nearest to up becomes body -z, another sensor axis body x
// (heading is the operator's), body y completes a right-handed frame. "x,y,z" for a z-down sensor,
// "x,-y,-z" for a z-up one.
Eigen::Matrix3d axesForGravity(const Eigen::Vector3d& mean_f_sensor);

// Rotates a sample from the sensor frame to the body frame: increments and, when present, rates.
void applyAxes(ImuSample& s, const Eigen::Matrix3d& C_body_sensor);

}  // namespace sd
