#include "ui/session_journal.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QSpinBox>
#include <cmath>

#include "core/calib/bias_capture.hpp"
#include "core/nav/units.hpp"
#include "ui/calibration.hpp"
#include "ui/settings_panel.hpp"

namespace sd::ui {

namespace {

double fieldValue(const SettingsPanel* p, const char* name) {
  return QLocale::c().toDouble(p->field(QString::fromLatin1(name))->text());
}

// The panel's settings as journal entries, one per kind, in the order they are written.
std::vector<JournalEntry> settingsEntries(const SettingsPanel* p) {
  std::vector<JournalEntry> out;
  JournalEntry initial("initial");
  initial.number("lat_deg", fieldValue(p, "lat"))
      .number("lon_deg", fieldValue(p, "lon"))
      .number("height_m", fieldValue(p, "height"))
      .vector3("vel_n_m_s", Eigen::Vector3d::Zero())
      .number("roll_deg", fieldValue(p, "roll"))
      .number("pitch_deg", fieldValue(p, "pitch"))
      .number("yaw_deg", fieldValue(p, "yaw"))
      .flag("level_from_rest", p->levelFromRest());
  out.push_back(initial);
  JournalEntry aiding("aiding");
  aiding.text("mode", aidingModeName(static_cast<AidingMode>(p->aidingBox()->currentData().toInt())))
      .integer("residual_window", p->residualWindowBox()->value())
      .number("false_alarm", fieldValue(p, "false_alarm"));
  out.push_back(aiding);
  JournalEntry detector("detector");
  const auto kind = static_cast<DetectorKind>(p->detectorBox()->currentData().toInt());
  detector.text("profile", std::string(toString(p->profile())))
      .text("detector", std::string(toString(kind)))
      .integer("window", p->windowBox()->value())
      .number("multiplier", p->multiplierBox()->value())
      .flag("thresholds_from_rest", p->thresholdsFromRest())
      .vector3("gyro_var_rad2_s2", p->gyroVarThreshold_rad2_s2())
      .vector3("accel_var_m2_s4", p->accelVarThreshold_m2_s4());
  out.push_back(detector);
  JournalEntry mount("mount");
  mount.number("roll_deg", fieldValue(p, "mount_roll"))
      .number("pitch_deg", fieldValue(p, "mount_pitch"))
      .number("yaw_deg", fieldValue(p, "mount_yaw"))
      .flag("estimate", p->estimateMountBox()->isEnabled() && p->estimateMountBox()->isChecked());
  out.push_back(mount);
  JournalEntry cal("calibration_applied");
  cal.vector3("gyro_bias_rad_s", p->gyroBias_rad_s()).vector3("accel_bias_m_s2", p->accelBias_m_s2());
  out.push_back(cal);
  return out;
}

}  // namespace

SessionJournalWriter::SessionJournalWriter(SettingsPanel* panel, AnnotationModel* annotations, QObject* parent)
    : QObject(parent), panel_(panel), annotations_(annotations) {
  connect(annotations_, &QAbstractItemModel::rowsInserted, this,
          [this](const QModelIndex&, int first, int last) { onRowsInserted(first, last); });
  connect(annotations_, &QAbstractItemModel::dataChanged, this,
          [this](const QModelIndex& a, const QModelIndex& b) { onDataChanged(a.row(), b.row()); });
  connect(annotations_, &QAbstractItemModel::rowsAboutToBeRemoved, this,
          [this](const QModelIndex&, int first, int last) { onRowsAboutToBeRemoved(first, last); });
}

SessionJournalWriter::~SessionJournalWriter() = default;

bool SessionJournalWriter::attach(const QString& run_dir, bool adopt_current, QString& error) {
  detach();
  if (!QDir().mkpath(run_dir)) {
    error = run_dir + QStringLiteral(": cannot create the run folder");
    return false;
  }
  auto j = std::make_unique<RunJournal>(run_dir.toStdString());
  if (!j->ok()) {
    error = QString::fromStdString(j->error());
    return false;
  }
  journal_ = std::move(j);
  dir_ = run_dir;
  failed_ = false;
  last_.clear();
  journaled_annotations_.clear();
  if (adopt_current) {
    for (const JournalEntry& e : settingsEntries(panel_)) last_[e.kind()] = e.fields();
    for (const Annotation& a : annotations_->items()) journaled_annotations_[a.id] = a;
  } else {
    noteSettings();
    if (annotations_->rowCount() > 0) onRowsInserted(0, annotations_->rowCount() - 1);
  }
  return true;
}

void SessionJournalWriter::detach() {
  journal_.reset();
  dir_.clear();
  last_.clear();
  journaled_annotations_.clear();
}

void SessionJournalWriter::write(const JournalEntry& e) {
  if (!journal_) return;
  const double t = device_time_ ? device_time_() : std::nan("");
  if (!journal_->append(e, t) && !failed_) {
    failed_ = true;
    Q_EMIT failed(QStringLiteral("the run journal cannot be written (%1): what you enter now is not saved")
                      .arg(QString::fromStdString(journal_->error())));
  }
}

void SessionJournalWriter::noteSettings() {
  if (!journal_ || !panel_->options()) return;
  for (const JournalEntry& e : settingsEntries(panel_)) {
    auto& last = last_[e.kind()];
    if (last == e.fields()) continue;
    write(e);
    last = e.fields();
  }
}

void SessionJournalWriter::noteSession(const QString& source, int baud) {
  JournalEntry e("session");
  e.text("source", source.toStdString()).integer("baud", baud);
  write(e);
}

void SessionJournalWriter::noteCapture(const BiasCaptureResult& r, const CaptureBiases& b) {
  JournalEntry e("calibration_captured");
  e.number("t0_s", r.t0_s)
      .number("t1_s", r.t1_s)
      .integer("samples", static_cast<std::int64_t>(r.samples))
      .vector3("gyro_bias_rad_s", b.gyro_rad_s)
      .vector3("accel_bias_m_s2", b.accel_m_s2)
      .vector3("gyro_mean_rad_s", r.gyro_mean_rad_s)
      .vector3("accel_mean_m_s2", r.accel_mean_m_s2)
      .vector3("gyro_std_error_rad_s", r.gyro_std_error_rad_s)
      .vector3("accel_std_error_m_s2", r.accel_std_error_m_s2);
  write(e);
}

JournalEntry SessionJournalWriter::annotationEntry(const char* kind, const Annotation& a) {
  JournalEntry e(kind);
  e.integer("id", static_cast<std::int64_t>(a.id))
      .number("start_s", a.start_s)
      .number("end_s", a.end_s)
      .text("label", a.label.toStdString())
      .text("category", a.category.toStdString());
  return e;
}

void SessionJournalWriter::onRowsInserted(int first, int last) {
  if (!journal_) return;
  for (int row = first; row <= last; ++row) {
    const Annotation& a = annotations_->items()[static_cast<std::size_t>(row)];
    write(annotationEntry("annotation_add", a));
    journaled_annotations_[a.id] = a;
  }
}

void SessionJournalWriter::onDataChanged(int first, int last) {
  if (!journal_) return;
  for (int row = first; row <= last && row < annotations_->rowCount(); ++row) {
    const Annotation& a = annotations_->items()[static_cast<std::size_t>(row)];
    const auto it = journaled_annotations_.find(a.id);
    if (it != journaled_annotations_.end() && it->second.start_s == a.start_s && it->second.end_s == a.end_s &&
        it->second.label == a.label && it->second.category == a.category)
      continue;  // an edit that changed nothing
    write(annotationEntry(it == journaled_annotations_.end() ? "annotation_add" : "annotation_edit", a));
    journaled_annotations_[a.id] = a;
  }
}

void SessionJournalWriter::onRowsAboutToBeRemoved(int first, int last) {
  if (!journal_) return;
  for (int row = first; row <= last; ++row) {
    const Annotation& a = annotations_->items()[static_cast<std::size_t>(row)];
    if (journaled_annotations_.erase(a.id) == 0) continue;
    JournalEntry e("annotation_delete");
    e.integer("id", static_cast<std::int64_t>(a.id));
    write(e);
  }
}

void applyJournalToWindow(const SessionJournal& j, SettingsPanel* panel, AnnotationModel* annotations) {
  if (j.initial) {
    panel->setInitialPosition(j.initial->lat_deg, j.initial->lon_deg, j.initial->height_m);
    panel->setInitialAttitude(j.initial->roll_deg, j.initial->pitch_deg, j.initial->yaw_deg);
    panel->setLevelFromRest(j.initial->level_from_rest);
  }
  if (j.aiding) {
    panel->setAiding(j.aiding->mode);
    panel->residualWindowBox()->setValue(j.aiding->residual_window);
    panel->field(QStringLiteral("false_alarm"))->setText(QString::number(j.aiding->false_alarm, 'g', 17));
  }
  if (j.detector) {
    const JournalDetector& d = *j.detector;
    panel->setProfile(motionProfileFromString(d.profile).value_or(MotionProfile::Cart));
    panel->detectorBox()->setCurrentIndex(panel->detectorBox()->findData(static_cast<int>(d.kind)));
    panel->windowBox()->setValue(d.window);
    panel->multiplierBox()->setValue(d.multiplier);
    panel->setThresholdsFromRest(d.thresholds_from_rest);
    // The fields are in (deg/s)^2 and (m/s^2)^2, the journal in SI.
    const double k = units::kDegPerRad * units::kDegPerRad;
    const char* names[6] = {"var_gx", "var_gy", "var_gz", "var_ax", "var_ay", "var_az"};
    for (int i = 0; i < 3; ++i) {
      if (d.gyro_var_rad2_s2[i] > 0.0)
        panel->field(QString::fromLatin1(names[i]))->setText(QString::number(d.gyro_var_rad2_s2[i] * k, 'g', 12));
      if (d.accel_var_m2_s4[i] > 0.0)
        panel->field(QString::fromLatin1(names[i + 3]))->setText(QString::number(d.accel_var_m2_s4[i], 'g', 12));
    }
  }
  if (j.mount_rpy_deg) {
    const auto& m = *j.mount_rpy_deg;
    panel->setMount(m[0], m[1], m[2]);
    panel->estimateMountBox()->setChecked(j.estimate_mount);
  }
  if (j.calibration_applied) panel->setCalibration(j.calibration_applied->first, j.calibration_applied->second);
  for (const JournalAnnotation& a : j.annotations) {
    Annotation item;
    item.start_s = a.start_s;
    item.end_s = a.end_s;
    item.label = QString::fromStdString(a.label);
    item.category = QString::fromStdString(a.category);
    item.id = a.id;
    annotations->add(item);
  }
}

}  // namespace sd::ui
