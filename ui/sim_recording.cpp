#include "ui/sim_recording.hpp"

#include "core/io/sample_writer.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/scenarios.hpp"
#include "core/sim/simulate.hpp"
#include "core/sim/vibration.hpp"

namespace sd::ui {

std::optional<NavState> writeSimulatedRecording(const QString& scenario, const QString& preset, quint64 seed,
                                                const QString& path, QString& error) {
  std::string err;
  const auto sc = sim::makeScenario(scenario.toStdString(), {}, err);
  if (!sc) {
    error = QString::fromStdString(err);
    return std::nullopt;
  }
  const auto model = sim::imuPreset(preset.toStdString());
  if (!model) {
    error = QStringLiteral("unknown IMU preset '%1'").arg(preset);
    return std::nullopt;
  }
  WriterOptions wo;
  wo.header_comments = {"simulated: scenario " + scenario.toStdString() + ", IMU " + preset.toStdString() +
                        ", seed " + std::to_string(seed) + ", cart wheel vibration (core/sim)"};
  auto writer = openWriter(path.toStdString(), wo, err);
  if (!writer) {
    error = QString::fromStdString(err);
    return std::nullopt;
  }
  sim::Simulator simulator(*sc, *model, seed);
  // A test cart's wheels shake the IMU while it rolls: without it an IMU-only detector cannot tell a
  // smooth cruise from rest, which real carts never ask of it (`strapdown simulate --vibration cart`).
  const sim::Vibration vibration(sim::cartVibration(), seed);
  sim::SimSample s;
  while (simulator.next(s)) {
    vibration.apply(s.imu, s.truth.nav.vel_n_m_s.norm());
    if (!writer->write(s.imu)) break;
  }
  if (!writer->close()) {
    error = QString::fromStdString(writer->error());
    return std::nullopt;
  }
  return simulator.initialTruth().nav;
}

}  // namespace sd::ui
