#include "ui/import_dialog.hpp"

#include <QComboBox>
#include <QSet>
#include <cmath>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "core/nav/axes_map.hpp"
#include "ui/window_terms.hpp"

namespace sd::ui {

namespace {
QString roleOf(const ImportColumn& c) {
  const char axis = static_cast<char>('x' + c.axis);
  switch (c.quantity) {
    case Quantity::Time: return QStringLiteral("time");
    case Quantity::Counter: return QStringLiteral("counter");
    case Quantity::Gyro: return QStringLiteral("gyro %1").arg(QChar::fromLatin1(axis));
    case Quantity::Accel: return QStringLiteral("accel %1").arg(QChar::fromLatin1(axis));
    case Quantity::Temperature: return QStringLiteral("temperature");
    default: return QStringLiteral("ignore");
  }
}

ImportColumn fromRole(const QString& role) {
  ImportColumn c;
  const QStringList parts = role.split(QLatin1Char(' '));
  const QString& kind = parts.front();
  if (parts.size() == 2) c.axis = parts[1].at(0).toLatin1() - 'x';
  if (kind == QStringLiteral("time")) c.quantity = Quantity::Time;
  else if (kind == QStringLiteral("counter")) c.quantity = Quantity::Counter;
  else if (kind == QStringLiteral("gyro")) c.quantity = Quantity::Gyro;
  else if (kind == QStringLiteral("accel")) c.quantity = Quantity::Accel;
  else if (kind == QStringLiteral("temperature")) c.quantity = Quantity::Temperature;
  return c;
}

QComboBox* unitBox(const QStringList& units, const std::string& current) {
  auto* b = new QComboBox;
  b->addItems(units);
  const int i = b->findText(QString::fromStdString(current));
  if (i >= 0) b->setCurrentIndex(i);
  return b;
}

// The first unit the preview shows for a quantity, else its SI unit.
std::string unitFor(const ImportPreview& p, Quantity q, const char* si) {
  for (const auto& c : p.columns)
    if (c.quantity == q && !c.unit.empty()) return c.unit;
  return si;
}
}  // namespace

QString inWindowTerms(const std::string& reason) {
  QString r = QString::fromStdString(reason);
  r.replace(QStringLiteral("give the sample rate (--sample-rate HZ) or name the columns with --columns"),
            QStringLiteral("set the sample rate or say which column holds the time"));
  r.replace(QStringLiteral("give the sample rate (--sample-rate HZ)"), QStringLiteral("set the sample rate"));
  r.replace(QStringLiteral("name the columns with --columns"), QStringLiteral("say what each column holds"));
  r.replace(QStringLiteral("; use --format gyroview (8 header lines, 9-10 columns), increments (7 columns), or csv with --columns"),
            QString());
  return r;
}

QStringList ImportDialog::roles() {
  return {QStringLiteral("ignore"),  QStringLiteral("time"),    QStringLiteral("counter"), QStringLiteral("gyro x"),
          QStringLiteral("gyro y"),  QStringLiteral("gyro z"),  QStringLiteral("accel x"), QStringLiteral("accel y"),
          QStringLiteral("accel z"), QStringLiteral("temperature")};
}

ImportDialog::ImportDialog(const QString& path, const ImportPreview& preview, const QString& axes, QWidget* parent)
    : QDialog(parent), preview_(preview) {
  setWindowTitle(QStringLiteral("Import %1").arg(QFileInfo(path).fileName()));
  setObjectName(QStringLiteral("ImportDialog"));
  auto* layout = new QVBoxLayout(this);
  QString text = QStringLiteral("This file's columns could not all be recognised. Check what each column holds, "
                                "its units and the sample rate, then read the file.");
  if (!preview.problem.empty()) text += QStringLiteral("\n\nReason: ") + inWindowTerms(preview.problem);
  message_ = new QLabel(text);
  message_->setWordWrap(true);
  layout->addWidget(message_);

  const int width = static_cast<int>(preview.columns.size());
  table_ = new QTableWidget(static_cast<int>(preview.rows.size()) + 1, width);
  QStringList names;
  for (const auto& c : preview.columns) names << QString::fromStdString(c.name);
  table_->setHorizontalHeaderLabels(names);
  table_->setVerticalHeaderItem(0, new QTableWidgetItem(QStringLiteral("holds")));
  for (int c = 0; c < width; ++c) {
    auto* box = new QComboBox;
    box->addItems(roles());
    box->setCurrentText(roleOf(preview.columns[static_cast<std::size_t>(c)]));
    connect(box, &QComboBox::currentTextChanged, this, &ImportDialog::updateCheck);
    table_->setCellWidget(0, c, box);
    roles_.push_back(box);
  }
  for (std::size_t r = 0; r < preview.rows.size(); ++r) {
    table_->setVerticalHeaderItem(static_cast<int>(r) + 1,
                                  new QTableWidgetItem(QString::number(preview.first_data_line + r)));
    for (std::size_t c = 0; c < preview.rows[r].size() && static_cast<int>(c) < width; ++c)
      table_->setItem(static_cast<int>(r) + 1, static_cast<int>(c),
                      new QTableWidgetItem(QString::fromStdString(preview.rows[r][c])));
  }
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  layout->addWidget(table_);

  auto* form = new QFormLayout;
  time_unit_ = unitBox({QStringLiteral("s"), QStringLiteral("ms"), QStringLiteral("us"), QStringLiteral("ns")},
                       unitFor(preview, Quantity::Time, "s"));
  gyro_unit_ = unitBox({QStringLiteral("rad/s"), QStringLiteral("deg/s"), QStringLiteral("deg/h")},
                       unitFor(preview, Quantity::Gyro, "rad/s"));
  accel_unit_ = unitBox({QStringLiteral("m/s^2"), QStringLiteral("g"), QStringLiteral("mg")},
                        unitFor(preview, Quantity::Accel, "m/s^2"));
  rate_ = new QDoubleSpinBox;
  rate_->setRange(0.0, 100000.0);
  rate_->setDecimals(3);
  rate_->setSuffix(QStringLiteral(" Hz"));
  rate_->setSpecialValueText(QStringLiteral("from the time column"));
  rate_->setValue(preview.stamp_rate_hz);
  rate_->setToolTip(QStringLiteral("The nominal sample rate. Needed when there is no time column; with a "
                                   "counter, time = counter / rate."));
  connect(rate_, &QDoubleSpinBox::valueChanged, this, &ImportDialog::updateCheck);
  form->addRow(QStringLiteral("Time unit"), time_unit_);
  form->addRow(QStringLiteral("Rate unit"), gyro_unit_);
  form->addRow(QStringLiteral("Acceleration unit"), accel_unit_);
  form->addRow(QStringLiteral("Sample rate"), rate_);
  const QString gravity =
      preview.gravity_axis.empty()
          ? QStringLiteral("not known (no full set of acceleration columns)")
          : QStringLiteral("gravity along %1 of the sensor at the start%2")
                .arg(QString::fromStdString(preview.gravity_axis))
                .arg(preview.gravity_axis == "+z" ? QStringLiteral(" (a z-up sensor: the body frame is z down)")
                                                  : QString());
  form->addRow(QStringLiteral("Gravity"), new QLabel(gravity));
  // The body frame is forward-right-down: the axes that read the start's gravity as down, unless the
  // Settings' axes already do (they may also fix the heading axis the suggestion cannot know).
  axes_ = new QLineEdit(axes);
  axes_->setPlaceholderText(QStringLiteral("x,y,z: the sensor's axes are the body's"));
  axes_->setToolTip(QStringLiteral("body forward, right, down as sensor axes with signs"));
  if (preview.gravity_axis.size() == 2) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    f(preview.gravity_axis[1] - 'x') = preview.gravity_axis[0] == '+' ? 1.0 : -1.0;
    std::string error;
    const auto current = parseAxesSpec(axes.isEmpty() ? std::string("x,y,z") : axes.toStdString(), error);
    if (!current || !((*current * f).z() < 0.0)) axes_->setText(QString::fromStdString(axesSpecString(axesForGravity(f))));
  }
  connect(axes_, &QLineEdit::textChanged, this, &ImportDialog::updateCheck);
  form->addRow(QStringLiteral("Sensor axes"), axes_);
  layout->addLayout(form);
  check_ = new QLabel;
  check_->setWordWrap(true);
  layout->addWidget(check_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  buttons->button(QDialogButtonBox::Ok)->setText(QStringLiteral("Read the file"));
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
  updateCheck();
}

QString ImportDialog::role(int column) const { return roles_.at(static_cast<std::size_t>(column))->currentText(); }
void ImportDialog::setRole(int column, const QString& r) { roles_.at(static_cast<std::size_t>(column))->setCurrentText(r); }
void ImportDialog::setSampleRate(double hz) { rate_->setValue(hz); }
void ImportDialog::setUnits(const QString& time, const QString& gyro, const QString& accel) {
  time_unit_->setCurrentText(time);
  gyro_unit_->setCurrentText(gyro);
  accel_unit_->setCurrentText(accel);
}
QString ImportDialog::message() const { return message_->text() + QLatin1Char('\n') + check_->text(); }

ReaderOptions ImportDialog::options() const {
  std::vector<ImportColumn> cols;
  for (auto* box : roles_) cols.push_back(fromRole(box->currentText()));
  ReaderOptions o;
  o.format = "csv";
  o.columns = columnsSpec(cols, time_unit_->currentText().toStdString(), gyro_unit_->currentText().toStdString(),
                          accel_unit_->currentText().toStdString());
  o.sample_rate_hz = rate_->value();
  // A rate that only repeats the stamps' own changes nothing; given for a file with a time column it
  // still decides whether coarse stamps give way to the index (csv_reader.hpp).
  bool has_time = false;
  for (const auto& c : cols) has_time |= c.quantity == Quantity::Time;
  if (has_time && std::abs(o.sample_rate_hz - preview_.stamp_rate_hz) < 1e-9) o.sample_rate_hz = 0.0;
  // Always said, "x,y,z" for none: the dialog's choice replaces the Settings' axes.
  o.axes = axes_->text().trimmed().isEmpty() ? std::string("x,y,z") : axes_->text().trimmed().toStdString();
  return o;
}

void ImportDialog::updateCheck() {
  // Says what is still missing, in the dialog's own terms.
  int gyro = 0, accel = 0, time = 0, counter = 0;
  QSet<QString> seen;
  QStringList twice;
  for (auto* box : roles_) {
    const QString r = box->currentText();
    if (r != QStringLiteral("ignore") && seen.contains(r) && !twice.contains(r)) twice << r;
    seen.insert(r);
    gyro += r.startsWith(QStringLiteral("gyro")) ? 1 : 0;
    accel += r.startsWith(QStringLiteral("accel")) ? 1 : 0;
    time += r == QStringLiteral("time") ? 1 : 0;
    counter += r == QStringLiteral("counter") ? 1 : 0;
  }
  QStringList missing;
  if (!twice.isEmpty()) missing << QStringLiteral("each role on one column only (%1 twice)").arg(twice.join(QStringLiteral(", ")));
  if (gyro != 3) missing << QStringLiteral("three rate columns (gyro x, y, z)");
  if (accel != 3) missing << QStringLiteral("three acceleration columns (accel x, y, z)");
  if (time == 0 && !(rate_->value() > 0.0))
    missing << (counter > 0 ? QStringLiteral("a sample rate (a counter is not a time)")
                            : QStringLiteral("a time column or a sample rate"));
  std::string axes_error;
  const std::string spec = axes_->text().trimmed().toStdString();
  if (!spec.empty() && !parseAxesSpec(spec, axes_error))
    missing << QStringLiteral("sensor axes that are a rotation (%1)").arg(ui::inWindowTerms(QString::fromStdString(axes_error)));
  if (auto* ok = findChild<QDialogButtonBox*>()) ok->button(QDialogButtonBox::Ok)->setEnabled(missing.isEmpty());
  check_->setText(missing.isEmpty() ? QStringLiteral("Ready to read.")
                                    : QStringLiteral("Still needed: ") + missing.join(QStringLiteral("; ")) + QLatin1Char('.'));
}

}  // namespace sd::ui
