#include "ui/calibrate_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "core/nav/units.hpp"

namespace sd::ui {

namespace {
const char* const kRows[6] = {"gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};
constexpr double kMgPerMs2 = 1000.0 / units::kStandardGravity_m_s2;

QTableWidget* table(const QStringList& columns, QWidget* parent) {
  auto* t = new QTableWidget(6, static_cast<int>(columns.size()), parent);
  t->setHorizontalHeaderLabels(columns);
  QStringList rows;
  for (const char* r : kRows) rows << QString::fromLatin1(r);
  t->setVerticalHeaderLabels(rows);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->setSelectionMode(QAbstractItemView::NoSelection);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  t->horizontalHeader()->setMinimumSectionSize(30);
  QFont small = t->font();
  small.setPointSizeF(small.pointSizeF() * 0.9);
  t->setFont(small);
  t->horizontalHeader()->setFont(small);
  t->verticalHeader()->setFont(small);
  const int row_h = QFontMetrics(small).height() + 6;
  t->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  t->verticalHeader()->setDefaultSectionSize(row_h);
  t->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  t->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  t->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);  // the dock decides the width
  t->setMinimumWidth(200);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < t->columnCount(); ++c) {
      auto* item = new QTableWidgetItem;
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      t->setItem(r, c, item);
    }
  t->setWordWrap(false);
  // All six rows visible without a scroll bar (the dock scrolls as a whole).
  t->setFixedHeight(t->horizontalHeader()->sizeHint().height() + 6 * row_h + 2 * t->frameWidth() + 2);
  return t;
}

QString num(double v, int precision = 4) { return QString::number(v, 'g', precision); }
}  // namespace

CalibratePanel::CalibratePanel(QWidget* parent) : QWidget(parent) {
  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(4, 4, 4, 4);

  auto* cap = new QGroupBox(QStringLiteral("Stationary bias capture"), this);
  auto* form = new QFormLayout(cap);
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  mode_ = new QComboBox(cap);
  mode_->addItem(QStringLiteral("live, from now"), static_cast<int>(Mode::Live));
  mode_->addItem(QStringLiteral("first still window"), static_cast<int>(Mode::FirstStill));
  mode_->addItem(QStringLiteral("time range"), static_cast<int>(Mode::Range));
  mode_->setToolTip(QStringLiteral("live: the stream from the moment Capture is pressed; otherwise the loaded "
                                   "recording (the first still window, or every sample of a time range)"));
  mode_->setCurrentIndex(1);
  form->addRow(QStringLiteral("samples from"), mode_);
  from_ = new QDoubleSpinBox(cap);
  to_ = new QDoubleSpinBox(cap);
  for (QDoubleSpinBox* b : {from_, to_}) {
    b->setRange(-1e7, 1e7);
    b->setDecimals(2);
    b->setMinimumWidth(60);
    b->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    b->setSuffix(QStringLiteral(" s"));
  }
  to_->setValue(5.0);
  auto* range = new QHBoxLayout;
  range->addWidget(from_);
  range->addWidget(new QLabel(QStringLiteral(".."), cap));
  range->addWidget(to_);
  form->addRow(QStringLiteral("range"), range);
  samples_ = new QSpinBox(cap);
  samples_->setRange(20, 10000000);
  samples_->setValue(1000);
  samples_->setSuffix(QStringLiteral(" samples"));
  samples_->setToolTip(QStringLiteral("still samples to average (the seed used 200); the standard error of "
                                      "the mean falls as 1/sqrt(N)"));
  form->addRow(QStringLiteral("length"), samples_);
  capture_button_ = new QPushButton(QStringLiteral("Capture"), cap);
  abort_button_ = new QPushButton(QStringLiteral("Abort"), cap);
  abort_button_->setEnabled(false);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(capture_button_);
  buttons->addWidget(abort_button_);
  form->addRow(buttons);
  progress_ = new QProgressBar(cap);
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  progress_->setFormat(QStringLiteral("%p %"));
  form->addRow(progress_);
  message_ = new QLabel(QStringLiteral("no capture yet"), cap);
  message_->setWordWrap(true);
  form->addRow(message_);
  top->addWidget(cap);

  auto* var = new QGroupBox(QStringLiteral("Window variance against the thresholds"), this);
  auto* vl = new QVBoxLayout(var);
  variance_ = table({QStringLiteral("variance"), QStringLiteral("threshold")}, var);
  variance_->setToolTip(QStringLiteral("above its threshold on any axis: motion (the capture aborts)"));
  vl->addWidget(variance_);
  auto* var_units = new QLabel(QStringLiteral("gyro (deg/s)^2, accel (m/s^2)^2; red: motion"), var);
  var_units->setWordWrap(true);
  vl->addWidget(var_units);
  top->addWidget(var);

  auto* res = new QGroupBox(QStringLiteral("Captured statistics"), this);
  auto* rl = new QVBoxLayout(res);
  result_ = table({QStringLiteral("mean"), QStringLiteral("min"), QStringLiteral("max"), QStringLiteral("std err"),
                   QStringLiteral("bias")},
                  res);
  result_->setToolTip(QStringLiteral(
      "mean, min, max in deg/s and m/s^2; standard error of the mean and bias in deg/s (gyro) and mg (accel). "
      "Bias = mean - earth rate (gyro) or mean - gravity (accel) at the start attitude"));
  rl->addWidget(result_);
  auto* res_units = new QLabel(QStringLiteral("gyro rows in deg/s; accel rows in m/s^2, std error and bias in mg"), res);
  res_units->setWordWrap(true);
  rl->addWidget(res_units);
  apply_gyro_ = new QCheckBox(QStringLiteral("apply gyro bias"), res);
  apply_gyro_->setChecked(true);
  apply_accel_ = new QCheckBox(QStringLiteral("apply accelerometer bias"), res);
  apply_accel_->setToolTip(QStringLiteral("only with the true start roll/pitch entered: a still capture "
                                          "cannot tell a horizontal accelerometer bias from tilt"));
  rl->addWidget(apply_gyro_);
  rl->addWidget(apply_accel_);
  apply_ = new QPushButton(QStringLiteral("Apply"), res);
  apply_->setToolTip(QStringLiteral("remove these biases from every sample (the pipeline's calibration); re-runs"));
  save_ = new QPushButton(QStringLiteral("Save..."), res);
  load_ = new QPushButton(QStringLiteral("Load..."), res);
  rl->addWidget(apply_);
  auto* row = new QHBoxLayout;
  row->addWidget(save_);
  row->addWidget(load_);
  rl->addLayout(row);
  top->addWidget(res);
  top->addStretch(1);

  apply_->setEnabled(false);
  save_->setEnabled(false);
  auto rangeEnabled = [this] { from_->setEnabled(mode() == Mode::Range), to_->setEnabled(mode() == Mode::Range); };
  connect(mode_, &QComboBox::currentIndexChanged, this, rangeEnabled);
  rangeEnabled();
  connect(capture_button_, &QPushButton::clicked, this, &CalibratePanel::captureRequested);
  connect(abort_button_, &QPushButton::clicked, this, [this] { abort(QStringLiteral("aborted by the operator")); });
  connect(apply_, &QPushButton::clicked, this, &CalibratePanel::applyRequested);
  connect(save_, &QPushButton::clicked, this, &CalibratePanel::saveRequested);
  connect(load_, &QPushButton::clicked, this, &CalibratePanel::loadRequested);
}

CalibratePanel::Mode CalibratePanel::mode() const { return static_cast<Mode>(mode_->currentData().toInt()); }
void CalibratePanel::setMode(Mode m) { mode_->setCurrentIndex(mode_->findData(static_cast<int>(m))); }
double CalibratePanel::rangeFrom_s() const { return from_->value(); }
double CalibratePanel::rangeTo_s() const { return to_->value(); }
void CalibratePanel::setRange(double from_s, double to_s) {
  from_->setValue(from_s);
  to_->setValue(to_s);
}
std::size_t CalibratePanel::samplesWanted() const { return static_cast<std::size_t>(samples_->value()); }
bool CalibratePanel::applyGyro() const { return apply_gyro_->isChecked(); }
bool CalibratePanel::applyAccel() const { return apply_accel_->isChecked(); }
QString CalibratePanel::message() const { return message_->text(); }

void CalibratePanel::setMessage(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? QStringLiteral("color: #d63c32; font-weight: bold;") : QString());
}

void CalibratePanel::begin(const CaptureSettings& settings) {
  run_ = std::make_unique<CaptureRun>(settings);
  progress_->setValue(0);
  for (QTableWidget* t : {variance_, result_})
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < t->columnCount(); ++c) t->item(r, c)->setText(QString());
  capture_button_->setEnabled(false);
  abort_button_->setEnabled(true);
  setMessage(run_->message(), false);
}

void CalibratePanel::feed(const ImuSample* first, std::size_t count) {
  if (!capturing()) return;
  for (std::size_t i = 0; i < count && !run_->finished(); ++i) run_->feed(first[i]);
  progress_->setValue(static_cast<int>(1000.0 * run_->progress()));
  showVariance();
  if (run_->finished()) {
    finish(run_->state() == CaptureState::Done);
  } else {
    setMessage(run_->message(), false);
  }
}

void CalibratePanel::endOfData() {
  if (!capturing()) return;
  setMessage(QStringLiteral("not enough still samples: %1 of %2 before the data ended")
                 .arg(run_->result().samples)
                 .arg(run_->settings().samples),
             true);
  finish(false);
}

void CalibratePanel::abort(const QString& why) {
  if (!capturing()) return;
  setMessage(QStringLiteral("ABORTED: ") + why, true);
  finish(false);
}

void CalibratePanel::finish(bool done) {
  capture_button_->setEnabled(true);
  abort_button_->setEnabled(false);
  if (done) {
    CaptureFile f;
    f.result = run_->result();
    capture_ = f;
    setMessage(run_->message(), false);
    showResult();
  } else if (run_->state() == CaptureState::Aborted) {
    setMessage(run_->message(), true);
  }
  const bool have = capture_.has_value();
  apply_->setEnabled(have);
  save_->setEnabled(have);
  if (!run_->finished()) run_.reset();  // stopped by the operator or the data: no longer capturing
  Q_EMIT captureFinished(done);
}

void CalibratePanel::showVariance() {
  const auto v = run_->windowVariance();
  const auto t = run_->thresholds();
  for (int i = 0; i < 6; ++i) {
    const double scale = i < 3 ? units::kDegPerRad * units::kDegPerRad : 1.0;  // (deg/s)^2 at the edge
    variance_->item(i, 1)->setText(num(t(i) * scale));
    if (!v) continue;
    variance_->item(i, 0)->setText(num((*v)(i) * scale));
    variance_->item(i, 0)->setForeground((*v)(i) > t(i) ? QColor(214, 60, 50) : QColor(40, 150, 60));
  }
}

void CalibratePanel::showResult() {
  if (!capture_) return;
  const BiasCaptureResult& r = capture_->result;
  Eigen::Matrix<double, 6, 1> bias;
  bias << capture_->biases.gyro_rad_s, capture_->biases.accel_m_s2;
  for (int i = 0; i < 6; ++i) {
    const AxisStats& a = r.si[static_cast<std::size_t>(i)];
    const double s = i < 3 ? units::kDegPerRad : 1.0;       // deg/s or m/s^2
    const double e = i < 3 ? units::kDegPerRad : kMgPerMs2;  // deg/s or mg
    result_->item(i, 0)->setText(QString::number(a.mean * s, 'f', i < 3 ? 4 : 3));  // 1e-4 deg/s, 1 mm/s^2
    result_->item(i, 1)->setText(num(a.min * s, 3));
    result_->item(i, 2)->setText(num(a.max * s, 3));
    result_->item(i, 3)->setText(num(a.std_error * e, 2));
    result_->item(i, 4)->setText(num(bias(i) * e, 3));
    for (int c = 0; c < 5; ++c)
      result_->item(i, c)->setToolTip(i < 3 ? QStringLiteral("deg/s")
                                            : (c >= 3 ? QStringLiteral("mg") : QStringLiteral("m/s^2")));
  }
}

void CalibratePanel::setCapture(const CaptureFile& f) {
  capture_ = f;
  apply_->setEnabled(true);
  save_->setEnabled(true);
  setMessage(QStringLiteral("loaded: %1 samples, %2 .. %3 s%4")
                 .arg(f.result.samples)
                 .arg(f.result.t0_s, 0, 'f', 3)
                 .arg(f.result.t1_s, 0, 'f', 3)
                 .arg(f.source.isEmpty() ? QString() : QStringLiteral(" (") + f.source + QStringLiteral(")")),
             false);
  showResult();
}

void CalibratePanel::setBiases(const CaptureBiases& b) {
  if (!capture_) return;
  capture_->biases = b;
  showResult();
}

}  // namespace sd::ui
