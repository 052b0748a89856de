#pragma once
// File > Export...: what to export (the whole run or the visible time range), as what (CSV with a
// JSON metadata file, CSV only, or a PDF report when a PDF exporter is registered) and where.

#include <QDialog>

class QComboBox;
class QLineEdit;
class QRadioButton;

namespace sd::ui {

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  enum class Format { CsvJson, Csv, Pdf };
  // visible: the time axis' range; run: the data's span [s].
  ExportDialog(double visible_from_s, double visible_to_s, double run_from_s, double run_to_s, bool pdf_available,
               const QString& suggested_path, QWidget* parent = nullptr);

  bool visibleRangeOnly() const;
  void setVisibleRangeOnly(bool visible);
  Format format() const;
  void setFormat(Format f);
  QString path() const;
  void setPath(const QString& path);
  // The JSON next to the CSV: same name, ".json".
  static QString jsonPathFor(const QString& csv_path);

 private:
  QRadioButton *whole_, *visible_;
  QComboBox* format_;
  QLineEdit* path_;
};

}  // namespace sd::ui
