#pragma once
// The start position a recording's header states, when it states one: the GyroView files Strapdown
// Studio writes (strapdown simulate, the bundled demo) say in line 5
//   "rate 207 Hz; start lat 40.752169000 deg, lon -89.672332000 deg, h 250.000 m, rpy 0 0 0 deg".
// Opening such a file fills the Settings with it instead of leaving 0 N 0 E.

#include <QFile>
#include <QRegularExpression>
#include <QString>
#include <cmath>
#include <optional>

namespace sd::ui {

struct HeaderStart {
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
  bool has_attitude = false;
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;
};

// Looks at the first 16 lines only (a header, never the data); nullopt without a plausible start.
inline std::optional<HeaderStart> headerStart(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) return std::nullopt;
  static const QString num = QStringLiteral("([-+]?[0-9]*\\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
  static const QRegularExpression pos(QStringLiteral("\\blat\\s+%1\\s*deg,\\s*lon\\s+%1\\s*deg(?:,\\s*h\\s+%1\\s*m)?").arg(num));
  static const QRegularExpression rpy(QStringLiteral("\\brpy\\s+%1\\s+%1\\s+%1\\s*deg").arg(num));
  for (int i = 0; i < 16 && !f.atEnd(); ++i) {
    const QString line = QString::fromUtf8(f.readLine(4096));
    const auto m = pos.match(line);
    if (!m.hasMatch()) continue;
    HeaderStart s;
    s.lat_deg = m.captured(1).toDouble();
    s.lon_deg = m.captured(2).toDouble();
    s.height_m = m.captured(3).isEmpty() ? 0.0 : m.captured(3).toDouble();
    if (!(std::abs(s.lat_deg) <= 90.0 && std::abs(s.lon_deg) <= 180.0 && std::isfinite(s.height_m))) return std::nullopt;
    if (const auto a = rpy.match(line); a.hasMatch()) {
      s.has_attitude = true;
      s.roll_deg = a.captured(1).toDouble();
      s.pitch_deg = a.captured(2).toDouble();
      s.yaw_deg = a.captured(3).toDouble();
    }
    return s;
  }
  return std::nullopt;
}

}  // namespace sd::ui
