#pragma once
// The window's side of the run journal (core/io/run_journal.hpp, docs/run-format.md): while a run
// folder is attached (a live session, or a run reopened from disk) every setting that takes effect,
// every capture and every annotation added, edited or deleted is appended to RUN/journal.jsonl at
// once, synced, with the device time it took effect. Nothing the operator enters waits for a flush, so
// closing the window or kill -9 loses none of it.
//
// Settings are journaled per kind and only when they differ from the last entry of that kind
// (noteSettings() is called where a change takes effect: the debounced re-run, Connect, Close).

#include <QObject>
#include <QString>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include "core/io/run_journal.hpp"
#include "ui/annotation_model.hpp"

namespace sd {
struct BiasCaptureResult;
}

namespace sd::ui {

class SettingsPanel;
struct CaptureBiases;

class SessionJournalWriter : public QObject {
  Q_OBJECT
 public:
  SessionJournalWriter(SettingsPanel* panel, AnnotationModel* annotations, QObject* parent = nullptr);
  ~SessionJournalWriter() override;

  // Starts journaling into `run_dir` (created when missing). `adopt_current`: the panel and the
  // annotations already show what the journal holds (a reopened run): record them as journaled
  // without writing. Otherwise everything is written now (a new session). False with `error`.
  bool attach(const QString& run_dir, bool adopt_current, QString& error);
  void detach();
  bool attached() const { return static_cast<bool>(journal_); }
  QString runDir() const { return dir_; }
  // The device time entries are stamped with (NaN: none, e.g. before the first sample).
  void setDeviceTimeSource(std::function<double()> f) { device_time_ = std::move(f); }

  // Journals the kinds of setting whose value differs from the last entry (nothing when the panel is
  // invalid: an invalid field has not taken effect).
  void noteSettings();
  void noteSession(const QString& source, int baud);
  void noteCapture(const BiasCaptureResult& r, const CaptureBiases& b);
  std::uint64_t entries() const { return journal_ ? journal_->entries() : 0; }

 Q_SIGNALS:
  // A write failed (disk full, folder removed): said once per attach.
  void failed(QString message);

 private:
  void write(const JournalEntry& e);
  void onRowsInserted(int first, int last);
  void onDataChanged(int first, int last);
  void onRowsAboutToBeRemoved(int first, int last);
  static JournalEntry annotationEntry(const char* kind, const Annotation& a);

  SettingsPanel* panel_;
  AnnotationModel* annotations_;
  std::unique_ptr<RunJournal> journal_;
  QString dir_;
  bool failed_ = false;
  std::function<double()> device_time_;
  // The last value written of each kind (as the text of its entry's fields), and of each annotation.
  std::map<std::string, std::string> last_;
  std::map<quint64, Annotation> journaled_annotations_;
};

// Puts a folded journal into the panel (start, aiding, detector, calibration) and the annotations
// model (with their journal ids). What the journal does not hold is left as it is.
void applyJournalToWindow(const SessionJournal& j, SettingsPanel* panel, AnnotationModel* annotations);

}  // namespace sd::ui
