#pragma once
// --mount-rpy R,P,Y | auto, shared by `process` and `export`: the IMU body frame's attitude on the
// vehicle (both forward-right-down), degrees at the edge. With a mount, --init-rpy and every attitude
// written are the vehicle's, and the NHC acts in the vehicle frame. `auto` estimates the IMU's pitch
// and yaw on the vehicle from the drive (filter states observed through the NHC; needs zupt+nhc).

#include <cmath>
#include <cstdio>
#include <string>

#include "app/cli/args.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/pipeline.hpp"

namespace sd::cli {

inline constexpr const char* kMountOptionHelp =
    "  --mount-rpy R,P,Y    the IMU's roll, pitch, yaw on the vehicle, degrees (default 0,0,0): --init-rpy\n"
    "                       and every attitude written are then the vehicle's, and the NHC acts in the\n"
    "                       vehicle frame\n"
    "  --mount-rpy auto     with --aiding zupt+nhc: estimate the IMU's pitch and yaw on the vehicle from\n"
    "                       the drive (printed with their 1-sigma); roll on the vehicle is taken as 0.\n"
    "                       What is found is the axis the accelerometers integrate along: the triad's\n"
    "                       own misalignment (a few tenths of a degree on MEMS units) is part of it\n";

// Fills options.mount / estimate_mount from --mount-rpy; call after the aiding options are set.
inline void mountOptionsFrom(const Args& args, PipelineOptions& options) {
  const auto v = args.value("mount-rpy");
  if (!v) return;
  if (*v == "auto") {
    if (options.aiding != AidingMode::ZuptNhc) {
      throw UsageError("--mount-rpy auto needs --aiding zupt+nhc: only the no-side-slip constraint sees the mount");
    }
    options.aiding_options.estimate_mount = true;
    return;
  }
  const auto rpy = args.numberList("mount-rpy", 3);
  for (double a : rpy) {
    if (!(std::abs(a) <= 360.0)) throw UsageError("--mount-rpy: angles must be degrees within [-360, 360], or auto");
  }
  options.mount = {units::degToRad(rpy[0]), units::degToRad(rpy[1]), units::degToRad(rpy[2])};
}

// "roll R pitch P yaw Y deg" with the estimated axes' 1-sigma, e.g. for the summary and headers.
inline std::string mountDescription(const MountEstimate& m) {
  char buf[200];
  if (m.estimated) {
    std::snprintf(buf, sizeof buf, "roll %.3f  pitch %.3f +- %.3f  yaw %.3f +- %.3f deg (estimated, 1-sigma)",
                  units::radToDeg(m.rpy.roll_rad), units::radToDeg(m.rpy.pitch_rad),
                  units::radToDeg(m.sigma_pitch_rad), units::radToDeg(m.rpy.yaw_rad), units::radToDeg(m.sigma_yaw_rad));
  } else {
    std::snprintf(buf, sizeof buf, "roll %.3f  pitch %.3f  yaw %.3f deg", units::radToDeg(m.rpy.roll_rad),
                  units::radToDeg(m.rpy.pitch_rad), units::radToDeg(m.rpy.yaw_rad));
  }
  return buf;
}

}  // namespace sd::cli
