#include "ui/settings_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QDoubleValidator>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>

#include "core/nav/axes_map.hpp"
#include "core/nav/units.hpp"
#include "ui/window_terms.hpp"

namespace sd::ui {

namespace {
double number(const QLineEdit* e) { return QLocale::c().toDouble(e->text().trimmed()); }
// No QValidator on the fields: a validator refuses keystrokes that leave the text out of range, so
// "200" typed into latitude became "20" and "1e9" into height "19" without a word. The text is kept as
// typed; a value that does not parse or lies outside [lo, hi] marks the field red and names the range.
bool valid(const QLineEdit* e) {
  bool ok = false;
  const double v = QLocale::c().toDouble(e->text().trimmed(), &ok);
  return ok && std::isfinite(v) && v >= e->property("lo").toDouble() && v <= e->property("hi").toDouble();
}
}  // namespace

QLineEdit* SettingsPanel::addField(const QString& name, double lo, double hi, int decimals, const QString& value) {
  auto* e = new QLineEdit(value, this);
  e->setObjectName(name);
  e->setProperty("lo", lo);
  e->setProperty("hi", hi);
  e->setProperty("decimals", decimals);
  e->setToolTip(QStringLiteral("allowed: %1 to %2").arg(lo).arg(hi));
  connect(e, &QLineEdit::textChanged, this, &SettingsPanel::onEdited);
  return e;
}

SettingsPanel::SettingsPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto group = [&](const QString& title) {
    auto* g = new QGroupBox(title, this);
    auto* f = new QFormLayout(g);
    f->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    layout->addWidget(g);
    return f;
  };
  auto* pos = group(QStringLiteral("Initial position (WGS-84)"));
  lat_ = addField(QStringLiteral("lat"), -90.0, 90.0, 10, QStringLiteral("0"));
  lon_ = addField(QStringLiteral("lon"), -180.0, 180.0, 10, QStringLiteral("0"));
  height_ = addField(QStringLiteral("height"), -1000.0, 20000.0, 3, QStringLiteral("0"));
  pos->addRow(QStringLiteral("latitude [deg]"), lat_);
  pos->addRow(QStringLiteral("longitude [deg]"), lon_);
  pos->addRow(QStringLiteral("height [m]"), height_);

  auto* att = group(QStringLiteral("Initial attitude"));
  roll_ = addField(QStringLiteral("roll"), -180.0, 180.0, 6, QStringLiteral("0"));
  pitch_ = addField(QStringLiteral("pitch"), -90.0, 90.0, 6, QStringLiteral("0"));
  yaw_ = addField(QStringLiteral("yaw"), -360.0, 360.0, 6, QStringLiteral("0"));
  att->addRow(QStringLiteral("roll [deg]"), roll_);
  att->addRow(QStringLiteral("pitch [deg]"), pitch_);
  att->addRow(QStringLiteral("yaw [deg]"), yaw_);
  auto_level_ = new QCheckBox(QStringLiteral("roll and pitch from the still start"), this);
  auto_level_->setChecked(true);
  auto_level_->setToolTip(QStringLiteral("level from the mean specific force of the first seconds at rest, as the "
                                         "command line does without --init-rpy; typing a roll or pitch, or an "
                                         "attitude from a run, a journal or Level, turns it off"));
  att->addRow(auto_level_);
  level_ = new QPushButton(QStringLiteral("Level from accelerometers"), this);
  level_->setToolTip(QStringLiteral("roll and pitch from the mean specific force of the still start "
                                    "(or of the Calibrate dock's capture window)"));
  gyrocompass_ = new QPushButton(QStringLiteral("Gyrocompass"), this);
  gyrocompass_->setToolTip(QStringLiteral("level, then yaw from the earth rate when the gyros are good enough "
                                          "(the verdict says why not)"));
  att->addRow(level_);
  att->addRow(gyrocompass_);
  align_status_ = new QLabel(this);
  align_status_->setObjectName(QStringLiteral("AlignStatus"));
  align_status_->setWordWrap(true);
  att->addRow(align_status_);

  auto* mount = group(QStringLiteral("IMU on the vehicle"));
  axes_ = new QLineEdit(this);
  axes_->setObjectName(QStringLiteral("axes"));
  axes_->setPlaceholderText(QStringLiteral("x,y,z: the sensor's axes are the body's"));
  connect(axes_, &QLineEdit::textChanged, this, &SettingsPanel::onEdited);
  mount->addRow(QStringLiteral("sensor axes"), axes_);
  mount_roll_ = addField(QStringLiteral("mount_roll"), -180.0, 180.0, 6, QStringLiteral("0"));
  mount_pitch_ = addField(QStringLiteral("mount_pitch"), -90.0, 90.0, 6, QStringLiteral("0"));
  mount_yaw_ = addField(QStringLiteral("mount_yaw"), -360.0, 360.0, 6, QStringLiteral("0"));
  for (QLineEdit* e : {mount_roll_, mount_pitch_, mount_yaw_})
    e->setToolTip(QStringLiteral("the IMU's attitude on the vehicle: the initial attitude and every attitude "
                                 "shown are the vehicle's, and the no-side-slip constraint acts in its frame"));
  mount->addRow(QStringLiteral("roll / pitch / yaw [deg]"), [&] {
    auto* row = new QHBoxLayout;
    for (QLineEdit* e : {mount_roll_, mount_pitch_, mount_yaw_}) row->addWidget(e);
    return row;
  }());
  estimate_mount_ = new QCheckBox(QStringLiteral("estimate pitch and yaw from the drive (ZUPT + NHC)"), this);
  mount->addRow(estimate_mount_);

  auto* aid = group(QStringLiteral("Aiding"));
  aiding_ = new QComboBox(this);
  aiding_->addItem(QStringLiteral("none (free inertial)"), static_cast<int>(AidingMode::None));
  aiding_->addItem(QStringLiteral("ZUPT"), static_cast<int>(AidingMode::Zupt));
  aiding_->addItem(QStringLiteral("ZUPT + NHC"), static_cast<int>(AidingMode::ZuptNhc));
  aid->addRow(QStringLiteral("mode"), aiding_);
  residual_window_ = new QSpinBox(this);
  residual_window_->setRange(3, 1000);
  residual_window_->setValue(ResidualDetectorOptions{}.window);
  residual_window_->setSuffix(QStringLiteral(" samples"));
  false_alarm_ = addField(QStringLiteral("false_alarm"), 1e-9, 0.5, 9, QStringLiteral("0.001"));
  aid->addRow(QStringLiteral("residual window"), residual_window_);
  aid->addRow(QStringLiteral("false alarm [-]"), false_alarm_);

  auto* det = group(QStringLiteral("Stationary detector"));
  profile_ = new QComboBox(this);
  profile_->addItem(QStringLiteral("cart (wheels, stops of seconds)"), static_cast<int>(MotionProfile::Cart));
  profile_->addItem(QStringLiteral("foot (stances of 0.1-0.6 s)"), static_cast<int>(MotionProfile::Foot));
  profile_->setToolTip(QStringLiteral("the motion profile that sets the detector and aiding defaults, as the "
                                      "command line's --profile (docs/aiding.md); the foot's GLRT is set by the "
                                      "profile"));
  det->addRow(QStringLiteral("profile"), profile_);
  kind_ = new QComboBox(this);
  for (DetectorKind k : {DetectorKind::Variance, DetectorKind::Glrt, DetectorKind::Seed})
    kind_->addItem(QString::fromLatin1(toString(k).data(), static_cast<qsizetype>(toString(k).size())),
                   static_cast<int>(k));
  window_ = new QSpinBox(this);
  window_->setRange(2, 2000);
  window_->setValue(DetectorOptions{}.window);
  window_->setSuffix(QStringLiteral(" samples"));
  multiplier_ = new QDoubleSpinBox(this);
  multiplier_->setRange(1.0, 1000.0);
  multiplier_->setDecimals(2);
  multiplier_->setSingleStep(0.25);
  multiplier_->setValue(DetectorOptions{}.multiplier);
  multiplier_->setToolTip(QStringLiteral("threshold = multiplier x variance of the start-of-run rest"));
  det->addRow(QStringLiteral("kind"), kind_);
  det->addRow(QStringLiteral("window"), window_);
  det->addRow(QStringLiteral("multiplier [-]"), multiplier_);
  threshold_mode_ = new QComboBox(this);
  threshold_mode_->addItem(QStringLiteral("x still-start variance"), true);
  threshold_mode_->addItem(QStringLiteral("fixed per axis"), false);
  threshold_mode_->setToolTip(QStringLiteral("variance detector: thresholds from the first seconds of rest, "
                                             "or the fixed per-axis window variances below"));
  det->addRow(QStringLiteral("thresholds"), threshold_mode_);
  // The seed report's cov_filter3 thresholds as defaults: 2.8, 7.2, 1 (deg/s)^2 and 0.01 (m/s^2)^2.
  const char* names[6] = {"var_gx", "var_gy", "var_gz", "var_ax", "var_ay", "var_az"};
  const char* defaults[6] = {"2.8", "7.2", "1", "0.01", "0.01", "0.01"};
  for (int i = 0; i < 6; ++i)
    var_[i] = addField(QString::fromLatin1(names[i]), 1e-12, 1e6, 12, QString::fromLatin1(defaults[i]));
  auto triple = [this](QLineEdit* a, QLineEdit* b, QLineEdit* c) {
    auto* row = new QHBoxLayout;
    for (QLineEdit* e : {a, b, c}) {
      e->setMinimumWidth(36);
      e->setMaximumWidth(70);
      row->addWidget(e);
    }
    return row;
  };
  det->addRow(QStringLiteral("gyro [(deg/s)^2]"), triple(var_[0], var_[1], var_[2]));
  det->addRow(QStringLiteral("accel [(m/s^2)^2]"), triple(var_[3], var_[4], var_[5]));
  for (QLineEdit* e : var_) e->setToolTip(QStringLiteral("x, y, z window-variance threshold (also the Calibrate "
                                                          "dock's motion check)"));

  auto* cal = group(QStringLiteral("Calibration (applied to every sample)"));
  calibration_ = new QLabel(this);
  calibration_->setObjectName(QStringLiteral("CalibrationLabel"));
  calibration_->setWordWrap(true);
  clear_calibration_ = new QPushButton(QStringLiteral("Clear"), this);
  cal->addRow(calibration_);
  cal->addRow(clear_calibration_);
  connect(clear_calibration_, &QPushButton::clicked, this,
          [this] { setCalibration(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()); });
  connect(level_, &QPushButton::clicked, this, &SettingsPanel::levelRequested);
  connect(gyrocompass_, &QPushButton::clicked, this, &SettingsPanel::gyrocompassRequested);

  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  layout->addStretch(1);

  connect(aiding_, &QComboBox::currentIndexChanged, this, &SettingsPanel::onEdited);
  connect(estimate_mount_, &QCheckBox::toggled, this, &SettingsPanel::onEdited);
  connect(kind_, &QComboBox::currentIndexChanged, this, &SettingsPanel::onEdited);
  connect(profile_, &QComboBox::currentIndexChanged, this, &SettingsPanel::onEdited);
  connect(auto_level_, &QCheckBox::toggled, this, &SettingsPanel::onEdited);
  // An attitude typed in is the operator's: no levelling over it.
  for (QLineEdit* e : {roll_, pitch_}) connect(e, &QLineEdit::textEdited, this, [this] { auto_level_->setChecked(false); });
  connect(window_, &QSpinBox::valueChanged, this, &SettingsPanel::onEdited);
  connect(residual_window_, &QSpinBox::valueChanged, this, &SettingsPanel::onEdited);
  connect(multiplier_, &QDoubleSpinBox::valueChanged, this, &SettingsPanel::onEdited);
  connect(threshold_mode_, &QComboBox::currentIndexChanged, this, &SettingsPanel::onEdited);
  setCalibration(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  onEdited();
}

QLineEdit* SettingsPanel::field(const QString& name) const { return findChild<QLineEdit*>(name); }

QString SettingsPanel::invalidReason() const {
  const std::pair<const QLineEdit*, const char*> fields[] = {
      {lat_, "latitude must be within [-90, 90] deg"}, {lon_, "longitude must be within [-180, 180] deg"},
      {height_, "height must be within [-1000, 20000] m"}, {roll_, "roll must be within [-180, 180] deg"},
      {pitch_, "pitch must be within [-90, 90] deg"},     {yaw_, "yaw must be within [-360, 360] deg"},
      {false_alarm_, "false alarm must be within [1e-9, 0.5]"},
      {mount_roll_, "mount roll must be within [-180, 180] deg"}, {mount_pitch_, "mount pitch must be within [-90, 90] deg"},
      {mount_yaw_, "mount yaw must be within [-360, 360] deg"},
      {var_[0], "gyro x variance threshold must be positive"}, {var_[1], "gyro y variance threshold must be positive"},
      {var_[2], "gyro z variance threshold must be positive"}, {var_[3], "accel x variance threshold must be positive"},
      {var_[4], "accel y variance threshold must be positive"}, {var_[5], "accel z variance threshold must be positive"}};
  for (const auto& [e, why] : fields)
    if (!valid(e)) return QStringLiteral("\"%1\": %2").arg(e->text(), QString::fromLatin1(why));
  if (const QString why = axesProblem(); !why.isEmpty()) return why;
  return {};
}

QString SettingsPanel::axesProblem() const {
  const std::string spec = axesSpec().toStdString();
  std::string error;
  if (spec.empty() || parseAxesSpec(spec, error)) return {};
  return inWindowTerms(QString::fromStdString(error));
}

void SettingsPanel::markAxes() {
  const QString why = axesProblem();
  axes_->setStyleSheet(why.isEmpty() ? QString() : QStringLiteral("QLineEdit { border: 2px solid #d04040; }"));
  axes_->setProperty("invalid", !why.isEmpty());
  if (!why.isEmpty()) {
    axes_->setToolTip(why);
  } else if (axes_->isEnabled()) {
    axes_->setToolTip(QStringLiteral("body forward, right, down as sensor axes with signs: x,-y,-z for a sensor "
                                     "whose z points up (most modern IMUs); applied to files, their replays and devices"));
  }
}

QString SettingsPanel::axesSpec() const { return axes_->text().trimmed(); }

void SettingsPanel::setAxesSpec(const QString& spec) { axes_->setText(spec); }

void SettingsPanel::setAxesApplies(bool applies, const QString& why) {
  axes_->setEnabled(applies);
  if (!applies) axes_->setToolTip(why);
  markAxes();
}

void SettingsPanel::onEdited() {
  for (QLineEdit* e : numberFields()) {
    const bool ok = valid(e);
    e->setStyleSheet(ok ? QString() : QStringLiteral("QLineEdit { border: 2px solid #d04040; }"));
    e->setProperty("invalid", !ok);
    e->setToolTip(QStringLiteral("%1allowed: %2 to %3")
                      .arg(ok ? QString() : QStringLiteral("not valid: \"%1\" - ").arg(e->text()))
                      .arg(e->property("lo").toDouble())
                      .arg(e->property("hi").toDouble()));
  }
  markAxes();
  const bool aided = aiding_->currentData().toInt() != static_cast<int>(AidingMode::None);
  residual_window_->setEnabled(aided);
  estimate_mount_->setEnabled(aiding_->currentData().toInt() == static_cast<int>(AidingMode::ZuptNhc));
  false_alarm_->setEnabled(aided);
  // Fixed thresholds are the variance detector's (Seed has the report's, GLRT its noise sigmas). The
  // foot profile sets its own detector (a GLRT on 20 ms with a stance-motion allowance).
  const bool cart = profile() == MotionProfile::Cart;
  if (cart != kind_->isEnabled()) {
    // The box shows the detector that runs: the foot's own GLRT while greyed, the operator's cart
    // choice back when the profile returns to cart.
    const QSignalBlocker block(kind_);
    if (!cart) cart_kind_index_ = kind_->currentIndex();
    kind_->setCurrentIndex(cart ? cart_kind_index_
                                : kind_->findData(static_cast<int>(detectorDefaults(profile()).kind)));
  }
  const bool variance = kind_->currentData().toInt() == static_cast<int>(DetectorKind::Variance);
  kind_->setEnabled(cart);
  window_->setEnabled(cart);
  residual_window_->setEnabled(cart && aided);
  threshold_mode_->setEnabled(cart && variance);
  multiplier_->setEnabled(cart && (!variance || thresholdsFromRest()));
  for (QLineEdit* e : var_) e->setEnabled(cart);
  const QString why = invalidReason();
  status_->setText(why.isEmpty() ? QString() : QStringLiteral("Not re-run: ") + why);
  if (why.isEmpty()) Q_EMIT changed();
}

int SettingsPanel::cartKindIndex() const { return kind_->isEnabled() ? kind_->currentIndex() : cart_kind_index_; }

MotionProfile SettingsPanel::profile() const { return static_cast<MotionProfile>(profile_->currentData().toInt()); }

void SettingsPanel::setProfile(MotionProfile p) { profile_->setCurrentIndex(profile_->findData(static_cast<int>(p))); }

std::optional<PipelineOptions> SettingsPanel::options() const {
  if (!invalidReason().isEmpty()) return std::nullopt;
  PipelineOptions o;
  o.initial.lat_rad = units::degToRad(number(lat_));
  o.initial.lon_rad = units::degToRad(number(lon_));
  o.initial.height_m = number(height_);
  o.initial.setAttitude({units::degToRad(number(roll_)), units::degToRad(number(pitch_)),
                         units::degToRad(number(yaw_))});
  o.level_from_rest = auto_level_->isChecked();
  o.user_yaw = true;  // the yaw field is the operator's (Gyrocompass is its own button)
  o.aiding = static_cast<AidingMode>(aiding_->currentData().toInt());
  applyMotionProfile(profile(), o);  // its defaults; for the cart the fields below then say the rest
  o.mount = {units::degToRad(number(mount_roll_)), units::degToRad(number(mount_pitch_)),
             units::degToRad(number(mount_yaw_))};
  o.aiding_options.estimate_mount = estimate_mount_->isEnabled() && estimate_mount_->isChecked();
  o.residual.false_alarm = number(false_alarm_);
  if (profile() == MotionProfile::Foot) {
    o.detector.false_alarm = o.residual.false_alarm;  // the field is the detector's that runs: the GLRT's
    o.gyro_bias_rad_s = gyro_bias_rad_s_;
    o.accel_bias_m_s2 = accel_bias_m_s2_;
    return o;
  }
  o.detector.kind = static_cast<DetectorKind>(kind_->currentData().toInt());
  o.detector.window = window_->value();
  o.detector.multiplier = multiplier_->value();
  o.residual.window = residual_window_->value();
  if (o.detector.kind == DetectorKind::Variance && !thresholdsFromRest()) {
    // statistic = max over axes of window variance / threshold, against 1
    o.detector_from_rest = false;
    o.detector.gyro_ref_var_rad2_s2 = gyroVarThreshold_rad2_s2();
    o.detector.accel_ref_var_m2_s4 = accelVarThreshold_m2_s4();
    o.detector.multiplier = 1.0;
  }
  o.gyro_bias_rad_s = gyro_bias_rad_s_;
  o.accel_bias_m_s2 = accel_bias_m_s2_;
  return o;
}

void SettingsPanel::setInitialPosition(double lat_deg, double lon_deg, double height_m) {
  lat_->setText(QString::number(lat_deg, 'f', 10));
  lon_->setText(QString::number(lon_deg, 'f', 10));
  height_->setText(QString::number(height_m, 'f', 3));
}

void SettingsPanel::setInitialAttitude(double roll_deg, double pitch_deg, double yaw_deg) {
  // Rounded to 1e-6 deg: more digits than the alignment's accuracy only clutter the field.
  auto text = [](double deg) { return QString::number(std::round(deg * 1e6) / 1e6, 'g', 12); };
  roll_->setText(text(roll_deg));
  pitch_->setText(text(pitch_deg));
  yaw_->setText(text(yaw_deg));
  auto_level_->setChecked(false);  // a given attitude
}

bool SettingsPanel::levelFromRest() const { return auto_level_->isChecked(); }

void SettingsPanel::setLevelFromRest(bool level) { auto_level_->setChecked(level); }

void SettingsPanel::setMount(double roll_deg, double pitch_deg, double yaw_deg) {
  auto text = [](double deg) { return QString::number(std::round(deg * 1e6) / 1e6, 'g', 12); };
  mount_roll_->setText(text(roll_deg));
  mount_pitch_->setText(text(pitch_deg));
  mount_yaw_->setText(text(yaw_deg));
}

void SettingsPanel::setAiding(AidingMode mode) {
  aiding_->setCurrentIndex(aiding_->findData(static_cast<int>(mode)));
}

QList<QLineEdit*> SettingsPanel::numberFields() const {
  QList<QLineEdit*> l{lat_, lon_, height_, roll_, pitch_, yaw_, false_alarm_, mount_roll_, mount_pitch_, mount_yaw_};
  for (QLineEdit* e : var_) l << e;
  return l;
}

Eigen::Vector3d SettingsPanel::gyroVarThreshold_rad2_s2() const {
  const double k = units::kRadPerDeg * units::kRadPerDeg;
  return Eigen::Vector3d(number(var_[0]), number(var_[1]), number(var_[2])) * k;
}

Eigen::Vector3d SettingsPanel::accelVarThreshold_m2_s4() const {
  return {number(var_[3]), number(var_[4]), number(var_[5])};
}

bool SettingsPanel::thresholdsFromRest() const { return threshold_mode_->currentData().toBool(); }

void SettingsPanel::setThresholdsFromRest(bool from_rest) {
  threshold_mode_->setCurrentIndex(threshold_mode_->findData(from_rest));
}

void SettingsPanel::setAlignmentMessage(const QString& text, bool error) {
  align_status_->setText(text);
  align_status_->setStyleSheet(error ? QStringLiteral("color: #d63c32;") : QString());
}

QString SettingsPanel::alignmentMessage() const { return align_status_->text(); }

void SettingsPanel::setCalibration(const Eigen::Vector3d& gyro_bias_rad_s, const Eigen::Vector3d& accel_bias_m_s2) {
  const bool same = gyro_bias_rad_s == gyro_bias_rad_s_ && accel_bias_m_s2 == accel_bias_m_s2_;
  gyro_bias_rad_s_ = gyro_bias_rad_s;
  accel_bias_m_s2_ = accel_bias_m_s2;
  const bool none = gyro_bias_rad_s.isZero(0.0) && accel_bias_m_s2.isZero(0.0);
  const Eigen::Vector3d g = gyro_bias_rad_s * units::kDegPerRad;
  const Eigen::Vector3d a = accel_bias_m_s2 * (1000.0 / units::kStandardGravity_m_s2);
  calibration_->setText(none ? QStringLiteral("none (Calibrate dock: capture, then Apply)")
                             : QStringLiteral("gyro bias %1 / %2 / %3 deg/s<br>accel bias %4 / %5 / %6 mg")
                                   .arg(g.x(), 0, 'f', 4)
                                   .arg(g.y(), 0, 'f', 4)
                                   .arg(g.z(), 0, 'f', 4)
                                   .arg(a.x(), 0, 'f', 2)
                                   .arg(a.y(), 0, 'f', 2)
                                   .arg(a.z(), 0, 'f', 2));
  clear_calibration_->setEnabled(!none);
  if (!same) onEdited();
}

void SettingsPanel::save(QSettings& s) const {
  s.beginGroup(QStringLiteral("panel"));
  for (const QLineEdit* e : numberFields()) s.setValue(e->objectName(), e->text());
  s.setValue(QStringLiteral("thresholds_from_rest"), thresholdsFromRest());
  s.setValue(QStringLiteral("gyro_bias_rad_s"), QVariantList{gyro_bias_rad_s_.x(), gyro_bias_rad_s_.y(), gyro_bias_rad_s_.z()});
  s.setValue(QStringLiteral("accel_bias_m_s2"), QVariantList{accel_bias_m_s2_.x(), accel_bias_m_s2_.y(), accel_bias_m_s2_.z()});
  s.setValue(QStringLiteral("aiding"), aiding_->currentData());
  s.setValue(QStringLiteral("estimate_mount"), estimate_mount_->isChecked());
  s.setValue(QStringLiteral("axes"), axesSpec());
  s.setValue(QStringLiteral("profile"), profile_->currentData());
  s.setValue(QStringLiteral("level_from_rest"), auto_level_->isChecked());
  s.setValue(QStringLiteral("detector"), kind_->itemData(cartKindIndex()));
  s.setValue(QStringLiteral("window"), window_->value());
  s.setValue(QStringLiteral("multiplier"), multiplier_->value());
  s.setValue(QStringLiteral("residual_window"), residual_window_->value());
  s.endGroup();
}

void SettingsPanel::restore(const QSettings& s) {
  const QString g = QStringLiteral("panel/");
  for (QLineEdit* e : numberFields()) {
    const QVariant v = s.value(g + e->objectName());
    if (v.isValid()) e->setText(v.toString());
  }
  if (const QVariant v = s.value(g + QStringLiteral("aiding")); v.isValid()) aiding_->setCurrentIndex(aiding_->findData(v.toInt()));
  if (const QVariant v = s.value(g + QStringLiteral("estimate_mount")); v.isValid()) estimate_mount_->setChecked(v.toBool());
  if (const QVariant v = s.value(g + QStringLiteral("axes")); v.isValid()) axes_->setText(v.toString());
  if (const QVariant v = s.value(g + QStringLiteral("profile")); v.isValid()) profile_->setCurrentIndex(profile_->findData(v.toInt()));
  if (const QVariant v = s.value(g + QStringLiteral("level_from_rest")); v.isValid()) auto_level_->setChecked(v.toBool());
  if (const QVariant v = s.value(g + QStringLiteral("detector")); v.isValid()) kind_->setCurrentIndex(kind_->findData(v.toInt()));
  if (const QVariant v = s.value(g + QStringLiteral("window")); v.isValid()) window_->setValue(v.toInt());
  if (const QVariant v = s.value(g + QStringLiteral("multiplier")); v.isValid()) multiplier_->setValue(v.toDouble());
  if (const QVariant v = s.value(g + QStringLiteral("residual_window")); v.isValid()) residual_window_->setValue(v.toInt());
  if (const QVariant v = s.value(g + QStringLiteral("thresholds_from_rest")); v.isValid()) setThresholdsFromRest(v.toBool());
  auto vec = [&](const QString& key) {
    const QVariantList l = s.value(g + key).toList();
    return l.size() == 3 ? Eigen::Vector3d(l[0].toDouble(), l[1].toDouble(), l[2].toDouble()) : Eigen::Vector3d::Zero();
  };
  setCalibration(vec(QStringLiteral("gyro_bias_rad_s")), vec(QStringLiteral("accel_bias_m_s2")));
}

}  // namespace sd::ui
