#include "ui/run_export.hpp"

#include <QDateTime>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <deque>

#include "core/io/export_run.hpp"
#include "core/io/mount_header.hpp"
#include "core/io/export_track.hpp"
#include "core/io/run_journal.hpp"
#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"
#include "report/pdf_report.hpp"
#include "report/report_builder.hpp"

namespace sd::ui {

namespace {
std::string num(double v) { return QString::number(v, 'g', 12).toStdString(); }

const char* aidingName(AidingMode m) {
  switch (m) {
    case AidingMode::None: return "none";
    case AidingMode::Zupt: return "zupt";
    case AidingMode::ZuptNhc: return "zupt+nhc";
  }
  return "none";
}

QJsonObject metadata(const RunExportRequest& r, const RunExportResult& res) {
  const PipelineOptions& o = r.options;
  const EulerAngles e = eulerFromDcm(o.initial.C_n_b);
  QJsonArray notes;
  for (const Annotation& a : r.annotations)
    notes.append(QJsonObject{{QStringLiteral("start_s"), a.start_s},
                             {QStringLiteral("end_s"), a.end_s},
                             {QStringLiteral("label"), a.label},
                             {QStringLiteral("category"), a.category}});
  auto vec = [](const Eigen::Vector3d& v) { return QJsonArray{v.x(), v.y(), v.z()}; };
  return QJsonObject{
      {QStringLiteral("format"), QStringLiteral("strapdown-export")},
      {QStringLiteral("software_version"), QStringLiteral(STRAPDOWN_VERSION)},
      {QStringLiteral("exported_utc"), QDateTime::currentDateTimeUtc().toString(Qt::ISODate)},
      {QStringLiteral("source"), r.source},
      {QStringLiteral("csv"), r.csv_path},
      {QStringLiteral("rows"), static_cast<double>(res.rows)},
      {QStringLiteral("time_range_s"), QJsonArray{std::isfinite(r.from_s) ? QJsonValue(r.from_s) : QJsonValue(),
                                                  std::isfinite(r.to_s) ? QJsonValue(r.to_s) : QJsonValue()}},
      {QStringLiteral("settings"),
       QJsonObject{{QStringLiteral("aiding"), QString::fromLatin1(aidingName(o.aiding))},
                   {QStringLiteral("detector"), QString::fromLatin1(toString(o.detector.kind).data(),
                                                                  static_cast<qsizetype>(toString(o.detector.kind).size()))},
                   {QStringLiteral("detector_window"), o.detector.window},
                   {QStringLiteral("detector_multiplier"), o.detector.multiplier},
                   {QStringLiteral("detector_from_rest"), o.detector_from_rest},
                   {QStringLiteral("rest_capture_s"), o.rest_capture_s},
                   {QStringLiteral("axes"), r.axes.isEmpty() ? QStringLiteral("x,y,z") : r.axes},
                   {QStringLiteral("mount_rpy_deg"), QJsonArray{units::radToDeg(o.mount.roll_rad),
                                                                units::radToDeg(o.mount.pitch_rad),
                                                                units::radToDeg(o.mount.yaw_rad)}},
                   {QStringLiteral("mount_estimated"), o.aiding_options.estimate_mount},
                   {QStringLiteral("gyro_bias_rad_s"), vec(o.gyro_bias_rad_s)},
                   {QStringLiteral("accel_bias_m_s2"), vec(o.accel_bias_m_s2)}}},
      {QStringLiteral("initial"),
       QJsonObject{{QStringLiteral("lat_deg"), units::radToDeg(o.initial.lat_rad)},
                   {QStringLiteral("lon_deg"), units::radToDeg(o.initial.lon_rad)},
                   {QStringLiteral("height_m"), o.initial.height_m},
                   {QStringLiteral("vel_n_m_s"), vec(o.initial.vel_n_m_s)},
                   {QStringLiteral("roll_deg"), units::radToDeg(e.roll_rad)},
                   {QStringLiteral("pitch_deg"), units::radToDeg(e.pitch_rad)},
                   {QStringLiteral("yaw_deg"), units::radToDeg(e.yaw_rad)}}},
      {QStringLiteral("annotations"), notes}};
}
}  // namespace

RunExportResult exportRun(const RunExportRequest& r) {
  RunExportResult res;
  if (r.samples.empty()) {
    res.error = QStringLiteral("nothing to export: no samples in this session");
    return res;
  }
  const std::span<const ImuSample> samples = r.samples.span();
  std::vector<double> times;
  times.reserve(samples.size());
  for (const ImuSample& s : samples)
    if (s.dt_s > 0.0) times.push_back(s.time_s);  // the Pipeline ignores the others
  std::vector<ExportAnnotation> notes;
  for (const Annotation& a : r.annotations) notes.push_back({a.start_s, a.end_s, a.label.toStdString()});
  const std::vector<std::string> events = assignEvents(times, notes);

  const bool aided = r.options.aiding != AidingMode::None;
  ExportCsvWriter writer(r.csv_path.toStdString(), defaultExportColumns(false, aided));
  if (!writer.ok()) {
    res.error = QString::fromStdString(writer.error());
    return res;
  }
  PipelineOptions options = r.options;
  const ImuSample* first = nullptr;
  for (const ImuSample& s : samples)
    if (s.dt_s > 0.0) {
      first = &s;
      break;
    }
  if (!first) {
    res.error = QStringLiteral("nothing to export: no sample with a positive interval");
    return res;
  }
  options.initial.time_s = first->time_s - first->dt_s;
  const EulerAngles e = eulerFromDcm(options.initial.C_n_b);
  writer.writeHeader({
      "strapdown-studio export (core/io ExportCsvWriter, as `strapdown export`), software version " +
          std::string(STRAPDOWN_VERSION) + ", exported " +
          QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString(),
      "input = " + r.source.toStdString(),
      std::string("settings.aiding = ") + aidingName(options.aiding),
      "settings.time_range_s = [" + num(r.from_s) + ", " + num(r.to_s) + "]",
      "initial.lat_deg,lon_deg,height_m = " + num(units::radToDeg(options.initial.lat_rad)) + ", " +
          num(units::radToDeg(options.initial.lon_rad)) + ", " + num(options.initial.height_m),
      "initial.roll_deg,pitch_deg,yaw_deg = " + num(units::radToDeg(e.roll_rad)) + ", " +
          num(units::radToDeg(e.pitch_rad)) + ", " + num(units::radToDeg(e.yaw_rad)),
      axesHeaderLine(r.axes.toStdString()),
      mountHeaderLine(options.mount, options.aiding_options.estimate_mount),
      "calibration.gyro_bias_rad_s = " + num(options.gyro_bias_rad_s.x()) + ", " + num(options.gyro_bias_rad_s.y()) +
          ", " + num(options.gyro_bias_rad_s.z()),
      "calibration.accel_bias_m_s2 = " + num(options.accel_bias_m_s2.x()) + ", " + num(options.accel_bias_m_s2.y()) +
          ", " + num(options.accel_bias_m_s2.z()),
      "yaw convention: heading from north, clockwise positive (NED, body FRD), degrees in [0, 360)",
      "units: SI and degrees as named; body FRD, navigation NED; accel is specific force; flags 0/1; "
      "detector statistic and threshold dimensionless; event = annotation labels"});

  // One output per sample, in order, possibly later than its sample (the ZUPT look-ahead).
  Pipeline pipeline(options);
  std::deque<std::size_t> queue;  // indices into samples; k-th queued sample has event k
  std::size_t event = 0;
  std::deque<std::size_t> event_of;
  auto take = [&](const std::vector<PipelineOutput>& outs) {
    for (const PipelineOutput& o : outs) {
      if (queue.empty()) break;
      const ImuSample& s = samples[queue.front()];
      if (s.time_s >= r.from_s && s.time_s <= r.to_s) {
        writer.write({&s, std::nan(""), &o, &events[event_of.front()]});
        ++res.rows;
      }
      queue.pop_front();
      event_of.pop_front();
    }
  };
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!(samples[i].dt_s > 0.0)) continue;
    queue.push_back(i);
    event_of.push_back(event++);
    take(pipeline.push(samples[i]));
  }
  take(pipeline.finish());
  res.samples = times.size();
  if (!writer.close()) {
    res.error = QString::fromStdString(writer.error());
    return res;
  }
  if (!r.json_path.isEmpty()) {
    QJsonObject root = metadata(r, res);
    if (!r.run_dir.isEmpty()) {
      // The run as it stands: device identity, recorder counters, calibration and thresholds in force.
      RunJsonContent meta;
      SessionJournal journal;
      std::string why;
      if (!readRunSession(r.run_dir.toStdString(), meta, journal, why)) {
        res.error = QString::fromStdString(why);
        return res;
      }
      root[QStringLiteral("run_folder")] = r.run_dir;
      root[QStringLiteral("run")] = QJsonDocument::fromJson(QByteArray::fromStdString(jsonToText(meta.root))).object();
    }
    QFile f(r.json_path);
    if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate) ||
        f.write(QJsonDocument(root).toJson()) < 0 || !f.flush()) {
      res.error = r.json_path + QStringLiteral(": ") + f.errorString();
      return res;
    }
  }
  if (res.rows == 0) {
    res.error = QStringLiteral("no samples with time_s in [%1, %2] s").arg(r.from_s).arg(r.to_s);
    return res;
  }
  res.ok = true;
  return res;
}

namespace {
// The report of the request's samples; with a run folder, its metadata (device, counters, calibration,
// thresholds) as the run holds it now.
std::optional<report::ReportData> reportOf(const RunExportRequest& r, QString& error) {
  if (r.samples.empty()) {
    error = QStringLiteral("no samples to report");
    return std::nullopt;
  }
  std::vector<ExportAnnotation> annotations;
  annotations.reserve(r.annotations.size());
  for (const Annotation& a : r.annotations) annotations.push_back({a.start_s, a.end_s, a.label.toStdString()});
  RunJsonContent meta;
  SessionJournal journal;
  std::string why;
  const bool have_run = !r.run_dir.isEmpty() && readRunSession(r.run_dir.toStdString(), meta, journal, why);
  if (!r.run_dir.isEmpty() && !have_run) {
    error = QString::fromStdString(why);
    return std::nullopt;
  }
  const bool smooth = r.options.record_for_smoothing && r.options.aiding != AidingMode::None;
  return report::reportFromSamples(r.samples.span(), r.options, smooth, annotations,
                                   (r.run_dir.isEmpty() ? r.source : r.run_dir).toStdString(), r.from_s, r.to_s,
                                   have_run ? &meta : nullptr);
}
}  // namespace

bool exportPdf(const PdfExportRequest& p, QString& error) {
  const auto data = reportOf(p.run, error);
  return data && report::writePdfReport(*data, p.pdf_path, &error);
}

bool exportPlotImages(const PdfExportRequest& p, const QString& dir, bool svg, QString& error) {
  const auto data = reportOf(p.run, error);
  QStringList written;
  return data && report::writePlotImages(*data, dir, svg ? report::ImageFormat::Svg : report::ImageFormat::Png,
                                         &written, &error);
}

bool exportTrack(const RunExportRequest& r, const QString& path, bool kml, QString& error) {
  const auto data = reportOf(r, error);
  if (!data) return false;
  const report::Series& s = data->series;
  std::vector<TrackPoint> track;
  track.reserve(s.time_s.size());
  for (std::size_t i = 0; i < s.time_s.size(); ++i) track.push_back({s.time_s[i], s.lat_deg[i], s.lon_deg[i], s.height_m[i]});
  std::vector<ExportAnnotation> notes;
  for (const Annotation& a : r.annotations)
    if (a.end_s >= r.from_s && a.start_s <= r.to_s) notes.push_back({a.start_s, a.end_s, a.label.toStdString()});
  TrackOptions options;
  options.name = QFileInfo(r.run_dir.isEmpty() ? r.source : r.run_dir).fileName().toStdString();
  std::string why;
  const bool ok = kml ? writeKml(path.toStdString(), track, notes, options, why)
                      : writeGpx(path.toStdString(), track, notes, options, why);
  if (!ok) error = QString::fromStdString(why);
  return ok;
}

}  // namespace sd::ui
