#pragma once
// The aiding options shared by `process` and `export`: --aiding, --smooth, --imu, --rest-capture-s.

#include "app/cli/args.hpp"
#include "core/pipeline/pipeline.hpp"
#include "core/sim/noise_figures.hpp"
#include "core/sim/presets.hpp"

namespace sd::cli {

// Fills the aiding part of `options` from `args`; returns whether --smooth was asked for.
inline bool aidingOptionsFrom(const Args& args, PipelineOptions& options) {
  if (const auto a = args.value("aiding")) {
    if (*a == "none") options.aiding = AidingMode::None;
    else if (*a == "zupt") options.aiding = AidingMode::Zupt;
    else if (*a == "zupt+nhc") options.aiding = AidingMode::ZuptNhc;
    else throw UsageError("--aiding: expected none, zupt or zupt+nhc, got '" + *a + "'");
  }
  const bool smooth = args.flag("smooth");
  if (smooth && options.aiding == AidingMode::None) throw UsageError("--smooth needs --aiding zupt or zupt+nhc");
  if (const auto preset = args.value("imu")) {
    const auto model = sim::imuPreset(*preset);
    if (!model) throw UsageError("--imu: unknown preset '" + *preset + "'");
    options.noise = sim::noiseFromModel(*model);
    options.initial_sigma = sim::initialUncertaintyFromModel(*model, options.initial_sigma);
  }
  options.rest_capture_s = args.number("rest-capture-s", options.rest_capture_s);
  if (!(options.rest_capture_s > 0.0)) throw UsageError("--rest-capture-s must be positive");
  options.record_for_smoothing = smooth;
  return smooth;
}

}  // namespace sd::cli
