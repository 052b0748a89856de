// MainWindow, the run journal: a run folder opened with File > Open gets its session back (the start,
// settings, calibration and annotations the operator entered, from journal.jsonl) and journaling goes
// on into it; see ui/session_journal.hpp and docs/run-format.md.
#include <QDockWidget>
#include <QListWidget>
#include <QStatusBar>

#include "core/io/run_journal.hpp"
#include "ui/annotation_model.hpp"
#include "ui/main_window.hpp"
#include "ui/session_journal.hpp"
#include "ui/settings_panel.hpp"

namespace sd::ui {

void MainWindow::restoreRunSession(const QString& dir) {
  RunJsonContent meta;
  SessionJournal journal;
  std::string error;
  if (!readRunSession(dir.toStdString(), meta, journal, error)) {
    reportError(QString::fromStdString(error));
    return;
  }
  if (!journal.present && meta.has_initial) {
    // A run recorded without the window (strapdown record): its run.json start.
    panel_->setInitialPosition(meta.lat_deg, meta.lon_deg, meta.height_m);
    panel_->setInitialAttitude(meta.roll_deg, meta.pitch_deg, meta.yaw_deg);
  }
  applyJournalToWindow(journal, panel_, annotations_);
  annotation_edits_saved_ = annotation_edits_;
  for (const std::string& p : journal.problems) reportError(dir + QLatin1Char('/') + QString::fromStdString(p));
  QString why;
  if (!journal_writer_->attach(dir, true, why)) {
    reportError(QStringLiteral("this run opens read-only: ") + why);
    return;
  }
  if (journal.present)
    statusBar()->showMessage(QStringLiteral("run session restored: %1 journal entries, %2 annotations")
                                 .arg(journal.entries)
                                 .arg(journal.annotations.size()),
                             6000);
}

}  // namespace sd::ui
