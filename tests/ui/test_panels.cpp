// Operator features of the window driven through its real widgets, offscreen: File > Export of the
// visible range (read back), a live session on the real `strapdown emulate` (live bias capture, freeze
// view while data keeps arriving and being recorded, a settings change re-running the live solution),
// fixed per-axis thresholds, the help dialog in sync with the menus, errors reported once.
#include <QAction>
#include <QComboBox>
#include <QDialog>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "core/io/export_run.hpp"
#include "core/io/run_format.hpp"
#include "core/nav/units.hpp"
#include "tests/ui/ui_fixture.hpp"
#include "ui/annotation_model.hpp"
#include "ui/calibrate_panel.hpp"
#include "ui/export_dialog.hpp"
#include "ui/main_window.hpp"
#include "ui/plot/time_axis.hpp"
#include "ui/session_model.hpp"
#include "ui/settings_panel.hpp"
#include "ui/shortcuts.hpp"
#include "ui/source_panel.hpp"

using namespace sd;
using namespace sd::ui;
using test_ui::kWait_ms;

class PanelsTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString file_;

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    file_ = test_ui::writeCartRecording(dir_.path());
  }

  void exportVisibleRangeWithAnnotations() {
    MainWindow w(false);
    w.show();
    w.openFile(file_);
    QVERIFY(test_ui::waitRun(w, 0));
    w.annotations()->add({5.0, 6.0, QStringLiteral("stop, then go"), QStringLiteral("motion")});
    w.annotations()->add({7.5, 7.5, QStringLiteral("kick"), QStringLiteral("note")});
    w.timeAxis()->setRange(4.0, 9.0);  // what the operator zoomed to
    const QString csv = dir_.path() + QStringLiteral("/visible.csv");
    ExportDialog* d = w.makeExportDialog();
    d->setVisibleRangeOnly(true);
    d->setFormat(ExportDialog::Format::CsvJson);
    d->setPath(csv);
    QSignalSpy done(&w, &MainWindow::runExported);
    w.exportFromDialog(*d);
    delete d;
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, kWait_ms);
    QVERIFY2(done[0][0].toBool(), qPrintable(done[0][1].toString()));

    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly | QIODevice::Text));
    QStringList header;
    int rows = 0, t_col = -1, ev_col = -1, in_range_rows = 0, kicks = 0;
    double t_min = 1e9, t_max = -1e9;
    while (!f.atEnd()) {
      const QString line = QString::fromUtf8(f.readLine()).trimmed();
      if (line.startsWith(QLatin1Char('#'))) continue;
      const QStringList cells = line.split(QLatin1Char(','));
      if (header.isEmpty()) {
        header = cells;
        t_col = static_cast<int>(header.indexOf(QStringLiteral("time_s")));
        ev_col = static_cast<int>(header.indexOf(QStringLiteral("event")));
        QVERIFY(t_col >= 0 && ev_col >= 0);
        continue;
      }
      ++rows;
      const double t = cells[t_col].toDouble();
      t_min = std::min(t_min, t);
      t_max = std::max(t_max, t);
      const std::string label = decodeEventLabel(cells[ev_col].toStdString());
      if (t >= 5.0 && t <= 6.0) {
        ++in_range_rows;
        QCOMPARE(QString::fromStdString(label), QStringLiteral("stop, then go"));
      } else if (label == "kick") {
        ++kicks;
        QVERIFY(std::abs(t - 7.5) <= 0.0025);  // the marker's nearest sample
      } else {
        QVERIFY2(label.empty(), label.c_str());
      }
    }
    // Rows only inside the visible range [4, 9] s: 200 Hz x 5 s, both ends inclusive on the 5 ms grid.
    QVERIFY(t_min >= 4.0 && t_max <= 9.0);
    QVERIFY(t_min < 4.0 + 0.005 && t_max > 9.0 - 0.005);
    QVERIFY2(std::abs(rows - 1001) <= 1, qPrintable(QString::number(rows)));
    QVERIFY2(std::abs(in_range_rows - 201) <= 1, qPrintable(QString::number(in_range_rows)));
    QCOMPARE(kicks, 1);
    // The metadata JSON beside it carries the annotations.
    QFile meta(ExportDialog::jsonPathFor(csv));
    QVERIFY(meta.open(QIODevice::ReadOnly));
    QVERIFY(meta.readAll().contains("stop, then go"));

    // PDF with the window's own exporter (report/, the same report as `strapdown export --pdf`).
    d = w.makeExportDialog();
    d->setVisibleRangeOnly(true);
    d->setFormat(ExportDialog::Format::Pdf);
    d->setPath(dir_.path() + QStringLiteral("/real.pdf"));
    w.exportFromDialog(*d);
    delete d;
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, kWait_ms);
    QVERIFY2(done[1][0].toBool(), qPrintable(done[1][1].toString()));
    QFile pdf(dir_.path() + QStringLiteral("/real.pdf"));
    QVERIFY(pdf.open(QIODevice::ReadOnly));
    const QByteArray pdf_bytes = pdf.readAll();
    QVERIFY(pdf_bytes.startsWith("%PDF-"));
    QVERIFY2(pdf_bytes.size() > 20000, qPrintable(QString::number(pdf_bytes.size())));  // pages of plots

    // A swapped exporter gets the same request as the CSV export.
    QString pdf_seen;
    double from_seen = 0.0;
    w.setPdfExporter([&](const PdfExportRequest& r, QString&) {
      pdf_seen = r.pdf_path;
      from_seen = r.run.from_s;
      return true;
    });
    d = w.makeExportDialog();
    d->setVisibleRangeOnly(true);
    d->setFormat(ExportDialog::Format::Pdf);
    d->setPath(dir_.path() + QStringLiteral("/report.pdf"));
    w.exportFromDialog(*d);
    delete d;
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 3, kWait_ms);
    QCOMPARE(pdf_seen, dir_.path() + QStringLiteral("/report.pdf"));
    QCOMPARE(from_seen, 4.0);
  }

  void liveCaptureFreezeAndRerunOnTheEmulator() {
    MainWindow w(false);
    w.setRunsFolder(dir_.path() + QStringLiteral("/runs"));
    w.setCliPath(QStringLiteral(STRAPDOWN_CLI_PATH));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.openFile(file_);
    QVERIFY(test_ui::waitRun(w, 0));
    QTest::mouseClick(w.sourcePanel()->emulatorButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(w.source() == MainWindow::Source::Serial && w.session()->job() > MainWindow::kLiveJobBase,
                             kWait_ms);

    // Live capture of 200 still samples from now (the file's level rest lasts 8 s).
    CalibratePanel* c = w.calibratePanel();
    c->setMode(CalibratePanel::Mode::Live);
    c->samplesBox()->setValue(200);
    QTest::mouseClick(c->captureButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(c->capture().has_value(), kWait_ms);
    // The file's rest: zero rates, f = (0, 0, -9.79) m/s^2, uniform noise of width 2e-3 rad/s and 0.02
    // m/s^2 plus the DMU's counts (0.0046 deg/s, 0.9 mm/s^2): 4 sigma / sqrt(200).
    const double q_g = units::degToRad(100.0 * 1.5 / 32768.0), q_a = 2.0 * 1.5 / 32768.0 * 9.80665;
    const double tol_g = 4.0 * std::sqrt(2e-3 * 2e-3 / 12.0 + q_g * q_g / 12.0) / std::sqrt(200.0);
    const double tol_a = 4.0 * std::sqrt(0.02 * 0.02 / 12.0 + q_a * q_a / 12.0) / std::sqrt(200.0);
    const BiasCaptureResult& r = c->capture()->result;
    QCOMPARE(r.samples, std::size_t{200});
    for (int i = 0; i < 3; ++i) QVERIFY2(std::abs(r.gyro_mean_rad_s(i)) < tol_g, qPrintable(QString::number(r.gyro_mean_rad_s(i))));
    QVERIFY(std::abs(r.accel_mean_m_s2.x()) < tol_a && std::abs(r.accel_mean_m_s2.y()) < tol_a);
    QVERIFY2(std::abs(r.accel_mean_m_s2.z() + 9.79) < tol_a, qPrintable(QString::number(r.accel_mean_m_s2.z())));

    // Freeze (F): the view stops, data keeps arriving; unfreezing catches up.
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QTest::keyClick(&w, Qt::Key_F);
    QVERIFY(w.frozen());
    w.refreshPlots();
    const double view_end = w.timeAxis()->end();
    const std::size_t n_frozen = w.session()->raw().size();
    QTest::qWait(600);
    QVERIFY(w.session()->raw().size() > n_frozen + 60);  // ~124 samples in 0.6 s at 207 Hz
    QCOMPARE(w.timeAxis()->end(), view_end);
    QTest::keyClick(&w, Qt::Key_F);
    QVERIFY(!w.frozen());
    QVERIFY(w.timeAxis()->end() > view_end);
    QCOMPARE(w.timeAxis()->end(), w.session()->endTime());

    // A settings change mid-session re-runs the samples so far with it and follows the stream.
    const std::size_t before = w.session()->raw().size();
    w.panel()->multiplierBox()->setValue(40.0);
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->job() < MainWindow::kLiveJobBase && !w.session()->nav().empty() &&
                                 w.session()->nav().channel(SessionModel::kThreshold).back() == 40.0f &&
                                 w.session()->raw().size() > before + 100,
                             kWait_ms);
    QCOMPARE(w.source(), MainWindow::Source::Serial);  // the device session never stopped
    QCOMPARE(w.sourcePanel()->stateText(), QStringLiteral("live"));
    // From the first sample of the session: the re-run's history starts where the live one did.
    QVERIFY(w.session()->raw().time().front() <= w.sessionSamples().front().time_s + 1e-9);

    QTest::mouseClick(w.sourcePanel()->disconnectButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->complete(), kWait_ms);
    // Every sample was recorded, also while frozen and during the re-run.
    const sd::RunInfo info = sd::inspectRun(w.lastRunFolder().toStdString());
    QCOMPARE(QString::fromStdString(info.state), QStringLiteral("closed"));
    QCOMPARE(info.samples_in_metadata, static_cast<std::uint64_t>(w.sessionSamples().size()));
    QCOMPARE(w.session()->raw().size(), w.sessionSamples().size());
    QTRY_VERIFY_WITH_TIMEOUT(!w.emulatorRunning(), kWait_ms);
  }

  void fixedPerAxisThresholdsMoveTheDetector() {
    MainWindow w(false);
    w.show();
    // The start attitude given (not levelled): the still start then has a verdict at every sample with
    // fixed thresholds (levelling holds the detector until the rest has been checked for motion).
    w.panel()->setInitialAttitude(0.0, 0.0, 0.0);
    w.openFile(file_);
    QVERIFY(test_ui::waitRun(w, 0));
    const History& nav = w.session()->nav();
    QCOMPARE(nav.channel(SessionModel::kThreshold).back(), 2.45f);  // multiplier x rest variance
    quint64 job = w.session()->job();
    w.panel()->setThresholdsFromRest(false);
    QVERIFY(test_ui::waitRun(w, job));
    QVERIFY(!w.lastRunOptions()->detector_from_rest);
    // Fixed: statistic = max over axes of window variance / threshold, against 1.
    QCOMPARE(nav.channel(SessionModel::kThreshold).back(), 1.0f);
    const std::size_t k = nav.nearest(4.0);  // in the rest
    const float stat = nav.channel(SessionModel::kStatistic)[k];
    // Halving every threshold doubles the statistic (same window variances).
    job = w.session()->job();
    for (const char* name : {"var_gx", "var_gy", "var_gz", "var_ax", "var_ay", "var_az"}) {
      QLineEdit* e = w.panel()->field(QString::fromLatin1(name));
      e->setText(QString::number(e->text().toDouble() / 2.0, 'g', 12));
    }
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->complete() && w.session()->job() > job &&
                                 w.lastRunOptions()->detector.accel_ref_var_m2_s4.z() == 0.005,
                             kWait_ms);
    QVERIFY2(std::abs(nav.channel(SessionModel::kStatistic)[k] / stat - 2.0f) < 1e-4f,
             qPrintable(QString::number(nav.channel(SessionModel::kStatistic)[k] / stat)));
  }

  // Issue 20: the window offers the command line's motion profiles; the foot's sets the detector (a
  // GLRT on 20 ms, no look-ahead, no ZARU), the fields the cart uses go grey, and the run follows.
  void footProfileSetsTheDetectorAsTheCommandLineDoes() {
    MainWindow w(false);
    w.show();
    w.openFile(file_);
    QVERIFY(test_ui::waitRun(w, 0));
    QCOMPARE(w.lastRunOptions()->profile_name, std::string("cart"));
    const int cart_kind = w.panel()->detectorBox()->currentData().toInt();
    const quint64 job = w.session()->job();
    w.panel()->setProfile(MotionProfile::Foot);
    QVERIFY(test_ui::waitRun(w, job));
    const PipelineOptions& o = *w.lastRunOptions();
    PipelineOptions foot;
    applyMotionProfile(MotionProfile::Foot, foot);
    QCOMPARE(o.profile_name, std::string("foot"));
    QVERIFY(o.detector.kind == DetectorKind::Glrt);
    QCOMPARE(o.detector.window_s, foot.detector.window_s);
    QCOMPARE(o.residual_detector, false);
    QCOMPARE(o.zupt_lookahead_s, 0.0);
    QCOMPARE(o.aiding_options.zaru_after_s, foot::kStanding_s);
    QVERIFY(!w.panel()->detectorBox()->isEnabled());
    QVERIFY(!w.panel()->field(QStringLiteral("var_gx"))->isEnabled());
    // The greyed box names the detector that runs, and the live false-alarm field is that detector's.
    QCOMPARE(w.panel()->detectorBox()->currentData().toInt(), static_cast<int>(DetectorKind::Glrt));
    QCOMPARE(o.detector.false_alarm, foot.detector.false_alarm);
    const quint64 foot_job = w.session()->job();
    w.panel()->field(QStringLiteral("false_alarm"))->setText(QStringLiteral("1e-05"));
    QVERIFY(test_ui::waitRun(w, foot_job));
    QCOMPARE(w.lastRunOptions()->detector.false_alarm, 1e-5);
    w.panel()->setProfile(MotionProfile::Cart);
    QVERIFY(w.panel()->detectorBox()->isEnabled());
    QCOMPARE(w.panel()->detectorBox()->currentData().toInt(), cart_kind);  // the operator's choice is back
  }

  void helpListsEveryShortcutAndErrorsOnce() {
    MainWindow w(false);
    w.show();
    QStringList keys;
    for (const ShortcutHelp& s : shortcutHelp()) keys << s.keys;
    int checked = 0;
    for (const QAction* a : w.findChildren<QAction*>()) {
      if (a->shortcut().isEmpty()) continue;
      ++checked;
      const QString k = a->shortcut().toString(QKeySequence::PortableText);
      QVERIFY2(keys.contains(k), qPrintable(QStringLiteral("%1 (%2) missing from the help").arg(k, a->text())));
    }
    QVERIFY(checked >= 15);
    for (QAction* a : w.findChildren<QAction*>())
      if (a->shortcut() == QKeySequence(QKeySequence::HelpContents)) a->trigger();
    auto* dialog = w.findChild<QDialog*>(QStringLiteral("ShortcutsDialog"));
    QVERIFY(dialog && dialog->isVisible());
    QVERIFY(dialog->findChild<QLabel*>(QStringLiteral("ShortcutsText"))->text().contains(QStringLiteral("freeze")));

    // A capture from the live stream without a session: one clear line in the log, however often.
    const int before = w.problemList()->count();
    w.calibratePanel()->setMode(CalibratePanel::Mode::Live);
    QTest::mouseClick(w.calibratePanel()->captureButton(), Qt::LeftButton);
    QTest::mouseClick(w.calibratePanel()->captureButton(), Qt::LeftButton);
    QCOMPARE(w.problemList()->count(), before + 1);
    QVERIFY(w.problemList()->item(before)->text().contains(QStringLiteral("no live session")));
  }
};

QTEST_MAIN(PanelsTest)
#include "test_panels.moc"
