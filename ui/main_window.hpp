#pragma once
// The operator's window: settings panel (left), time plots on one shared time axis (centre), attitude
// indicator and N-E track (right), annotations and input problems (left, tabbed). A recorded file is
// processed offline on a worker thread (Reprocessor) into the SessionModel the plots read; every
// settings change re-runs the whole session after a 150 ms pause in editing. The Source dock instead
// feeds the model from core/live's LiveController: a serial device (recorded to a run folder) or a
// paced replay of the open file. One source at a time: starting live cancels the offline re-run and
// opening a file (or a re-run) stops the live session; live job ids live above kLiveJobBase, so the
// model can never mix the two.
//
// The class is split by job: main_window.cpp (docks, offline runs, status, freeze), main_window_plots.cpp
// (the plots, horizon and track), main_window_live.cpp
// (the live-session controller: serial, emulator, replay, live re-run on a settings change),
// main_window_actions.cpp (menus, keys, annotations, freeze, export, help), main_window_calibrate.cpp
// (the Calibrate dock and the Level / Gyrocompass buttons).

#include <QList>
#include <QMainWindow>
#include <QSet>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/io/reader_factory.hpp"
#include "core/live/live_types.hpp"
#include "core/pipeline/pipeline.hpp"
#include "ui/run_export.hpp"
#include "ui/sample_log.hpp"

class QAction;
class QLabel;
class QListWidget;
class QProcess;
class QTableView;
class QTimer;

namespace sd::live {
class LiveController;
}

namespace sd::ui {

class AnnotationModel;
class AttitudeIndicator;
class CalibratePanel;
class ExportDialog;
class Reprocessor;
class SessionJournalWriter;
class SessionModel;
class SettingsPanel;
class SourcePanel;
class TimeAxis;
class TimePlot;
class TrackView;
struct RunInfo;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  // persist: read and write QSettings (off for tests and screenshots, which must be reproducible).
  explicit MainWindow(bool persist = true, QWidget* parent = nullptr);
  ~MainWindow() override;

  // Loads and processes a file (any format openReader knows). Errors arrive as runFailed(). A
  // delimited text file the reader cannot map by itself first shows the import preview
  // (ui/import_dialog.hpp); the file is read once the operator confirms it.
  void openFile(const QString& path);
  void openFileWith(const QString& path, const ReaderOptions& reader);
  // How the current file is read: format, columns, units and sample rate as the import preview chose,
  // the sensor axes from Settings (not for a run folder: its samples were recorded in body axes).
  ReaderOptions readerOptions() const;
  const QString& currentFile() const { return path_; }
  QString lastFile() const;
  // Process only the first `seconds` of data (screenshots); infinity for all.
  void setDataLimit(double seconds) { limit_s_ = seconds; }
  // Re-run now with the panel's settings (the debounced path ends here).
  void rerun();

  SettingsPanel* panel() const { return panel_; }
  SessionModel* session() const { return session_; }
  AnnotationModel* annotations() const { return annotations_; }
  const QList<TimePlot*>& plots() const { return plots_; }
  TimeAxis* timeAxis() const { return axis_; }
  // Options of the last submitted run.
  const std::optional<PipelineOptions>& lastRunOptions() const { return last_options_; }
  QString statusText() const;
  QListWidget* problemList() const { return problems_; }

  // Live sources (the Source dock's buttons end here).
  enum class Source { Offline, Serial, Replay };
  static constexpr quint64 kLiveJobBase = 1ull << 40;  // model job = kLiveJobBase + controller job
  Source source() const { return source_mode_; }
  SourcePanel* sourcePanel() const { return source_panel_; }
  live::LiveController* liveController() const { return live_; }
  // Connects to the serial device the Source dock names; records into a new run folder.
  void connectSerial();
  // Stops the live session (serial or replay); the model keeps what arrived.
  void stopLive();
  // Starts `strapdown emulate --loop` on the open file (or the bundled demo) and connects to it.
  bool startEmulator(QString& error);
  void playReplay();
  void pauseReplay();
  void seekReplay(double t_s);
  void setReplaySpeed(double speed);
  // Where live runs are recorded (default AppDataLocation/runs) and the folder of the last one.
  void setRunsFolder(const QString& dir) { runs_root_ = dir; }
  QString lastRunFolder() const { return last_run_dir_; }
  // The `strapdown` binary (default: next to this executable).
  void setCliPath(const QString& path) { cli_path_ = path; }
  bool emulatorRunning() const;
  qint64 emulatorPid() const;  // 0 when none
  const live::LiveHealth& lastHealth() const { return last_health_; }
  QString stateChipText() const;
  // Brings the Source tab to the front (it shares the left dock area with Settings).
  void showSourceDock();

  // The time M and R act on: the crosshair's, or the end of the data without one.
  double markTime() const;
  void addMarker();
  void toggleRange();
  bool exportAnnotations(const QString& path, QString& error) const;
  void setDark(bool dark);
  bool dark() const { return dark_; }
  // Redraws every plot now (the frame timer does it when something changed).
  void refreshPlots();

  // Freeze view (F): the plots, track and horizon stop where they are while data keeps arriving (and
  // being recorded); unfreezing catches up.
  void setFrozen(bool frozen);
  bool frozen() const { return frozen_; }
  bool replayFinished() const { return source_mode_ == Source::Replay && replay_finished_; }

  // The session's input samples: the loaded recording, or what a serial session received so far
  // (a view that stays valid while the session goes on; no copy).
  SharedSamples sessionSamples() const;

  // Calibrate dock (main_window_calibrate.cpp).
  CalibratePanel* calibratePanel() const { return calibrate_; }
  void showCalibrateDock();
  void startCapture();
  void applyCapture();
  bool saveCapture(const QString& path, QString& error);
  bool loadCapture(const QString& path, QString& error);
  // The folder a capture is saved to by default: the live run folder, else the recording's folder.
  QString defaultCapturePath() const;
  // Level / Gyrocompass on the capture window (when one was captured) or the still start (the
  // pipeline's rest_capture_s): fill roll, pitch (and yaw when gyrocompassing is feasible) and show
  // the verdict under the fields. False when there are no samples.
  bool alignFromStill(bool gyrocompass);

  // File > Export (main_window_actions.cpp): the whole run or [from_s, to_s] through exportRun on a
  // worker thread; runExported() reports the end.
  void exportRunAsync(const RunExportRequest& request);
  RunExportRequest exportRequest(bool visible_only, const QString& csv_path, bool with_json) const;
  ExportDialog* makeExportDialog();
  // Carries out an accepted dialog (PDF through the registered exporter).
  void exportFromDialog(const ExportDialog& dialog);
  // The report room's writer (wired at merge); the dialog offers PDF only when one is set.
  void setPdfExporter(PdfExporter exporter) { pdf_exporter_ = std::move(exporter); }

  // File > Open's choice: a file inside a run folder means the run folder.
  static QString openTarget(const QString& picked);
  // Help > About: version, licence, where the documentation is.
  static QString aboutText();

  // An error reported once: the log (Input problems) and the status bar; repeats are counted, not shown.
  void reportError(const QString& message);

  // The run journal (ui/session_journal.hpp): attached to the live session's run folder, or to a run
  // folder opened with File > Open, so what the operator enters is on disk at once.
  SessionJournalWriter* journal() const { return journal_writer_; }
  // What closing now would lose (empty: nothing): an invalid setting not applied, a range begun and
  // not ended, annotations of a plain file not exported. Close asks before losing it.
  QStringList unsavedWork() const;
  // Replaces the close question (tests): return true to close anyway.
  void setCloseConfirmer(std::function<bool(const QString&)> f) { confirm_close_ = std::move(f); }

 Q_SIGNALS:
  void runFinished(quint64 job);
  void runFailed(QString error);
  void runExported(bool ok, QString message);

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  void buildPlots();
  void buildDocks();
  void buildMenus();
  void onCursor(double t_s);
  void clearCursor();
  void onLoaded(const RunInfo& info, const QStringList& problems);
  void updateStatus();
  void showShortcuts();
  void chooseFile();
  void chooseRunFolder();
  void showAbout();
  void chooseExport();
  void buildSourceDock();
  void buildCalibrateDock();
  // A run folder: its journal into the panel and the annotations; journaling goes on into it.
  void restoreRunSession(const QString& dir);
  void startLive(const live::SessionRequest& request, Source mode);
  void onLiveBatch(const live::LiveBatchPtr& batch);
  // A settings change during a live session: serial re-runs its samples so far and follows;
  // replay restarts at its position (main_window_live.cpp).
  void rerunLive(const PipelineOptions& options);
  void feedCapture(const ImuSample* first, std::size_t count);
  void stopEmulator();
  QString cliPath() const;

  bool persist_;
  bool dark_ = false;
  QString path_;
  ReaderOptions reader_options_;
  double limit_s_;
  std::optional<PipelineOptions> last_options_;
  // Settings' sensor axes: editable unless a device applies them (from Connect) or a run folder is open.
  void updateAxesField();
  QString samples_axes_;  // the sensor axes the shown samples were read with (for exports)
  TimeAxis* axis_;
  SessionModel* session_;
  Reprocessor* reprocessor_;
  AnnotationModel* annotations_;
  SettingsPanel* panel_;
  QList<TimePlot*> plots_;
  TrackView* track_ = nullptr;
  AttitudeIndicator* horizon_ = nullptr;
  QTableView* annotation_view_ = nullptr;
  QListWidget* problems_ = nullptr;
  QLabel* status_ = nullptr;
  QTimer* debounce_;
  QTimer* frame_;
  quint64 drawn_revision_ = ~0ull;
  bool dirty_ = true;
  bool cursor_set_ = false;
  double cursor_t_ = 0.0;
  std::optional<double> range_start_;
  QString run_state_;

  live::LiveController* live_;
  SourcePanel* source_panel_ = nullptr;
  QLabel* state_chip_ = nullptr;  // the source state, always visible in the status bar
  QProcess* emulator_ = nullptr;
  Source source_mode_ = Source::Offline;
  bool replay_finished_ = false;
  QString live_source_;
  QString runs_root_;
  QString last_run_dir_;
  QString cli_path_;
  double file_start_s_ = 0.0, file_end_s_ = 0.0;
  live::LiveHealth last_health_;

  // Samples: the loaded file (shared with the worker) and a serial session's so far (a new log per
  // session: a re-run or export still reading the old one keeps it alive).
  SharedSamples file_samples_;
  std::shared_ptr<SampleLog> live_samples_ = SampleLog::create();
  bool live_samples_shown_ = false;  // the model shows a serial session (live or its re-run)
  quint64 follow_job_ = 0;  // the Reprocessor job re-running a serial session (0: none)
  quint64 file_job_ = 0;    // the Reprocessor job of the last file run

  CalibratePanel* calibrate_ = nullptr;
  bool frozen_ = false;
  QLabel* frozen_chip_ = nullptr;
  PdfExporter pdf_exporter_;
  SessionJournalWriter* journal_writer_ = nullptr;
  quint64 annotation_edits_ = 0;  // plain files: edits, and their count at the last export
  mutable quint64 annotation_edits_saved_ = 0;
  std::function<bool(const QString&)> confirm_close_;
  QSet<QString> reported_;
  QAction* freeze_action_ = nullptr;
};

}  // namespace sd::ui
