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
  if (!pdf_available) {
    // Listed but disabled until the report writer is registered (MainWindow::setPdfExporter).
    if (auto* m = qobject_cast<QStandardItemModel*>(format_->model())) m->item(2)->setEnabled(false);
    format_->setItemData(2, QStringLiteral("not available in this build"), Qt::ToolTipRole);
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
    const bool pdf = format() == Format::Pdf;
    const QString p = QFileDialog::getSaveFileName(this, QStringLiteral("Export to"), path_->text(),
                                                   pdf ? QStringLiteral("PDF (*.pdf)") : QStringLiteral("CSV (*.csv)"));
    if (!p.isEmpty()) path_->setText(p);
  });
  connect(format_, &QComboBox::currentIndexChanged, this, [this] {
    const QFileInfo fi(path_->text());
    const QString suffix = format() == Format::Pdf ? QStringLiteral(".pdf") : QStringLiteral(".csv");
    if (!path_->text().isEmpty()) path_->setText(fi.path() + QLatin1Char('/') + fi.completeBaseName() + suffix);
  });
}

bool ExportDialog::visibleRangeOnly() const { return visible_->isChecked(); }
void ExportDialog::setVisibleRangeOnly(bool visible) { (visible ? visible_ : whole_)->setChecked(true); }
ExportDialog::Format ExportDialog::format() const { return static_cast<Format>(format_->currentData().toInt()); }
void ExportDialog::setFormat(Format f) { format_->setCurrentIndex(format_->findData(static_cast<int>(f))); }
QString ExportDialog::path() const { return path_->text(); }
void ExportDialog::setPath(const QString& path) { path_->setText(path); }

QString ExportDialog::jsonPathFor(const QString& csv_path) {
  const QFileInfo fi(csv_path);
  return fi.path() + QLatin1Char('/') + fi.completeBaseName() + QStringLiteral(".json");
}

}  // namespace sd::ui
