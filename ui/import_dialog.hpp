#pragma once
// Opening a delimited text file the reader cannot map by itself (no time column, unknown names, a
// counter instead of time): a preview of the detected columns, their units, the sample rate and the
// axis gravity lies on with the sensor axes that read it forward-right-down, which the operator
// confirms or corrects before the file is read. Messages are in the window's terms; the result is
// ReaderOptions (core/io/import_preview.hpp builds the preview).

#include <QDialog>
#include <vector>

#include "core/io/import_preview.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QTableWidget;

namespace sd::ui {

class ImportDialog : public QDialog {
  Q_OBJECT
 public:
  // `axes`: the Settings' sensor axes, kept when they already read gravity as down.
  ImportDialog(const QString& path, const ImportPreview& preview, const QString& axes = {}, QWidget* parent = nullptr);

  // What column `c` holds: "ignore", "time", "counter", "gyro x" .. "accel z", "temperature".
  QString role(int column) const;
  void setRole(int column, const QString& role);
  void setSampleRate(double hz);
  void setUnits(const QString& time, const QString& gyro, const QString& accel);
  QLineEdit* axesEdit() const { return axes_; }
  // The reader options that read the file as shown (columns, units, sample rate, sensor axes).
  ReaderOptions options() const;
  // The text the dialog says about the file (for tests: no command-line flags in it).
  QString message() const;
  static QStringList roles();

 private:
  void updateCheck();

  ImportPreview preview_;
  QTableWidget* table_;
  std::vector<QComboBox*> roles_;
  QComboBox *time_unit_, *gyro_unit_, *accel_unit_;
  QDoubleSpinBox* rate_;
  QLineEdit* axes_;
  QLabel *message_, *check_;
};

// The reader's reason in the window's terms: command-line flags replaced by the dialog's fields.
QString inWindowTerms(const std::string& reason);

}  // namespace sd::ui
