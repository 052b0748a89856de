#pragma once
// Shared fixture of the ui tests: the 20 s test-cart recording and bounded waits.

#include <QString>
#include <QTest>
#include <cstdio>

#include "ui/main_window.hpp"
#include "ui/session_model.hpp"

namespace test_ui {

// Bounded waits; each condition is met in well under a second here (a 20 s recording processes in
// tens of milliseconds), the bound only keeps a broken build from hanging.
constexpr int kWait_ms = 15000;

// 20 s at 200 Hz in the increments layout: 8 s level rest, 4 s of 1 m/s^2 forward (8..10 s) then back
// (10..12 s), 8 s rest, with small deterministic noise (a still sensor with zero variance would make
// the rest-derived thresholds degenerate): uniform +-0.5e-5 rad a sample on the gyros (+-0.057 deg/s),
// +-0.01 m/s^2 on the accelerometers, g = 9.79 m/s^2. With bad_line, line 102 is not a sample (it must
// be counted, not fatal).
inline QString writeCartRecording(const QString& dir, bool bad_line = false) {
  const QString path = dir + QStringLiteral("/cart.txt");
  std::FILE* f = std::fopen(path.toLocal8Bit().constData(), "w");
  std::fprintf(f, "# time_s dtheta_x dtheta_y dtheta_z dvel_x dvel_y dvel_z\n");
  const double dt = 0.005, g = 9.79;
  unsigned state = 12345u;
  auto noise = [&state] {
    state = state * 1664525u + 1013904223u;
    return (static_cast<double>(state >> 8) / 16777216.0 - 0.5);
  };
  for (int k = 1; k <= 4000; ++k) {
    const double t = k * dt;
    const double ax = (t > 8.0 && t <= 10.0) ? 1.0 : (t > 10.0 && t <= 12.0) ? -1.0 : 0.0;
    std::fprintf(f, "%.3f %.12e %.12e %.12e %.12e %.12e %.12e\n", t, 1e-5 * noise(), 1e-5 * noise(),
                 1e-5 * noise(), (ax + 0.02 * noise()) * dt, 0.02 * noise() * dt, (-g + 0.02 * noise()) * dt);
    if (bad_line && k == 100) std::fprintf(f, "this line is not a sample\n");
  }
  std::fclose(f);
  return path;
}

// A run of the window newer than after_job has completed.
inline bool waitRun(sd::ui::MainWindow& w, quint64 after_job) {
  return QTest::qWaitFor([&] { return w.session()->complete() && w.session()->job() > after_job; }, kWait_ms);
}

}  // namespace test_ui
