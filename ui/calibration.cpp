#include "ui/calibration.hpp"

#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTextStream>
#include <algorithm>
#include <cmath>

#include "core/nav/earth.hpp"
#include "core/nav/gravity.hpp"
#include "core/nav/units.hpp"

namespace sd::ui {

namespace {
const char* const kAxisNames[6] = {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"};
const char* const kAxisUnits[6] = {"rad/s", "rad/s", "rad/s", "m/s^2", "m/s^2", "m/s^2"};

QJsonArray vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
bool readVec(const QJsonValue& j, Eigen::Vector3d& v) {
  const QJsonArray a = j.toArray();
  if (a.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    if (!a[i].isDouble()) return false;
    v(i) = a[i].toDouble();
  }
  return true;
}
}  // namespace

DetectorOptions captureDetector(const CaptureSettings& s) {
  DetectorOptions d;
  d.kind = DetectorKind::Variance;
  d.window = s.window;
  d.gyro_ref_var_rad2_s2 = s.gyro_var_threshold_rad2_s2;
  d.accel_ref_var_m2_s4 = s.accel_var_threshold_m2_s4;
  d.multiplier = 1.0;  // statistic = max over axes of variance / threshold
  return d;
}

CaptureRun::CaptureRun(const CaptureSettings& settings)
    : settings_(settings),
      detector_(captureDetector(settings)),
      capture_([&] {
        BiasCaptureOptions o;
        o.samples = settings.samples;
        o.wait_for_stationary = true;
        o.g_m_s2 = settings.g_m_s2;
        return o;
      }()) {
  ring_.resize(static_cast<std::size_t>(std::max(2, settings.window)));
}

CaptureState CaptureRun::feed(const ImuSample& s) {
  if (finished() || !(s.dt_s > 0.0)) return state();
  ring_[pushed_ % ring_.size()] = sampleRates(s);
  ++pushed_;
  const DetectorOutput d = detector_.update(s);
  return capture_.update(s, d.stationary);
}

double CaptureRun::progress() const {
  const double n = static_cast<double>(capture_.result().samples);
  return std::clamp(n / static_cast<double>(std::max<std::size_t>(1, settings_.samples)), 0.0, 1.0);
}

QString CaptureRun::message() const {
  switch (state()) {
    case CaptureState::Waiting:
      return QStringLiteral("waiting for the unit to be still (%1-sample window below every threshold)")
          .arg(settings_.window);
    case CaptureState::Collecting:
      return QStringLiteral("collecting: %1 of %2 still samples").arg(capture_.result().samples).arg(settings_.samples);
    case CaptureState::Done:
      return QStringLiteral("captured %1 still samples, %2 .. %3 s")
          .arg(capture_.result().samples)
          .arg(capture_.result().t0_s, 0, 'f', 3)
          .arg(capture_.result().t1_s, 0, 'f', 3);
    case CaptureState::Aborted:
      return QStringLiteral("ABORTED, keep the unit still: ") + QString::fromStdString(capture_.message());
  }
  return {};
}

std::optional<Eigen::Matrix<double, 6, 1>> CaptureRun::windowVariance() const {
  const std::size_t w = ring_.size();
  if (pushed_ < w) return std::nullopt;
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero(), m2 = mean;
  for (const auto& x : ring_) mean += x;
  mean /= static_cast<double>(w);
  for (const auto& x : ring_) m2 += (x - mean).cwiseAbs2();
  return Eigen::Matrix<double, 6, 1>(m2 / static_cast<double>(w - 1));  // unbiased, as the detector
}

Eigen::Matrix<double, 6, 1> CaptureRun::thresholds() const {
  Eigen::Matrix<double, 6, 1> t;
  t << settings_.gyro_var_threshold_rad2_s2, settings_.accel_var_threshold_m2_s4;
  return t;
}

CaptureBiases biasesFromCapture(const BiasCaptureResult& r, const NavState& start) {
  const double sl = std::sin(start.lat_rad), cl = std::cos(start.lat_rad);
  const Eigen::Matrix3d C_b_n = start.C_n_b.transpose();
  CaptureBiases b;
  b.gyro_rad_s = r.gyro_mean_rad_s - C_b_n * earthRateNed(sl, cl);
  b.accel_m_s2 = r.accel_mean_m_s2 - C_b_n * Eigen::Vector3d(0.0, 0.0, -normalGravity(sl, start.height_m));
  return b;
}

bool saveCapture(const QString& path, const CaptureFile& f, QString& error) {
  QFile out(path);
  if (!out.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) {
    error = path + QStringLiteral(": ") + out.errorString();
    return false;
  }
  Eigen::Matrix<double, 6, 1> bias;
  bias << f.biases.gyro_rad_s, f.biases.accel_m_s2;
  if (QFileInfo(path).suffix().compare(QStringLiteral("csv"), Qt::CaseInsensitive) == 0) {
    QTextStream ts(&out);
    ts.setRealNumberPrecision(17);
    ts << "# strapdown bias capture, " << f.result.samples << " samples, " << f.result.t0_s << " .. "
       << f.result.t1_s << " s, source " << f.source << "\n";
    ts << "axis,unit,mean,min,max,std_error,variance,bias\n";
    for (int i = 0; i < 6; ++i) {
      const AxisStats& a = f.result.si[static_cast<std::size_t>(i)];
      ts << kAxisNames[i] << ',' << kAxisUnits[i] << ',' << a.mean << ',' << a.min << ',' << a.max << ','
         << a.std_error << ',' << a.variance << ',' << bias(i) << '\n';
    }
  } else {
    QJsonObject root;
    root[QStringLiteral("format")] = QStringLiteral("strapdown-bias-capture");
    root[QStringLiteral("source")] = f.source;
    root[QStringLiteral("samples")] = static_cast<double>(f.result.samples);
    root[QStringLiteral("t0_s")] = f.result.t0_s;
    root[QStringLiteral("t1_s")] = f.result.t1_s;
    QJsonArray axes;
    for (int i = 0; i < 6; ++i) {
      const AxisStats& a = f.result.si[static_cast<std::size_t>(i)];
      axes.append(QJsonObject{{QStringLiteral("axis"), QString::fromLatin1(kAxisNames[i])},
                              {QStringLiteral("unit"), QString::fromLatin1(kAxisUnits[i])},
                              {QStringLiteral("mean"), a.mean},
                              {QStringLiteral("min"), a.min},
                              {QStringLiteral("max"), a.max},
                              {QStringLiteral("std_error"), a.std_error},
                              {QStringLiteral("variance"), a.variance}});
    }
    root[QStringLiteral("axes")] = axes;
    root[QStringLiteral("gyro_bias_rad_s")] = vec(f.biases.gyro_rad_s);
    root[QStringLiteral("accel_bias_m_s2")] = vec(f.biases.accel_m_s2);
    out.write(QJsonDocument(root).toJson());
  }
  if (!out.flush()) {
    error = path + QStringLiteral(": ") + out.errorString();
    return false;
  }
  return true;
}

std::optional<CaptureFile> loadCapture(const QString& path, QString& error) {
  QFile in(path);
  if (!in.open(QIODevice::ReadOnly)) {
    error = path + QStringLiteral(": ") + in.errorString();
    return std::nullopt;
  }
  QJsonParseError pe;
  const QJsonDocument doc = QJsonDocument::fromJson(in.readAll(), &pe);
  if (doc.isNull()) {
    error = QStringLiteral("%1: byte %2: %3").arg(path).arg(pe.offset).arg(pe.errorString());
    return std::nullopt;
  }
  const QJsonObject root = doc.object();
  if (root.value(QStringLiteral("format")).toString() != QStringLiteral("strapdown-bias-capture")) {
    error = path + QStringLiteral(": not a bias capture (\"format\" is not \"strapdown-bias-capture\")");
    return std::nullopt;
  }
  CaptureFile f;
  f.source = root.value(QStringLiteral("source")).toString();
  f.result.samples = static_cast<std::size_t>(root.value(QStringLiteral("samples")).toDouble());
  f.result.t0_s = root.value(QStringLiteral("t0_s")).toDouble();
  f.result.t1_s = root.value(QStringLiteral("t1_s")).toDouble();
  const QJsonArray axes = root.value(QStringLiteral("axes")).toArray();
  if (axes.size() != 6 || !readVec(root.value(QStringLiteral("gyro_bias_rad_s")), f.biases.gyro_rad_s) ||
      !readVec(root.value(QStringLiteral("accel_bias_m_s2")), f.biases.accel_m_s2)) {
    error = path + QStringLiteral(": needs 6 \"axes\" and 3-element \"gyro_bias_rad_s\", \"accel_bias_m_s2\"");
    return std::nullopt;
  }
  for (int i = 0; i < 6; ++i) {
    const QJsonObject a = axes[i].toObject();
    AxisStats& s = f.result.si[static_cast<std::size_t>(i)];
    s.mean = a.value(QStringLiteral("mean")).toDouble();
    s.min = a.value(QStringLiteral("min")).toDouble();
    s.max = a.value(QStringLiteral("max")).toDouble();
    s.std_error = a.value(QStringLiteral("std_error")).toDouble();
    s.variance = a.value(QStringLiteral("variance")).toDouble();
    const double scale = i < 3 ? units::kDegPerRad : 1.0 / units::kStandardGravity_m_s2;
    f.result.sensor[static_cast<std::size_t>(i)] = {s.mean * scale, s.min * scale, s.max * scale,
                                                    s.variance * scale * scale, s.std_error * scale};
  }
  for (int i = 0; i < 3; ++i) {
    f.result.gyro_mean_rad_s(i) = f.result.si[static_cast<std::size_t>(i)].mean;
    f.result.accel_mean_m_s2(i) = f.result.si[static_cast<std::size_t>(i + 3)].mean;
    f.result.gyro_std_error_rad_s(i) = f.result.si[static_cast<std::size_t>(i)].std_error;
    f.result.accel_std_error_m_s2(i) = f.result.si[static_cast<std::size_t>(i + 3)].std_error;
  }
  return f;
}

}  // namespace sd::ui
