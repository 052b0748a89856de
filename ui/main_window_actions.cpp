// MainWindow, menus and actions: the keys (listed once in ui/shortcuts.hpp for the Help dialog),
// annotations, freeze view, File > Export (the run or the visible range through core/io's export
// writer, on a worker thread) and the help dialog.
#include <QAction>
#include <QApplication>
#include <QCoreApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QMenuBar>
#include <QStatusBar>
#include <QTableView>
#include <QThread>
#include <QVBoxLayout>

#include "core/io/run_format.hpp"
#include "ui/annotation_model.hpp"
#include "ui/export_dialog.hpp"
#include "ui/main_window.hpp"
#include "ui/plot/time_axis.hpp"
#include "ui/session_model.hpp"
#include "ui/settings_panel.hpp"
#include "ui/shortcuts.hpp"

namespace sd::ui {

void MainWindow::buildMenus() {
  auto* file = menuBar()->addMenu(QStringLiteral("&File"));
  file->addAction(QStringLiteral("&Open recording..."), QKeySequence::Open, this, &MainWindow::chooseFile);
  file->addAction(QStringLiteral("Open run &folder..."), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O), this,
                  &MainWindow::chooseRunFolder);
  file->addAction(QStringLiteral("E&xport run..."), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_E), this, [this] {
    ExportDialog* d = makeExportDialog();
    if (d->exec() == QDialog::Accepted) exportFromDialog(*d);
    d->deleteLater();
  });
  file->addAction(QStringLiteral("&Export annotations (JSON)..."), QKeySequence(Qt::CTRL | Qt::Key_E), this,
                  &MainWindow::chooseExport);
  file->addSeparator();
  file->addAction(QStringLiteral("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  auto* view = menuBar()->addMenu(QStringLiteral("&View"));
  view->addAction(QStringLiteral("Show &all"), QKeySequence(Qt::Key_Home), axis_, &TimeAxis::showAll);
  view->addAction(QStringLiteral("Zoom &in"), QKeySequence(Qt::Key_Plus), this,
                  [this] { axis_->zoom(0.5, 0.5 * (axis_->start() + axis_->end())); });
  view->addAction(QStringLiteral("Zoom &out"), QKeySequence(Qt::Key_Minus), this,
                  [this] { axis_->zoom(2.0, 0.5 * (axis_->start() + axis_->end())); });
  view->addAction(QStringLiteral("Hide &crosshair"), QKeySequence(Qt::Key_Escape), this, &MainWindow::clearCursor);
  freeze_action_ = view->addAction(QStringLiteral("&Freeze view"));
  freeze_action_->setCheckable(true);
  freeze_action_->setShortcut(QKeySequence(Qt::Key_F));
  freeze_action_->setToolTip(QStringLiteral("stop the plots where they are; data keeps arriving and being recorded"));
  connect(freeze_action_, &QAction::toggled, this, &MainWindow::setFrozen);
  auto* dark = view->addAction(QStringLiteral("&Dark theme"));
  dark->setCheckable(true);
  dark->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_T));
  connect(dark, &QAction::toggled, this, &MainWindow::setDark);
  connect(this, &MainWindow::runFinished, dark, [this, dark] { dark->setChecked(dark_); });

  auto* note = menuBar()->addMenu(QStringLiteral("&Annotate"));
  note->addAction(QStringLiteral("Add &marker"), QKeySequence(Qt::Key_M), this, &MainWindow::addMarker);
  note->addAction(QStringLiteral("Start/end &range"), QKeySequence(Qt::Key_R), this, &MainWindow::toggleRange);
  note->addAction(QStringLiteral("&Delete selected"), QKeySequence::Delete, this, [this] {
    const auto rows = annotation_view_->selectionModel()->selectedRows();
    for (auto it = rows.rbegin(); it != rows.rend(); ++it) annotations_->remove(it->row());
  });

  auto* calib = menuBar()->addMenu(QStringLiteral("&Calibrate"));
  calib->addAction(QStringLiteral("&Capture bias window"), QKeySequence(Qt::CTRL | Qt::Key_K), this, [this] {
    showCalibrateDock();
    startCapture();
  });
  calib->addAction(QStringLiteral("&Level from accelerometers"), QKeySequence(Qt::CTRL | Qt::Key_L), this,
                   [this] { alignFromStill(false); });
  calib->addAction(QStringLiteral("&Gyrocompass"), this, [this] { alignFromStill(true); });

  auto* help = menuBar()->addMenu(QStringLiteral("&Help"));
  help->addAction(QStringLiteral("&Keyboard shortcuts"), QKeySequence::HelpContents, this, &MainWindow::showShortcuts);
  help->addAction(QStringLiteral("&About Strapdown Studio"), this, &MainWindow::showAbout);
}

double MainWindow::markTime() const { return cursor_set_ ? cursor_t_ : session_->endTime(); }

void MainWindow::addMarker() {
  const double t = markTime();
  const int row = annotations_->add({t, t, QStringLiteral("marker %1").arg(annotations_->rowCount() + 1),
                                     QStringLiteral("note")});
  annotation_view_->selectRow(row);
  statusBar()->showMessage(QStringLiteral("marker at %1 s").arg(t, 0, 'f', 3), 3000);
}

void MainWindow::toggleRange() {
  const double t = markTime();
  if (!range_start_) {
    range_start_ = t;
    statusBar()->showMessage(QStringLiteral("range started at %1 s: press R again to end it").arg(t, 0, 'f', 3));
    return;
  }
  const double a = std::min(*range_start_, t), b = std::max(*range_start_, t);
  range_start_.reset();
  const int row = annotations_->add({a, b, QStringLiteral("range %1").arg(annotations_->rowCount() + 1),
                                     QStringLiteral("note")});
  annotation_view_->selectRow(row);
  statusBar()->showMessage(QStringLiteral("range %1 .. %2 s").arg(a, 0, 'f', 3).arg(b, 0, 'f', 3), 3000);
}

bool MainWindow::exportAnnotations(const QString& path, QString& error) const {
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    error = path + QStringLiteral(": ") + f.errorString();
    return false;
  }
  QJsonDocument doc = annotations_->toJson();
  QJsonObject root = doc.object();
  root[QStringLiteral("source")] = path_;
  f.write(QJsonDocument(root).toJson());
  if (!f.flush()) {
    error = path + QStringLiteral(": ") + f.errorString();
    return false;
  }
  annotation_edits_saved_ = annotation_edits_;
  return true;
}

void MainWindow::chooseFile() {
  const QString p = QFileDialog::getOpenFileName(
      this, QStringLiteral("Open recording"), QFileInfo(path_).path(),
      QStringLiteral("IMU files and runs (*.txt *.csv *.bin *.log *.dmu run.json);;All files (*)"));
  if (!p.isEmpty()) openFile(openTarget(p));
}

QString MainWindow::openTarget(const QString& picked) {
  // A file inside a run folder (run.json, samples.csv, ...) opens the run: its session comes with it.
  const QString dir = QFileInfo(picked).absolutePath();
  if (QFileInfo(picked).isFile() && isRunFolder(dir.toStdString())) return dir;
  return picked;
}

void MainWindow::chooseRunFolder() {
  const QString dir = QFileDialog::getExistingDirectory(this, QStringLiteral("Open run folder"),
                                                        last_run_dir_.isEmpty() ? runs_root_ : last_run_dir_);
  if (dir.isEmpty()) return;
  if (!isRunFolder(dir.toStdString())) {
    reportError(QStringLiteral("%1 is not a run folder (it has no run.json)").arg(dir));
    return;
  }
  openFile(dir);
}

void MainWindow::showAbout() {
  auto* d = new QDialog(this);
  d->setObjectName(QStringLiteral("AboutDialog"));
  d->setWindowTitle(QStringLiteral("About Strapdown Studio"));
  d->setAttribute(Qt::WA_DeleteOnClose);
  auto* l = new QVBoxLayout(d);
  auto* text = new QLabel(aboutText(), d);
  text->setObjectName(QStringLiteral("AboutText"));
  text->setTextFormat(Qt::RichText);
  text->setOpenExternalLinks(true);
  text->setWordWrap(true);
  l->addWidget(text);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, d);
  connect(buttons, &QDialogButtonBox::rejected, d, &QDialog::close);
  l->addWidget(buttons);
  d->show();
}

QString MainWindow::aboutText() {
  // The documentation: installed beside the binaries (share/doc/strapdown), else the source tree's docs/.
  QString docs = QCoreApplication::applicationDirPath() + QStringLiteral("/../share/doc/strapdown");
  if (!QFileInfo::exists(docs)) docs = QStringLiteral(STRAPDOWN_DOCS_DIR);
  return QStringLiteral("<h3>Strapdown Studio %1</h3>"
                        "<p>Strapdown inertial navigation for recorded and live IMU data: processing, "
                        "ZUPT/NHC aiding, calibration, live recording and reports.</p>"
                        "<p>Licence: %2. Qt %3 (LGPL v3).</p>"
                        "<p>Documentation: <a href=\"file://%4\">%4</a> (gui.md for this window, run-format.md "
                        "for run folders) and <code>strapdown --help</code>.</p>")
      .arg(QStringLiteral(STRAPDOWN_VERSION), QStringLiteral(STRAPDOWN_LICENSE), QString::fromLatin1(qVersion()),
           QFileInfo(docs).absoluteFilePath().toHtmlEscaped());
}

void MainWindow::chooseExport() {
  const QString p = QFileDialog::getSaveFileName(this, QStringLiteral("Export annotations"), QString(),
                                                 QStringLiteral("JSON (*.json)"));
  if (p.isEmpty()) return;
  QString error;
  if (!exportAnnotations(p, error)) reportError(QStringLiteral("export failed: ") + error);
}

void MainWindow::showShortcuts() {
  QString html = QStringLiteral("<table cellspacing=6>");
  for (const ShortcutHelp& s : shortcutHelp())
    html += QStringLiteral("<tr><td><b>%1</b></td><td>%2</td></tr>").arg(s.keys.toHtmlEscaped(), s.action.toHtmlEscaped());
  html += QStringLiteral("</table>");
  auto* d = new QDialog(this);
  d->setObjectName(QStringLiteral("ShortcutsDialog"));
  d->setWindowTitle(QStringLiteral("Keyboard shortcuts"));
  d->setAttribute(Qt::WA_DeleteOnClose);
  auto* l = new QVBoxLayout(d);
  auto* text = new QLabel(html, d);
  text->setObjectName(QStringLiteral("ShortcutsText"));
  l->addWidget(text);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, d);
  connect(buttons, &QDialogButtonBox::rejected, d, &QDialog::close);
  l->addWidget(buttons);
  d->show();  // not modal: it can stay open beside the plots
}

ExportDialog* MainWindow::makeExportDialog() {
  QString suggested;
  if (!last_run_dir_.isEmpty() && live_samples_shown_)
    suggested = last_run_dir_ + QStringLiteral("/export.csv");
  else if (!path_.isEmpty())
    suggested = QFileInfo(path_).path() + QLatin1Char('/') + QFileInfo(path_).completeBaseName() + QStringLiteral("_export.csv");
  return new ExportDialog(axis_->start(), axis_->end(), session_->startTime(), session_->endTime(),
                          static_cast<bool>(pdf_exporter_), suggested, this);
}

RunExportRequest MainWindow::exportRequest(bool visible_only, const QString& csv_path, bool with_json) const {
  RunExportRequest r;
  r.csv_path = csv_path;
  if (with_json) r.json_path = ExportDialog::jsonPathFor(csv_path);
  if (visible_only) {
    r.from_s = axis_->start();
    r.to_s = axis_->end();
  }
  if (last_options_) r.options = *last_options_;
  else if (const auto o = panel_->options()) r.options = *o;
  r.samples = sessionSamples();
  r.annotations = annotations_->items();
  r.source = live_samples_shown_ ? live_source_ : path_;
  r.axes = samples_axes_;
  if (live_samples_shown_) r.run_dir = last_run_dir_;
  else if (isRunFolder(path_.toStdString())) r.run_dir = path_;
  return r;
}

void MainWindow::exportFromDialog(const ExportDialog& d) {
  if (d.path().isEmpty()) {
    reportError(QStringLiteral("export: no file name given"));
    return;
  }
  const ExportDialog::Format format = d.format();
  RunExportRequest r = exportRequest(d.visibleRangeOnly(), d.path(), format == ExportDialog::Format::CsvJson);
  if (format == ExportDialog::Format::CsvJson || format == ExportDialog::Format::Csv) {
    exportRunAsync(r);
    return;
  }
  const bool report = format == ExportDialog::Format::Pdf || ExportDialog::writesFolder(format);
  if (report && !pdf_exporter_) {
    reportError(QStringLiteral("export: reports and plots are not available in this build"));
    return;
  }
  // Processing the whole session and drawing takes seconds: off the GUI thread (QPainter on a
  // QPdfWriter, QImage and QSvgGenerator is allowed there).
  std::function<bool(QString&)> job;
  const QString path = d.path();
  switch (format) {
    case ExportDialog::Format::Pdf:
      job = [exporter = pdf_exporter_, p = PdfExportRequest{r, path}](QString& e) { return exporter(p, e); };
      break;
    case ExportDialog::Format::Png:
    case ExportDialog::Format::Svg:
      job = [p = PdfExportRequest{r, path}, svg = format == ExportDialog::Format::Svg, path](QString& e) {
        return exportPlotImages(p, path, svg, e);
      };
      break;
    default:
      job = [r, path, kml = format == ExportDialog::Format::Kml](QString& e) { return exportTrack(r, path, kml, e); };
      break;
  }
  statusBar()->showMessage(QStringLiteral("exporting to %1 ...").arg(path));
  auto error = std::make_shared<QString>();
  auto ok = std::make_shared<bool>(false);
  QThread* t = QThread::create([job, error, ok] { *ok = job(*error); });
  connect(t, &QThread::finished, this, [this, t, error, ok, path] {
    t->deleteLater();
    if (!*ok) reportError(QStringLiteral("export failed: ") + *error);
    else statusBar()->showMessage(QStringLiteral("exported ") + path, 5000);
    Q_EMIT runExported(*ok, *ok ? path : *error);
  });
  t->start();
}

void MainWindow::exportRunAsync(const RunExportRequest& request) {
  statusBar()->showMessage(QStringLiteral("exporting to %1 ...").arg(request.csv_path));
  auto result = std::make_shared<RunExportResult>();
  QThread* t = QThread::create([request, result] { *result = exportRun(request); });
  connect(t, &QThread::finished, this, [this, t, result, path = request.csv_path] {
    t->deleteLater();
    if (result->ok) {
      const QString msg = QStringLiteral("exported %1 rows of %2 samples to %3").arg(result->rows).arg(result->samples).arg(path);
      statusBar()->showMessage(msg, 8000);
      Q_EMIT runExported(true, msg);
    } else {
      reportError(QStringLiteral("export failed: ") + result->error);
      Q_EMIT runExported(false, result->error);
    }
  });
  t->start();
}

}  // namespace sd::ui
