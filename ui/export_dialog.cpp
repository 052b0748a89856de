#include "ui/export_dialog.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QStandardItemModel>
#include <QVBoxLayout>

namespace sd::ui {

ExportDialog::ExportDialog(double visible_from_s, double visible_to_s, double run_from_s, double run_to_s,
                           bool pdf_available, const QString& suggested_path, QWidget* parent)
    : QDialog(parent) {
  setWindowTitle(QStringLiteral("Export"));
  auto* form = new QFormLayout(this);
  whole_ = new QRadioButton(QStringLiteral("whole run, %1 .. %2 s").arg(run_from_s, 0, 'f', 3).arg(run_to_s, 0, 'f', 3), this);
  visible_ = new QRadioButton(
      QStringLiteral("visible range, %1 .. %2 s").arg(visible_from_s, 0, 'f', 3).arg(visible_to_s, 0, 'f', 3), this);
  whole_->setChecked(true);
  auto* range = new QVBoxLayout;
  range->addWidget(whole_);
  range->addWidget(visible_);
  form->addRow(QStringLiteral("rows"), range);
  format_ = new QComboBox(this);
  format_->addItem(QStringLiteral("CSV + JSON metadata"), static_cast<int>(Format::CsvJson));
  format_->addItem(QStringLiteral("CSV only"), static_cast<int>(Format::Csv));
  format_->addItem(QStringLiteral("PDF report"), static_cast<int>(Format::Pdf));
  format_->addItem(QStringLiteral("PNG plots (a folder)"), static_cast<int>(Format::Png));
  format_->addItem(QStringLiteral("SVG plots (a folder)"), static_cast<int>(Format::Svg));
  format_->addItem(QStringLiteral("KML track (Google Earth)"), static_cast<int>(Format::Kml));
  format_->addItem(QStringLiteral("GPX track"), static_cast<int>(Format::Gpx));
  if (!pdf_available) {
    // Listed but disabled until the report writer is registered (MainWindow::setPdfExporter).
    // The plots are the report's too.
    for (int i = 2; i <= 4; ++i) {
      if (auto* m = qobject_cast<QStandardItemModel*>(format_->model())) m->item(i)->setEnabled(false);
      format_->setItemData(i, QStringLiteral("not available in this build"), Qt::ToolTipRole);
    }
  }
  form->addRow(QStringLiteral("format"), format_);
  path_ = new QLineEdit(suggested_path, this);
  path_->setMinimumWidth(360);
  auto* browse = new QPushButton(QStringLiteral("Browse..."), this);
  auto* row = new QHBoxLayout;
  row->addWidget(path_, 1);
  row->addWidget(browse);
  form->addRow(QStringLiteral("file"), row);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText(QStringLiteral("Export"));
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(browse, &QPushButton::clicked, this, [this] {
    const Format f = format();
    const QString suffix = suffixFor(f);
    const QString p = writesFolder(f) ? QFileDialog::getExistingDirectory(this, QStringLiteral("Export plots into"), path_->text())
                                      : QFileDialog::getSaveFileName(this, QStringLiteral("Export to"), path_->text(),
                                                                     suffix.mid(1).toUpper() + QStringLiteral(" (*") + suffix + QLatin1Char(')'));
    if (!p.isEmpty()) path_->setText(p);
  });
  connect(format_, &QComboBox::currentIndexChanged, this, [this] {
    if (path_->text().isEmpty()) return;
    const QFileInfo fi(path_->text());
    const QString base = fi.suffix().isEmpty() ? fi.fileName() : fi.completeBaseName();
    const Format f = format();
    // A folder for the plots: the file's name without its suffix plus "_plots".
    const QString name = writesFolder(f) ? (base.endsWith(QStringLiteral("_plots")) ? base : base + QStringLiteral("_plots"))
                                         : (base.endsWith(QStringLiteral("_plots")) ? base.chopped(6) : base) + suffixFor(f);
    path_->setText(fi.path() + QLatin1Char('/') + name);
  });
}

bool ExportDialog::visibleRangeOnly() const { return visible_->isChecked(); }
void ExportDialog::setVisibleRangeOnly(bool visible) { (visible ? visible_ : whole_)->setChecked(true); }
ExportDialog::Format ExportDialog::format() const { return static_cast<Format>(format_->currentData().toInt()); }
void ExportDialog::setFormat(Format f) { format_->setCurrentIndex(format_->findData(static_cast<int>(f))); }
QString ExportDialog::path() const { return path_->text(); }
void ExportDialog::setPath(const QString& path) { path_->setText(path); }

QString ExportDialog::suffixFor(Format f) {
  switch (f) {
    case Format::CsvJson:
    case Format::Csv: return QStringLiteral(".csv");
    case Format::Pdf: return QStringLiteral(".pdf");
    case Format::Kml: return QStringLiteral(".kml");
    case Format::Gpx: return QStringLiteral(".gpx");
    case Format::Png:
    case Format::Svg: return {};
  }
  return {};
}

QString ExportDialog::jsonPathFor(const QString& csv_path) {
  const QFileInfo fi(csv_path);
  return fi.path() + QLatin1Char('/') + fi.completeBaseName() + QStringLiteral(".json");
}

}  // namespace sd::ui
