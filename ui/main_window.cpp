#include "ui/main_window.hpp"

#include <QAction>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFile>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QProcess>
#include <QScrollArea>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QStyle>
#include <QTableView>
#include <QTimer>
#include <cmath>
#include <limits>

#include "core/calib/stationary_detector.hpp"
#include "core/io/run_format.hpp"
#include "core/live/live_controller.hpp"
#include "ui/annotation_model.hpp"
#include "ui/attitude_indicator.hpp"
#include "ui/calibrate_panel.hpp"
#include "ui/import_dialog.hpp"
#include "ui/elided_label.hpp"
#include "ui/header_start.hpp"
#include "ui/window_terms.hpp"
#include "ui/plot/time_axis.hpp"
#include "ui/plot/time_plot.hpp"
#include "ui/plot/track_view.hpp"
#include "ui/reprocess_worker.hpp"
#include "ui/run_recovery.hpp"
#include "ui/session_journal.hpp"
#include "ui/session_model.hpp"
#include "ui/settings_panel.hpp"
#include "ui/source_panel.hpp"
#include "ui/theme.hpp"

namespace sd::ui {

namespace {
constexpr int kDebounce_ms = 150;
constexpr int kFrame_ms = 33;  // <= 30 redraws per second
}  // namespace

MainWindow::MainWindow(bool persist, QWidget* parent)
    : QMainWindow(parent), persist_(persist), limit_s_(std::numeric_limits<double>::infinity()) {
  setWindowTitle(QStringLiteral("Strapdown Studio"));
  setObjectName(QStringLiteral("MainWindow"));
  axis_ = new TimeAxis(this);
  session_ = new SessionModel(this);
  reprocessor_ = new Reprocessor(session_, this);
  annotations_ = new AnnotationModel(this);
  panel_ = new SettingsPanel;
  live_ = new live::LiveController(this);
  runs_root_ = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/runs");
  pdf_exporter_ = exportPdf;
  journal_writer_ = new SessionJournalWriter(panel_, annotations_, this);
  journal_writer_->setDeviceTimeSource([this] {
    return source_mode_ != Source::Offline && last_health_.samples > 0 ? last_health_.device_time_s : std::nan("");
  });
  connect(journal_writer_, &SessionJournalWriter::failed, this, &MainWindow::reportError);

  buildPlots();
  buildDocks();
  buildMenus();
  status_ = new ElidedLabel(QStringLiteral("No file open (File > Open, Ctrl+O)"), this);
  status_->setObjectName(QStringLiteral("StatusText"));
  statusBar()->addWidget(status_, 1);
  frozen_chip_ = new QLabel(QStringLiteral("VIEW FROZEN (F)"), this);
  frozen_chip_->setObjectName(QStringLiteral("FrozenChip"));
  frozen_chip_->setStyleSheet(QStringLiteral("font-weight: bold; padding: 1px 8px; color: white; background: #7a4fc0;"));
  frozen_chip_->hide();
  statusBar()->addPermanentWidget(frozen_chip_);
  statusBar()->addPermanentWidget(state_chip_);

  debounce_ = new QTimer(this);
  debounce_->setSingleShot(true);
  debounce_->setInterval(kDebounce_ms);
  connect(debounce_, &QTimer::timeout, this, &MainWindow::rerun);
  connect(panel_, &SettingsPanel::changed, debounce_, qOverload<>(&QTimer::start));
  frame_ = new QTimer(this);
  frame_->setInterval(kFrame_ms);
  connect(frame_, &QTimer::timeout, this, [this] {
    // Frozen: new data does not redraw; zoom and pan (dirty_) still do, within the frozen extent.
    if (dirty_ || (!frozen_ && drawn_revision_ != session_->revision())) refreshPlots();
  });
  frame_->start();
  connect(axis_, &TimeAxis::rangeChanged, this, [this] { dirty_ = true; });
  connect(annotations_, &QAbstractItemModel::dataChanged, this, [this] { dirty_ = true, ++annotation_edits_; });
  connect(annotations_, &QAbstractItemModel::rowsInserted, this, [this] { dirty_ = true, ++annotation_edits_; });
  connect(annotations_, &QAbstractItemModel::rowsRemoved, this, [this] { dirty_ = true, ++annotation_edits_; });
  connect(annotations_, &QAbstractItemModel::modelReset, this, [this] { dirty_ = true; });

  connect(reprocessor_, &Reprocessor::loaded, this, &MainWindow::onLoaded);
  connect(reprocessor_, &Reprocessor::samplesLoaded, this, [this](SharedSamples samples) { file_samples_ = std::move(samples); });
  connect(reprocessor_, &Reprocessor::finished, this, [this](quint64 job) {
    if (job == file_job_) {
      file_start_s_ = session_->startTime();
      file_end_s_ = session_->endTime();
      source_panel_->setReplaySpan(file_start_s_, file_end_s_);
      source_panel_->setReplayPosition(file_end_s_);
    }
    run_state_ = QStringLiteral("processed");
    if (last_options_ && last_options_->level_from_rest && !session_->nav().empty()) {
      // Say what levelling found: the first output is the levelled start.
      const History& nav = session_->nav();
      panel_->setAlignmentMessage(QStringLiteral("levelled from the still start: roll %1, pitch %2 deg")
                                      .arg(static_cast<double>(nav.channel(SessionModel::kRoll)[0]), 0, 'f', 2)
                                      .arg(static_cast<double>(nav.channel(SessionModel::kPitch)[0]), 0, 'f', 2),
                                  false);
    }
    refreshPlots();
    updateStatus();
    Q_EMIT runFinished(job);
  });
  connect(reprocessor_, &Reprocessor::failed, this, [this](quint64, QString error) {
    run_state_ = QStringLiteral("failed");
    reportError(error);
    updateStatus();
    Q_EMIT runFailed(error);
  });

  resize(1600, 1000);
  if (persist_) {
    QSettings s;
    restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
    restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    panel_->restore(s);
    calibrate_->samplesBox()->setValue(s.value(QStringLiteral("calibrate/samples"), 1000).toInt());
    setDark(s.value(QStringLiteral("window/dark"), false).toBool());
  } else {
    setDark(false);
  }
}

MainWindow::~MainWindow() {
  live_->shutdown(3000);
  stopEmulator();
}

void MainWindow::buildDocks() {
  auto* settings = new QDockWidget(QStringLiteral("Settings"), this);
  settings->setObjectName(QStringLiteral("SettingsDock"));
  auto* scroll = new QScrollArea;
  scroll->setWidget(panel_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  settings->setWidget(scroll);
  settings->setMinimumWidth(290);
  addDockWidget(Qt::LeftDockWidgetArea, settings);

  auto* notes = new QDockWidget(QStringLiteral("Annotations"), this);
  notes->setObjectName(QStringLiteral("AnnotationsDock"));
  annotation_view_ = new QTableView;
  annotation_view_->setModel(annotations_);
  annotation_view_->horizontalHeader()->setStretchLastSection(true);
  annotation_view_->verticalHeader()->hide();
  annotation_view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  notes->setWidget(annotation_view_);
  addDockWidget(Qt::LeftDockWidgetArea, notes);

  auto* problems = new QDockWidget(QStringLiteral("Input problems"), this);
  problems->setObjectName(QStringLiteral("ProblemsDock"));
  problems_ = new QListWidget;
  problems->setWidget(problems_);
  addDockWidget(Qt::LeftDockWidgetArea, problems);
  tabifyDockWidget(notes, problems);
  notes->raise();
  resizeDocks({settings, notes}, {720, 180}, Qt::Vertical);
  buildSourceDock();
  buildCalibrateDock();
  settings->raise();
}

void MainWindow::openFile(const QString& path) {
  // A text file whose columns the reader cannot map (no time column, unknown names, a counter):
  // the operator sees what was detected and says what is missing, instead of a failed run.
  const ImportPreview preview = previewImport(path.toStdString(), ReaderOptions{});
  if (preview.needs_mapping && preview.format == "csv" && !preview.columns.empty()) {
    auto* dialog = new ImportDialog(path, preview, panel_->axesSpec(), this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    connect(dialog, &QDialog::accepted, this, [this, path, dialog] { openFileWith(path, dialog->options()); });
    dialog->open();
    return;
  }
  openFileWith(path, ReaderOptions{});
}

void MainWindow::openFileWith(const QString& path, const ReaderOptions& reader) {
  reader_options_ = reader;
  if (!reader.axes.empty()) panel_->setAxesSpec(QString::fromStdString(reader.axes));  // the preview's choice
  reader_options_.axes.clear();  // Settings hold the axes from here on
  stopLive();
  follow_job_ = 0;
  if (path != path_) {
    journal_writer_->detach();  // the old run's journal must not record the clearing
    file_samples_ = {};
    file_start_s_ = file_end_s_ = 0.0;
    source_panel_->setReplayAvailable(true);
    annotations_->clear();
    annotation_edits_saved_ = annotation_edits_;
    range_start_.reset();
    cursor_set_ = false;
    path_ = path;
    if (isRunFolder(path.toStdString())) {
      restoreRunSession(path);
    } else if (const auto start = headerStart(path)) {
      // Used unless a start was entered already (typed, or given to strapdown-studio --init-lla).
      const auto o = panel_->options();
      const bool entered = !o || o->initial.lat_rad != 0.0 || o->initial.lon_rad != 0.0 || o->initial.height_m != 0.0;
      const QString where = QStringLiteral("%1, %2 deg, %3 m")
                                .arg(start->lat_deg, 0, 'f', 6)
                                .arg(start->lon_deg, 0, 'f', 6)
                                .arg(start->height_m, 0, 'f', 1);
      if (!entered) {
        panel_->setInitialPosition(start->lat_deg, start->lon_deg, start->height_m);
        if (start->has_attitude) panel_->setInitialAttitude(start->roll_deg, start->pitch_deg, start->yaw_deg);
        statusBar()->showMessage(QStringLiteral("start position from the file's header: ") + where, 6000);
      } else {
        statusBar()->showMessage(QStringLiteral("the file's header gives the start %1; Settings keep the start entered").arg(where), 6000);
      }
    }
  }
  path_ = path;
  updateAxesField();
  axis_->showAll();
  if (persist_) QSettings().setValue(QStringLiteral("window/last_file"), path);
  rerun();
  offerRunRecovery(this, path, [this, path] { openFile(path); });
}

void MainWindow::updateAxesField() {
  if (source_mode_ == Source::Serial) {
    panel_->setAxesApplies(false, QStringLiteral("the device's samples are turned with the axes set at Connect: "
                                                 "Disconnect to change them"));
  } else if (isRunFolder(path_.toStdString())) {
    panel_->setAxesApplies(false, QStringLiteral("a recorded run's samples are in body axes already (the source "
                                                 "applied its axes when it recorded them)"));
  } else {
    panel_->setAxesApplies(true, {});
  }
}

ReaderOptions MainWindow::readerOptions() const {
  ReaderOptions o = reader_options_;
  if (!isRunFolder(path_.toStdString())) o.axes = panel_->axesSpec().toStdString();
  return o;
}

QString MainWindow::lastFile() const { return QSettings().value(QStringLiteral("window/last_file")).toString(); }

void MainWindow::rerun() {
  debounce_->stop();
  journal_writer_->noteSettings();  // the settings take effect now
  // New sensor axes mean new samples: a replay read with the old ones gives way to a re-read of the file.
  if (source_mode_ == Source::Replay && panel_->axesSpec() != samples_axes_) stopLive();
  if (source_mode_ != Source::Offline) {
    if (const auto options = panel_->options()) rerunLive(*options);
    return;
  }
  if (path_.isEmpty()) return;
  const auto options = panel_->options();
  if (!options) return;
  last_options_ = options;
  follow_job_ = 0;
  live_samples_shown_ = false;
  RunRequest r;
  r.path = path_;
  r.reader = readerOptions();
  samples_axes_ = QString::fromStdString(r.reader.axes);
  r.options = *options;
  r.limit_s = limit_s_;
  file_job_ = reprocessor_->submit(r);
  run_state_ = QStringLiteral("processing...");
  updateStatus();
}

void MainWindow::onLoaded(const RunInfo&, const QStringList& problems) {
  if (!problems.isEmpty()) {
    for (const QString& p : problems) problems_->addItem(inWindowTerms(p));
    if (auto* dock = findChild<QDockWidget*>(QStringLiteral("ProblemsDock"))) dock->raise();
  }
  updateStatus();
}

QString MainWindow::statusText() const { return status_->text(); }

QString MainWindow::stateChipText() const { return state_chip_->text(); }

void MainWindow::showSourceDock() {
  if (auto* dock = findChild<QDockWidget*>(QStringLiteral("SourceDock"))) dock->raise();
}

void MainWindow::updateStatus() {
  if (source_mode_ != Source::Offline || session_->job() > kLiveJobBase) {
    const live::LiveHealth& h = last_health_;
    status_->setText(QStringLiteral("%1   |   %2 samples   |   %3 Hz   |   %4 lost packets   |   %5%6")
                         .arg(live_source_)
                         .arg(h.samples)
                         .arg(h.measured_rate_hz, 0, 'f', 1)
                         .arg(h.lost_packets)
                         .arg(run_state_)
                         .arg(last_run_dir_.isEmpty() || source_mode_ == Source::Replay
                                  ? QString()
                                  : QStringLiteral("   |   recording to ") + last_run_dir_));
    return;
  }
  if (path_.isEmpty()) return;
  const RunInfo& i = session_->info();
  status_->setText(QStringLiteral("%1   |   %2 samples   |   %3 Hz   |   %4 rejected lines   |   %5")
                       .arg(QFileInfo(path_).fileName())
                       .arg(i.samples)
                       .arg(i.rate_hz, 0, 'f', 1)
                       .arg(i.rejected)
                       .arg(run_state_));
}

void MainWindow::refreshPlots() {
  if (!frozen_) {
    axis_->blockSignals(true);  // setExtent of a full view moves the range; we redraw right here anyway
    axis_->setExtent(session_->startTime(), session_->endTime());
    axis_->blockSignals(false);
  }
  for (TimePlot* p : plots_) p->refresh();
  // The track shows the whole run whatever the time axis shows: redraw it only for new data.
  if (!frozen_ && drawn_revision_ != session_->revision()) track_->refresh();
  onCursor(cursor_t_);
  if (!cursor_set_) clearCursor();
  if (!frozen_) drawn_revision_ = session_->revision();
  dirty_ = false;
}

void MainWindow::setFrozen(bool frozen) {
  if (frozen == frozen_) return;
  frozen_ = frozen;
  frozen_chip_->setVisible(frozen);
  if (freeze_action_ && freeze_action_->isChecked() != frozen) freeze_action_->setChecked(frozen);
  statusBar()->showMessage(frozen ? QStringLiteral("view frozen: data keeps arriving%1; F resumes")
                                        .arg(source_mode_ == Source::Serial ? QStringLiteral(" and being recorded")
                                                                            : QString())
                                  : QStringLiteral("view follows the data again"),
                           4000);
  dirty_ = true;
  if (!frozen) refreshPlots();  // catch up at once
}

SharedSamples MainWindow::sessionSamples() const {
  return live_samples_shown_ ? live_samples_->snapshot() : file_samples_;
}

void MainWindow::reportError(const QString& raw) {
  if (raw.isEmpty()) return;
  const QString message = inWindowTerms(raw);
  statusBar()->showMessage(message, 10000);
  if (reported_.contains(message)) return;  // once in the log; the status bar shows the latest
  reported_.insert(message);
  problems_->addItem(message);
}

void MainWindow::onCursor(double t_s) {
  cursor_t_ = t_s;
  for (TimePlot* p : plots_) p->setCursorTime(t_s, cursor_set_);
  track_->setCursorTime(t_s, cursor_set_);
  const History& nav = session_->nav();
  if (nav.empty()) return;
  const std::size_t last = frozen_ ? nav.nearest(axis_->end()) : nav.size() - 1;  // frozen: the view's end
  const std::size_t i = cursor_set_ ? nav.nearest(t_s) : last;
  horizon_->setAttitude(nav.channel(SessionModel::kRoll)[i], nav.channel(SessionModel::kPitch)[i],
                        nav.channel(SessionModel::kYaw)[i]);
}

void MainWindow::clearCursor() {
  cursor_set_ = false;
  for (TimePlot* p : plots_) p->setCursorTime(cursor_t_, false);
  track_->setCursorTime(cursor_t_, false);
  const History& nav = session_->nav();
  if (nav.empty()) return;
  const std::size_t i = frozen_ ? nav.nearest(axis_->end()) : nav.size() - 1;
  horizon_->setAttitude(nav.channel(SessionModel::kRoll)[i], nav.channel(SessionModel::kPitch)[i],
                        nav.channel(SessionModel::kYaw)[i]);
}

void MainWindow::setDark(bool dark) {
  dark_ = dark;
  applyTheme(dark);
  for (TimePlot* p : plots_) p->setDark(dark);
  track_->setDark(dark);
  horizon_->setDark(dark);
  dirty_ = true;
}

QStringList MainWindow::unsavedWork() const {
  QStringList out;
  if (const QString why = panel_->invalidReason(); !why.isEmpty())
    out << QStringLiteral("a setting is not valid and was not applied (%1)").arg(why);
  if (range_start_)
    out << QStringLiteral("a range begun at %1 s is not ended (press R again to end it)").arg(*range_start_, 0, 'f', 3);
  if (!journal_writer_->attached() && annotations_->rowCount() > 0 && annotation_edits_ != annotation_edits_saved_)
    out << QStringLiteral("%1 annotation(s) of %2 are not saved: a plain file has no run folder to keep them "
                          "(File > Export annotations)")
               .arg(annotations_->rowCount())
               .arg(QFileInfo(path_).fileName());
  return out;
}

void MainWindow::closeEvent(QCloseEvent* e) {
  journal_writer_->noteSettings();
  if (const QStringList lost = unsavedWork(); !lost.isEmpty()) {
    const QString text = QStringLiteral("Closing now loses:\n- ") + lost.join(QStringLiteral("\n- "));
    const bool close = confirm_close_ ? confirm_close_(text)
                                      : QMessageBox::warning(this, QStringLiteral("Unsaved work"), text,
                                                             QMessageBox::Discard | QMessageBox::Cancel,
                                                             QMessageBox::Cancel) == QMessageBox::Discard;
    if (!close) {
      e->ignore();
      return;
    }
  }
  if (persist_) {
    QSettings s;
    s.setValue(QStringLiteral("window/geometry"), saveGeometry());
    s.setValue(QStringLiteral("window/state"), saveState());
    s.setValue(QStringLiteral("window/dark"), dark_);
    panel_->save(s);
    s.setValue(QStringLiteral("calibrate/samples"), calibrate_->samplesBox()->value());
  }
  QMainWindow::closeEvent(e);
}

}  // namespace sd::ui
