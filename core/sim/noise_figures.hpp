#pragma once
// The aiding filter's noise figures for a simulated IMU model (the simulator's presets are the
// product's table of known IMUs).

#include "core/aiding/error_state_filter.hpp"
#include "core/aiding/imu_noise.hpp"
#include "core/sim/error_model.hpp"

namespace sd::sim {

// White noise densities as they are; Gauss-Markov biases as random walks with the same short-term
// growth (q = 2 sigma^2 / tau); scale-factor/misalignment allowance from the largest model term.
ImuNoise noiseFromModel(const ImuErrorModel& model);

// The filter's initial sensor uncertainty for a unit of this model: turn-on and in-run bias sigmas
// combined (what a fresh run of the unit may carry); navigation terms as in `base`.
InitialUncertainty initialUncertaintyFromModel(const ImuErrorModel& model, InitialUncertainty base = {});

}  // namespace sd::sim
