#pragma once
// File > Export...: what to export (the whole run or the visible time range), as what (every output
// `strapdown export` writes: CSV with a JSON metadata file, CSV only, a PDF report when a PDF exporter
// is registered, the report's plots as PNG or SVG files into a folder, the track as KML or GPX) and where.

#include <QDialog>

class QComboBox;
class QLineEdit;
class QRadioButton;

namespace sd::ui {

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  enum class Format { CsvJson, Csv, Pdf, Png, Svg, Kml, Gpx };
  // PNG and SVG write one file per plot into a folder; the others one file.
  static bool writesFolder(Format f) { return f == Format::Png || f == Format::Svg; }
  // ".csv", ".pdf", ".kml", ".gpx"; "" for the folder formats.
  static QString suffixFor(Format f);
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
