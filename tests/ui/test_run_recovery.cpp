// Issue 19: the window offers to recover an interrupted run (state still "recording") when it is opened,
// without blocking, and a clean run is opened without a question.

#include <QMessageBox>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTest>
#include <filesystem>

#include "core/io/run_format.hpp"
#include "core/io/run_writer.hpp"
#include "tests/ui/ui_fixture.hpp"
#include "ui/run_recovery.hpp"

using namespace sd;
using namespace sd::ui;

namespace {

// 2 s of a still sensor at 100 Hz, written by RunWriter; `interrupted` copies the folder before close()
// (what a kill -9 leaves: state "recording", no sample count) and adds a cut-off last row.
QString writeRun(const QString& dir, const QString& name, bool interrupted) {
  const std::string live = (dir + QStringLiteral("/") + name + QStringLiteral("_live")).toStdString();
  const std::string path = (dir + QStringLiteral("/") + name).toStdString();
  RunWriter w(live, {});
  for (int k = 1; k <= 200; ++k) {
    ImuSample s;
    s.time_s = k * 0.01;
    s.dt_s = 0.01;
    s.dvel_m_s = {0.0, 0.0, -9.80665 * 0.01};
    w.writeSample(s, 50.0 + s.time_s);
  }
  w.flush();
  if (interrupted) {
    std::filesystem::copy(live, path);
    std::FILE* f = std::fopen((path + "/samples.csv").c_str(), "a");
    std::fputs("2.01,0.0", f);
    std::fclose(f);
  } else {
    w.close();
    std::filesystem::copy(live, path);
  }
  return QString::fromStdString(path);
}

QMessageBox* prompt(QWidget& w) { return w.findChild<QMessageBox*>(QString::fromLatin1(kRecoverRunPromptName)); }

}  // namespace

class RunRecoveryTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private Q_SLOTS:
  void initTestCase() { QVERIFY(dir_.isValid()); }

  void interruptedRunIsOfferedAndRecovered() {
    const QString run = writeRun(dir_.path(), QStringLiteral("crashed"), true);
    QVERIFY(inspectRun(run.toStdString()).interrupted);
    MainWindow w(false);
    w.show();
    w.openFile(run);
    QVERIFY(test_ui::waitRun(w, 0));  // the run opened at once, the question does not hold it up
    QMessageBox* box = prompt(w);
    QVERIFY(box != nullptr);
    QVERIFY(box->text().contains(QStringLiteral("not closed by its recorder")));
    QPushButton* recover = nullptr;
    for (QAbstractButton* b : box->buttons())
      if (b->text() == QStringLiteral("Recover")) recover = qobject_cast<QPushButton*>(b);
    QVERIFY(recover != nullptr);
    const quint64 job = w.session()->job();
    recover->click();
    const sd::RunInfo after = inspectRun(run.toStdString());
    QCOMPARE(QString::fromStdString(after.state), QStringLiteral("recovered"));
    QCOMPARE(after.samples_in_metadata, std::uint64_t{200});  // the cut row dropped, the whole ones counted
    QVERIFY(test_ui::waitRun(w, job));                           // and the recovered run reopened
    QCOMPARE(w.session()->raw().size(), std::size_t{200});
  }

  void declinedRunStaysAsItWas() {
    const QString run = writeRun(dir_.path(), QStringLiteral("declined"), true);
    MainWindow w(false);
    w.show();
    w.openFile(run);
    QMessageBox* box = prompt(w);
    QVERIFY(box != nullptr);
    for (QAbstractButton* b : box->buttons())
      if (b->text() == QStringLiteral("Open as is")) b->click();
    QVERIFY(inspectRun(run.toStdString()).interrupted);
  }

  void closedRunIsOpenedWithoutAQuestion() {
    const QString run = writeRun(dir_.path(), QStringLiteral("closed"), false);
    MainWindow w(false);
    w.show();
    w.openFile(run);
    QVERIFY(test_ui::waitRun(w, 0));
    QVERIFY(prompt(w) == nullptr);
  }
};

QTEST_MAIN(RunRecoveryTest)
#include "test_run_recovery.moc"
