#pragma once
// A hardware-free session: a named test-cart scenario of core/sim through an IMU error preset, with the
// cart's wheel vibration while it rolls (sim::cartVibration), written as an increments recording the window then processes like any other file. Returns the true start
// state (the operator's "known start") so the panel can be initialised with it.

#include <QString>
#include <optional>

#include "core/nav/nav_state.hpp"

namespace sd::ui {

// scenario: a name of sim::scenarioNames() (e.g. "rectangle"); preset: sim::imuPresetNames().
std::optional<NavState> writeSimulatedRecording(const QString& scenario, const QString& preset, quint64 seed,
                                                const QString& path, QString& error);

}  // namespace sd::ui
