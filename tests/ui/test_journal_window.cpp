// Issue 16 items 2-4 in the window, offscreen: the run folder keeps the session (also through kill -9
// of the application, against the real `strapdown emulate`), inputs are never changed silently, the
// export dialog offers every format, File > Open takes a run folder, a header's start position is
// used, messages name no command-line flags, Help > About, "-" readouts, eliding status texts.
#include <QAbstractButton>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenuBar>
#include <QProcess>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <csignal>
#include <cmath>
#include <cstdio>

#include "core/io/reader_factory.hpp"
#include "core/io/run_journal.hpp"
#include "core/io/run_writer.hpp"
#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"
#include "tests/ui/ui_fixture.hpp"
#include "ui/annotation_model.hpp"
#include "ui/calibrate_panel.hpp"
#include "ui/export_dialog.hpp"
#include "ui/main_window.hpp"
#include "ui/plot/time_plot.hpp"
#include "ui/session_journal.hpp"
#include "ui/session_model.hpp"
#include "ui/settings_panel.hpp"
#include "ui/source_panel.hpp"
#include "ui/window_terms.hpp"

using namespace sd;
using namespace sd::ui;
using test_ui::kWait_ms;

namespace {

// What the operator enters in the kill -9 scenario (the child) and the parent checks after reopening.
constexpr double kLat = 47.3769, kLon = 8.5417, kHeight = 408.0, kYaw = 123.5;

// The child: the application itself. Connects to the emulator playing `file`, enters the start,
// captures and applies a bias window, annotates, then says READY (with the run folder and the
// emulator's pid) and keeps streaming until the parent kills it with SIGKILL.
int runChild(const QString& file, const QString& runs) {
  MainWindow w(false);
  w.setRunsFolder(runs);
  w.setCliPath(QStringLiteral(STRAPDOWN_CLI_PATH));
  w.show();
  w.openFile(file);
  if (!test_ui::waitRun(w, 0)) return 10;
  QString error;
  if (!w.startEmulator(error)) return std::fprintf(stderr, "%s\n", qPrintable(error)), 11;
  if (!QTest::qWaitFor([&] { return w.source() == MainWindow::Source::Serial && w.lastHealth().samples > 20; }, kWait_ms))
    return 12;
  SettingsPanel* p = w.panel();
  p->field(QStringLiteral("lat"))->setText(QString::number(kLat));
  p->field(QStringLiteral("lon"))->setText(QString::number(kLon));
  p->field(QStringLiteral("height"))->setText(QString::number(kHeight));
  p->field(QStringLiteral("yaw"))->setText(QString::number(kYaw));
  p->setAiding(AidingMode::Zupt);
  w.rerun();  // takes effect now (the debounce would do it 150 ms later)
  // A bias window from the live stream: 300 samples (1.5 s of the recording's 8 s still start).
  w.calibratePanel()->setMode(CalibratePanel::Mode::Live);
  w.calibratePanel()->samplesBox()->setValue(300);
  w.startCapture();
  if (!QTest::qWaitFor([&] { return !w.calibratePanel()->capturing() && w.calibratePanel()->capture(); }, kWait_ms))
    return 13;
  w.applyCapture();
  w.addMarker();
  w.toggleRange();
  QTest::qWait(100);
  w.toggleRange();
  // The marker renamed in the table, as an operator would.
  AnnotationModel* a = w.annotations();
  a->setData(a->index(0, AnnotationModel::kLabel), QStringLiteral("start of push"), Qt::EditRole);
  const Eigen::Vector3d g = p->gyroBias_rad_s();
  std::printf("READY %s %lld %.17g %.17g %.17g\n", qPrintable(w.lastRunFolder()), static_cast<long long>(w.emulatorPid()),
              g.x(), g.y(), g.z());
  std::fflush(stdout);
  QTest::qWait(60000);  // the parent kills us long before
  return 14;
}

// A run folder written with RunWriter from a recording, plus a journal (as the window leaves it).
QString writeRun(const QString& dir, const QString& recording) {
  std::string error;
  auto reader = openReader(recording.toStdString(), ReaderOptions{}, error);
  if (!reader) return {};
  RunMetadata meta;
  meta.source = "test";
  meta.device_port = "/dev/ttyTEST";
  meta.device_serial_number = "SN-4711";
  meta.counters.lost_packets = 15;
  meta.counters.resyncs = 2;
  RunWriter w(dir.toStdString(), meta);
  ImuSample s;
  while (reader->next(s)) w.writeSample(s, s.time_s);
  w.metadata().counters.lost_packets = 15;
  w.metadata().counters.resyncs = 2;
  return w.close() ? dir : QString();
}

}  // namespace

class JournalWindowTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString file_;

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    file_ = test_ui::writeCartRecording(dir_.path());
  }

  void killMinus9ThenReopenKeepsEverythingEntered() {
    const QString runs = dir_.path() + QStringLiteral("/runs-kill");
    QProcess child;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("STRAPDOWN_JOURNAL_CHILD"), file_ + QLatin1Char('|') + runs);
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    child.setProcessEnvironment(env);
    child.start(QCoreApplication::applicationFilePath(), {});
    QVERIFY(child.waitForStarted());
    QString ready;
    QVERIFY(QTest::qWaitFor([&] {
      while (child.canReadLine()) {
        const QString line = QString::fromLocal8Bit(child.readLine()).trimmed();
        if (line.startsWith(QStringLiteral("READY "))) ready = line;
      }
      return !ready.isEmpty() || child.state() == QProcess::NotRunning;
    }, 3 * kWait_ms));
    QVERIFY2(!ready.isEmpty(), qPrintable(QStringLiteral("child ended: %1 %2").arg(child.exitCode()).arg(QString::fromLocal8Bit(child.readAllStandardError()))));
    const QStringList parts = ready.split(QLatin1Char(' '));
    QCOMPARE(parts.size(), 6);
    const QString run = parts[1];
    const qint64 emulator = parts[2].toLongLong();
    const Eigen::Vector3d gyro_applied(parts[3].toDouble(), parts[4].toDouble(), parts[5].toDouble());
    // Seconds more of streaming (the run then outlasts the 5 s still start an aided re-run needs), so
    // the kill lands mid-stream.
    QTest::qWait(4000);
    ::kill(static_cast<pid_t>(child.processId()), SIGKILL);
    QVERIFY(child.waitForFinished(kWait_ms));
    QCOMPARE(child.exitStatus(), QProcess::CrashExit);
    if (emulator > 0) ::kill(static_cast<pid_t>(emulator), SIGTERM);  // the orphaned emulator we started
    QVERIFY(gyro_applied.norm() > 0.0);  // a capture of a real still start is never exactly zero

    // The run was interrupted (state still "recording") and opens as it is.
    QVERIFY(inspectRun(run.toStdString()).interrupted);
    MainWindow w(false);
    w.show();
    w.openFile(MainWindow::openTarget(run + QStringLiteral("/run.json")));
    QCOMPARE(w.currentFile(), run);
    QVERIFY(test_ui::waitRun(w, 0));
    SettingsPanel* p = w.panel();
    QCOMPARE(p->field(QStringLiteral("lat"))->text().toDouble(), kLat);
    QCOMPARE(p->field(QStringLiteral("lon"))->text().toDouble(), kLon);
    QCOMPARE(p->field(QStringLiteral("height"))->text().toDouble(), kHeight);
    QCOMPARE(p->field(QStringLiteral("yaw"))->text().toDouble(), kYaw);
    QCOMPARE(static_cast<AidingMode>(p->aidingBox()->currentData().toInt()), AidingMode::Zupt);
    // The applied calibration, bit for bit (the journal writes shortest round-trip decimals).
    QCOMPARE(p->gyroBias_rad_s().x(), gyro_applied.x());
    QCOMPARE(p->gyroBias_rad_s().z(), gyro_applied.z());
    QCOMPARE(w.lastRunOptions()->gyro_bias_rad_s.y(), gyro_applied.y());
    QVERIFY(std::abs(units::radToDeg(w.lastRunOptions()->initial.lat_rad) - kLat) < 1e-9);
    // Both annotations, the marker with its new name.
    QCOMPARE(w.annotations()->rowCount(), 2);
    QCOMPARE(w.annotations()->items()[0].label, QStringLiteral("start of push"));
    QVERIFY(w.annotations()->items()[1].isRange());
    // The capture itself is journaled too.
    SessionJournal j;
    std::string error;
    QVERIFY(readRunJournal(run.toStdString(), j, error));
    QCOMPARE(j.captures.size(), std::size_t{1});
    QCOMPARE(j.captures[0].samples, std::uint64_t{300});
    QVERIFY(j.problems.empty());
    // The command line sees the same session: `strapdown process RUN` starts at the entered place.
    QProcess cli;
    cli.start(QStringLiteral(STRAPDOWN_CLI_PATH), {QStringLiteral("process"), run});
    QVERIFY(cli.waitForFinished(3 * kWait_ms));
    const QString out = QString::fromLocal8Bit(cli.readAllStandardOutput());
    QCOMPARE(cli.exitCode(), 0);
    QVERIFY2(out.contains(QStringLiteral("final        lat 47.37")), qPrintable(out));
  }

  void inputsKeepWhatWasTypedAndSayTheRange() {
    MainWindow w(false);
    w.show();
    SettingsPanel* p = w.panel();
    QLineEdit* lat = p->field(QStringLiteral("lat"));
    lat->selectAll();
    QTest::keyClicks(lat, QStringLiteral("200"));
    QCOMPARE(lat->text(), QStringLiteral("200"));  // not "20"
    QVERIFY(!p->options());
    QVERIFY(lat->property("invalid").toBool());
    QVERIFY(lat->styleSheet().contains(QStringLiteral("d04040")));
    QVERIFY2(p->invalidReason().contains(QStringLiteral("[-90, 90]")), qPrintable(p->invalidReason()));
    QVERIFY(lat->toolTip().contains(QStringLiteral("-90 to 90")));
    lat->setText(QStringLiteral("45"));
    QLineEdit* h = p->field(QStringLiteral("height"));
    h->selectAll();
    QTest::keyClicks(h, QStringLiteral("1e9"));
    QCOMPARE(h->text(), QStringLiteral("1e9"));  // not "19"
    QVERIFY(!p->options());
    QVERIFY(p->invalidReason().contains(QStringLiteral("[-1000, 20000]")));
    h->selectAll();
    QTest::keyClicks(h, QStringLiteral("1.5e3"));
    QVERIFY(p->options());
    QCOMPARE(p->options()->initial.height_m, 1500.0);
    QVERIFY(!h->property("invalid").toBool());
    // Closing with an invalid field asks first.
    lat->setText(QStringLiteral("north"));
    QVERIFY(!w.unsavedWork().isEmpty());
    QString asked;
    w.setCloseConfirmer([&](const QString& text) {
      asked = text;
      return false;
    });
    w.close();
    QVERIFY(w.isVisible());
    QVERIFY(asked.contains(QStringLiteral("latitude")));
  }

  void exportDialogOffersEveryFormatAndWritesThem() {
    MainWindow w(false);
    w.show();
    w.openFile(file_);
    QVERIFY(test_ui::waitRun(w, 0));
    w.addMarker();
    ExportDialog* d = w.makeExportDialog();
    auto* box = d->findChild<QComboBox*>();
    QStringList items;
    for (int i = 0; i < box->count(); ++i) items << box->itemText(i);
    for (const char* f : {"CSV + JSON", "CSV only", "PDF", "PNG", "SVG", "KML", "GPX"})
      QVERIFY2(items.join(QLatin1Char('|')).contains(QString::fromLatin1(f)), qPrintable(items.join(QLatin1Char('|'))));
    const QString base = dir_.path() + QStringLiteral("/out");
    struct Case {
      ExportDialog::Format f;
      QString path, check;
    };
    const Case cases[] = {{ExportDialog::Format::Kml, base + QStringLiteral(".kml"), base + QStringLiteral(".kml")},
                          {ExportDialog::Format::Gpx, base + QStringLiteral(".gpx"), base + QStringLiteral(".gpx")},
                          {ExportDialog::Format::Png, base + QStringLiteral("_png"), base + QStringLiteral("_png/attitude.png")},
                          {ExportDialog::Format::Svg, base + QStringLiteral("_svg"), base + QStringLiteral("_svg/track.svg")}};
    for (const Case& c : cases) {
      d->setFormat(c.f);
      d->setPath(c.path);
      QSignalSpy done(&w, &MainWindow::runExported);
      w.exportFromDialog(*d);
      QVERIFY(done.wait(3 * kWait_ms));
      QVERIFY2(done.first().at(0).toBool(), qPrintable(done.first().at(1).toString()));
      QVERIFY2(QFile::exists(c.check), qPrintable(c.check));
    }
    QFile kml(base + QStringLiteral(".kml"));
    QVERIFY(kml.open(QIODevice::ReadOnly));
    QVERIFY(kml.readAll().contains("marker 1"));
    // The suffix follows the format; the plots go to a folder.
    d->setPath(base + QStringLiteral(".csv"));
    d->setFormat(ExportDialog::Format::Gpx);
    QCOMPARE(d->path(), base + QStringLiteral(".gpx"));
    d->setFormat(ExportDialog::Format::Png);
    QCOMPARE(d->path(), base + QStringLiteral("_plots"));
    d->setFormat(ExportDialog::Format::Pdf);
    QCOMPARE(d->path(), base + QStringLiteral(".pdf"));
    delete d;
  }

  void runFolderOpensWithItsSessionAndReportsTellTheTruth() {
    const QString run = writeRun(dir_.path() + QStringLiteral("/run-open"), file_);
    QVERIFY(!run.isEmpty());
    {
      RunJournal j(run.toStdString());
      JournalEntry init("initial");
      init.number("lat_deg", 45.5).number("lon_deg", 7.25).number("height_m", 300.0).vector3("vel_n_m_s", Eigen::Vector3d::Zero());
      init.number("roll_deg", 0.0).number("pitch_deg", 0.0).number("yaw_deg", 30.0);
      QVERIFY(j.append(init, std::nan("")));
      JournalEntry cal("calibration_applied");
      cal.vector3("gyro_bias_rad_s", {1e-5, 2e-5, -3e-5}).vector3("accel_bias_m_s2", {0.001, 0.0, 0.0});
      QVERIFY(j.append(cal, 1.0));
      JournalEntry mount("mount");
      mount.number("roll_deg", 1.0).number("pitch_deg", 2.0).number("yaw_deg", 5.0).flag("estimate", false);
      QVERIFY(j.append(mount, 1.0));
      JournalEntry note("annotation_add");
      note.integer("id", 1).number("start_s", 9.0).number("end_s", 9.0).text("label", "from the journal").text("category", "note");
      QVERIFY(j.append(note, 9.0));
    }
    MainWindow w(false);
    w.show();
    w.openFile(run);
    QVERIFY(test_ui::waitRun(w, 0));
    QCOMPARE(w.panel()->field(QStringLiteral("lat"))->text().toDouble(), 45.5);
    QCOMPARE(w.panel()->gyroBias_rad_s().z(), -3e-5);
    QCOMPARE(w.annotations()->rowCount(), 1);
    QVERIFY(std::abs(units::radToDeg(eulerFromDcm(w.lastRunOptions()->initial.C_n_b).yaw_rad) - 30.0) < 1e-9);
    // The IMU's mount on the vehicle comes back too, into the fields and into the run.
    QCOMPARE(w.panel()->field(QStringLiteral("mount_yaw"))->text().toDouble(), 5.0);
    QVERIFY(std::abs(units::radToDeg(w.lastRunOptions()->mount.pitch_rad) - 2.0) < 1e-12);
    QVERIFY(std::abs(units::radToDeg(w.lastRunOptions()->mount.yaw_rad) - 5.0) < 1e-12);
    // Journaling goes on into the reopened run; nothing is left unsaved.
    w.addMarker();
    QVERIFY(w.unsavedWork().isEmpty());
    SessionJournal j;
    std::string error;
    QVERIFY(readRunJournal(run.toStdString(), j, error));
    QCOMPARE(j.annotations.size(), std::size_t{2});
    QCOMPARE(j.entries, std::uint64_t{5});  // reopening wrote nothing until the marker

    // The report and the JSON of this run carry the device, the counters and the calibration.
    RunExportRequest r = w.exportRequest(false, dir_.path() + QStringLiteral("/run-open.csv"), true);
    QCOMPARE(r.run_dir, run);
    QString why;
    const QString pdf = dir_.path() + QStringLiteral("/run-open.pdf");
    QVERIFY2(exportPdf(PdfExportRequest{r, pdf}, why), qPrintable(why));
    const RunExportResult res = exportRun(r);
    QVERIFY2(res.ok, qPrintable(res.error));
    QFile json(r.json_path);
    QVERIFY(json.open(QIODevice::ReadOnly));
    const QByteArray meta = json.readAll();
    QVERIFY(meta.contains("SN-4711"));
    QVERIFY(meta.contains("\"lost_packets\": 15"));
    QVERIFY(meta.contains("applied_gyro_bias_rad_s"));
  }

  void headerStartPositionIsUsed() {
    MainWindow w(false);
    w.show();
    w.openFile(QStringLiteral(STRAPDOWN_SOURCE_DIR "/resources/demo/cart_rectangle_gyroview.txt"));
    QVERIFY(test_ui::waitRun(w, 0));
    QVERIFY(std::abs(w.panel()->field(QStringLiteral("lat"))->text().toDouble() - 40.752169) < 1e-9);
    QVERIFY(std::abs(w.panel()->field(QStringLiteral("lon"))->text().toDouble() + 89.672332) < 1e-9);
    QVERIFY(std::abs(w.lastRunOptions()->initial.height_m - 250.0) < 1e-9);
  }

  void messagesSpeakInTheWindowsTerms() {
    QVERIFY(!inWindowTerms(QStringLiteral("x.bin: 12 bytes; use --format gyroview, csv, increments or dmu")).contains(QStringLiteral("--")));
    QVERIFY(!inWindowTerms(QStringLiteral("no time column; name the columns with --columns")).contains(QStringLiteral("--")));
    QCOMPARE(inWindowTerms(QStringLiteral("set --init-lla first")), QStringLiteral("set the initial position (Settings) first"));
    // A file the window cannot read: the message it shows names no flag.
    const QString junk = dir_.path() + QStringLiteral("/junk.bin");
    QFile f(junk);
    QVERIFY(f.open(QIODevice::WriteOnly));
    for (int i = 0; i < 200; ++i) f.putChar(static_cast<char>((i * 37 + 11) & 0xff));
    f.close();
    MainWindow w(false);
    w.show();
    QSignalSpy failed(&w, &MainWindow::runFailed);
    w.openFile(junk);
    QVERIFY(failed.wait(kWait_ms));
    QVERIFY(w.problemList()->count() > 0);
    for (int i = 0; i < w.problemList()->count(); ++i)
      QVERIFY2(!w.problemList()->item(i)->text().contains(QStringLiteral("--")), qPrintable(w.problemList()->item(i)->text()));
  }

  void aboutShowsVersionLicenceAndDocs() {
    const QString about = MainWindow::aboutText();
    QVERIFY(about.contains(QStringLiteral(STRAPDOWN_VERSION)));
    QVERIFY(about.contains(QStringLiteral("Licence")));
    QVERIFY(about.contains(QStringLiteral("docs")) || about.contains(QStringLiteral("share/doc")));
    MainWindow w(false);
    w.show();
    QAction* action = nullptr;
    for (QAction* m : w.menuBar()->actions())
      if (m->text() == QStringLiteral("&Help"))
        for (QAction* a : m->menu()->actions())
          if (a->text().contains(QStringLiteral("About"))) action = a;
    QVERIFY(action);
    action->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(w.findChild<QDialog*>(QStringLiteral("AboutDialog")), kWait_ms);
  }

  void readoutsShowADashUntilTheyHaveData() {
    MainWindow w(false);
    w.show();
    w.refreshPlots();
    TimePlot* det = w.plots().back();  // the detector plot
    QVERIFY2(det->readoutText().contains(QStringLiteral("statistic -")), qPrintable(det->readoutText()));
    QVERIFY(w.sourcePanel()->healthLabel()->text().contains(QStringLiteral("&nbsp;&nbsp;-<")));
    w.openFile(file_);
    QVERIFY(test_ui::waitRun(w, 0));
    // In the still start (the first 5 s) the detector has no threshold yet: "-", not "0.00 / 0.00".
    det->setCursorTime(1.0, true);
    QVERIFY2(det->readoutText().contains(QStringLiteral("statistic -")) && det->readoutText().contains(QStringLiteral("threshold -")),
             qPrintable(det->readoutText()));
    det->setCursorTime(15.0, true);
    QVERIFY2(!det->readoutText().contains(QStringLiteral("threshold -")), qPrintable(det->readoutText()));
  }

  void longStatusTextsElide() {
    MainWindow w(false);
    w.resize(1000, 700);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    live::LiveHealth h;
    h.state = live::LinkState::LinkLost;
    h.samples = 5000;
    h.message = std::string(400, 'x') + " link lost: /dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A50285BI-if00-port0 "
                "did not answer for 1.5 s; retrying every 250 ms";
    w.sourcePanel()->setHealth(h);
    w.showSourceDock();
    QApplication::processEvents();
    SourcePanel* sp = w.sourcePanel();
    // The panel stays as wide as its dock: Disconnect is inside the visible part of the panel.
    QWidget* viewport = sp->parentWidget();
    const QRect button = QRect(sp->disconnectButton()->mapTo(viewport, QPoint(0, 0)), sp->disconnectButton()->size());
    QVERIFY2(viewport->rect().contains(button), qPrintable(QStringLiteral("%1 not in %2 wide").arg(button.right()).arg(viewport->width())));
    QVERIFY(sp->messageLabel()->toolTip().contains(QStringLiteral("retrying")));
    // The status line too: a long text does not push the state chip out of the window.
    w.findChild<QLabel*>(QStringLiteral("StatusText"))->setText(QString(600, QLatin1Char('y')));
    QApplication::processEvents();
    auto* chip = w.findChild<QLabel*>(QStringLiteral("StateChip"));
    const QPoint chip_right = chip->mapTo(&w, QPoint(chip->width(), 0));
    QVERIFY2(chip_right.x() <= w.width(), qPrintable(QString::number(chip_right.x())));
  }
};

int main(int argc, char** argv) {
  // Started by killMinus9ThenReopenKeepsEverythingEntered as the application under test.
  const QByteArray child = qgetenv("STRAPDOWN_JOURNAL_CHILD");
  QApplication app(argc, argv);
  if (!child.isEmpty()) {
    const QStringList a = QString::fromLocal8Bit(child).split(QLatin1Char('|'));
    return runChild(a.value(0), a.value(1));
  }
  JournalWindowTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "test_journal_window.moc"
