// The operator's window driven through its real widgets, offscreen: load a generated recording,
// enter angles, change a threshold, annotate, export, screenshot.
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineEdit>
#include <QListWidget>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"
#include "ui/annotation_model.hpp"
#include "ui/main_window.hpp"
#include "ui/plot/time_plot.hpp"
#include "ui/run_export.hpp"
#include "ui/screenshot.hpp"
#include "ui/session_model.hpp"
#include "ui/settings_panel.hpp"
#include "tests/ui/ui_fixture.hpp"

using namespace sd;
using namespace sd::ui;

namespace {
constexpr int kRunTimeout_ms = test_ui::kWait_ms;
using test_ui::waitRun;
}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString file_;

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    file_ = test_ui::writeCartRecording(dir_.path(), true);
  }

  void loadsAndReportsProblemsOnce() {
    MainWindow w(false);
    w.show();
    w.openFile(file_);
    QVERIFY(waitRun(w, 0));
    // One output per sample plus the initial state; raw rates one per sample.
    QCOMPARE(w.session()->raw().size(), std::size_t{4000});
    QCOMPARE(w.session()->nav().size(), std::size_t{4001});
    QCOMPARE(w.session()->info().rejected, quint64{1});
    QCOMPARE(w.problemList()->count(), 1);
    QVERIFY(w.problemList()->item(0)->text().contains(QStringLiteral(":102")));
    QVERIFY(w.statusText().contains(QStringLiteral("4000 samples")));
    QVERIFY(w.statusText().contains(QStringLiteral("1 rejected")));
    // A re-run of the same file does not list the problem again.
    const quint64 job = w.session()->job();
    w.rerun();
    QVERIFY(waitRun(w, job));
    QCOMPARE(w.problemList()->count(), 1);
  }

  void enteredAnglesReachTheEngine() {
    MainWindow w(false);
    w.show();
    w.openFile(file_);
    QVERIFY(waitRun(w, 0));
    const quint64 job = w.session()->job();
    SettingsPanel* p = w.panel();
    for (auto [name, text] : {std::pair{"roll", "2.5"}, std::pair{"pitch", "-1.25"}, std::pair{"yaw", "345"}}) {
      QLineEdit* e = p->field(QString::fromLatin1(name));
      e->selectAll();
      QTest::keyClicks(e, QString::fromLatin1(text));
    }
    // Typing produced several edits; the debounce turns them into runs, the last with all three.
    QVERIFY(QTest::qWaitFor([&] {
      return w.session()->complete() && w.session()->job() > job && w.lastRunOptions() &&
             std::abs(units::radToDeg(eulerFromDcm(w.lastRunOptions()->initial.C_n_b).yaw_rad) + 15.0) < 1e-9;
    }, kRunTimeout_ms));
    const EulerAngles e = eulerFromDcm(w.lastRunOptions()->initial.C_n_b);
    // Exact up to the DCM round trip (1e-12 rad).
    QVERIFY(std::abs(units::radToDeg(e.roll_rad) - 2.5) < 1e-9);
    QVERIFY(std::abs(units::radToDeg(e.pitch_rad) + 1.25) < 1e-9);
    // The plotted first attitude is the entered one (float storage: 1e-4 deg), yaw in [0, 360).
    const History& nav = w.session()->nav();
    QVERIFY(std::abs(nav.channel(SessionModel::kRoll)[0] - 2.5f) < 1e-4f);
    QVERIFY(std::abs(nav.channel(SessionModel::kPitch)[0] + 1.25f) < 1e-4f);
    QVERIFY(std::abs(nav.channel(SessionModel::kYaw)[0] - 345.0f) < 1e-3f);

    // Out of range pitch: no run, and the panel says why.
    const quint64 before = w.session()->job();
    p->field(QStringLiteral("pitch"))->setText(QStringLiteral("95"));
    QVERIFY(!p->options());
    QVERIFY(p->invalidReason().contains(QStringLiteral("pitch")));
    QTest::qWait(400);
    QCOMPARE(w.session()->job(), before);
  }

  void thresholdChangeReprocesses() {
    MainWindow w(false);
    w.show();
    w.openFile(file_);
    QVERIFY(waitRun(w, 0));
    const History& nav = w.session()->nav();
    // The variance detector's threshold is the multiplier (core/calib/stationary_detector.hpp).
    QCOMPARE(nav.channel(SessionModel::kThreshold).back(), 2.45f);
    const quint64 job = w.session()->job();
    QSignalSpy finished(&w, &MainWindow::runFinished);
    w.panel()->multiplierBox()->setValue(40.0);
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->complete() && w.session()->job() > job, kRunTimeout_ms);
    QCOMPARE(nav.channel(SessionModel::kThreshold).back(), 40.0f);
    QCOMPARE(finished.count(), 1);

    // Two re-runs back to back: the first is superseded and never reaches the window.
    finished.clear();
    w.panel()->multiplierBox()->setValue(3.0);
    w.rerun();
    w.panel()->multiplierBox()->setValue(4.0);
    w.rerun();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, kRunTimeout_ms);
    QTest::qWait(200);
    QCOMPARE(finished.count(), 1);
    QCOMPARE(nav.channel(SessionModel::kThreshold).back(), 4.0f);
  }

  void aidingGivesSigmas() {
    MainWindow w(false);
    w.show();
    w.openFile(file_);
    QVERIFY(waitRun(w, 0));
    QVERIFY(std::isnan(w.session()->nav().channel(SessionModel::kSigmaN).back()));
    const quint64 job = w.session()->job();
    w.panel()->setAiding(AidingMode::Zupt);
    QVERIFY(waitRun(w, job));
    const float sigma = w.session()->nav().channel(SessionModel::kSigmaN).back();
    QVERIFY(std::isfinite(sigma) && sigma > 0.0f);
    w.refreshPlots();
    QVERIFY(w.plots()[3]->readoutText().contains(QStringLiteral("1&sigma; ")));
    QVERIFY(!w.plots()[3]->readoutText().contains(QStringLiteral("no aiding")));
  }

  // Issue 20: the sensor axes live in Settings and reach the reader, the run and every export. The
  // recording is forward-right-down; read as "x,-y,-z" the unit is upside down (180 deg about x): the
  // start levels to roll 180 and, the strapdown being frame-independent, the track is the same one.
  void settingsAxesReachTheReaderTheRunAndTheExport() {
    MainWindow w(false);
    w.show();
    w.openFile(file_);
    QVERIFY(waitRun(w, 0));
    const History& nav = w.session()->nav();
    const History& raw = w.session()->raw();
    QVERIFY(std::abs(nav.channel(SessionModel::kRoll)[0]) < 1.0f);
    QVERIFY(raw.channel(SessionModel::kAccelZ)[0] < 0.0f);
    const float n0 = nav.channel(SessionModel::kPosN).back(), e0 = nav.channel(SessionModel::kPosE).back();
    const float fz0 = raw.channel(SessionModel::kAccelZ)[0], gz0 = raw.channel(SessionModel::kGyroZ)[100];
    const quint64 job = w.session()->job();
    QLineEdit* axes = w.panel()->field(QStringLiteral("axes"));
    axes->setText(QStringLiteral("x,-y,-z"));
    QVERIFY(waitRun(w, job));
    QCOMPARE(w.readerOptions().axes, std::string("x,-y,-z"));
    QCOMPARE(raw.channel(SessionModel::kAccelZ)[0], -fz0);
    QCOMPARE(raw.channel(SessionModel::kGyroZ)[100], -gz0);
    QVERIFY(std::abs(std::abs(nav.channel(SessionModel::kRoll)[0]) - 180.0f) < 1.0f);
    // Same track to float storage (1e-6 relative) plus the levelling's round-off over 20 s.
    QVERIFY2(std::abs(nav.channel(SessionModel::kPosN).back() - n0) < 1e-3f &&
                 std::abs(nav.channel(SessionModel::kPosE).back() - e0) < 1e-3f,
             qPrintable(QStringLiteral("%1 %2 vs %3 %4").arg(nav.channel(SessionModel::kPosN).back())
                            .arg(nav.channel(SessionModel::kPosE).back()).arg(n0).arg(e0)));
    // Both export files say which axes the gyro and accel columns are in.
    const RunExportRequest r = w.exportRequest(false, dir_.path() + QStringLiteral("/axes.csv"), true);
    const RunExportResult res = exportRun(r);
    QVERIFY2(res.ok, qPrintable(res.error));
    QFile csv(r.csv_path), json(r.json_path);
    QVERIFY(csv.open(QIODevice::ReadOnly) && json.open(QIODevice::ReadOnly));
    QVERIFY(csv.readAll().contains("settings.axes = x,-y,-z"));
    const QJsonObject settings = QJsonDocument::fromJson(json.readAll()).object().value(QStringLiteral("settings")).toObject();
    QCOMPARE(settings.value(QStringLiteral("axes")).toString(), QStringLiteral("x,-y,-z"));
  }

  void annotateEditExport() {
    MainWindow w(false);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.openFile(file_);
    QVERIFY(waitRun(w, 0));
    w.refreshPlots();
    // Hover the first plot at 1/4 of its plot area: the crosshair time is what M marks.
    TimePlot* plot = w.plots()[0];
    const QRectF area = plot->chart()->plotArea();
    QTest::mouseMove(plot->viewport(), QPoint(static_cast<int>(area.left() + 0.25 * area.width()),
                                              static_cast<int>(area.center().y())));
    QTRY_VERIFY(plot->cursorVisible());
    const double t = w.markTime();
    // The time axis spans the data (0 .. 20 s): a quarter across is 5 s, within a pixel.
    const double s_per_px = 20.0 / area.width();
    QVERIFY(std::abs(t - 5.0) < 2 * s_per_px);
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QTest::keyClick(&w, Qt::Key_M);
    QCOMPARE(w.annotations()->rowCount(), 1);
    QCOMPARE(w.annotations()->items()[0].start_s, t);
    QVERIFY(!w.annotations()->items()[0].isRange());
    // A range: R here, R again three quarters across.
    QTest::keyClick(&w, Qt::Key_R);
    QTest::mouseMove(plot->viewport(), QPoint(static_cast<int>(area.left() + 0.75 * area.width()),
                                              static_cast<int>(area.center().y())));
    QTRY_VERIFY(w.markTime() > t + 5.0);
    QTest::keyClick(&w, Qt::Key_R);
    QCOMPARE(w.annotations()->rowCount(), 2);
    const Annotation range = w.annotations()->items()[1];
    QVERIFY(range.isRange());
    QCOMPARE(range.start_s, t);
    QVERIFY(std::abs(range.end_s - 15.0) < 2 * s_per_px);
    // Edit label and category as the list does.
    AnnotationModel* m = w.annotations();
    QVERIFY(m->setData(m->index(0, AnnotationModel::kLabel), QStringLiteral("start push"), Qt::EditRole));
    QVERIFY(m->setData(m->index(1, AnnotationModel::kCategory), QStringLiteral("motion"), Qt::EditRole));
    // End before start is refused.
    QVERIFY(!m->setData(m->index(1, AnnotationModel::kEnd), range.start_s - 1.0, Qt::EditRole));

    const QString out = dir_.path() + QStringLiteral("/notes.json");
    QString error;
    QVERIFY2(w.exportAnnotations(out, error), qPrintable(error));
    QFile f(out);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QJsonArray list = QJsonDocument::fromJson(f.readAll()).object().value(QStringLiteral("annotations")).toArray();
    QCOMPARE(list.size(), 2);
    QCOMPARE(list[0].toObject().value(QStringLiteral("label")).toString(), QStringLiteral("start push"));
    QCOMPARE(list[0].toObject().value(QStringLiteral("start_s")).toDouble(), t);
    QCOMPARE(list[1].toObject().value(QStringLiteral("category")).toString(), QStringLiteral("motion"));
    QCOMPARE(list[1].toObject().value(QStringLiteral("end_s")).toDouble(), range.end_s);
  }

  void screenshotWritesPng() {
    MainWindow w(false);
    w.resize(1200, 800);
    w.show();
    w.setDataLimit(10.0);
    const QString out = dir_.path() + QStringLiteral("/shot.png");
    ScreenshotJob job(&w, file_, out);
    QSignalSpy done(&job, &ScreenshotJob::done);
    job.start();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, kRunTimeout_ms);
    QCOMPARE(done[0][0].toInt(), 0);
    const QImage image(out);
    QCOMPARE(image.size(), w.size());
    // Only the first 10 s were processed (--at).
    QVERIFY(w.session()->endTime() <= 10.0 + 1e-9);
    QVERIFY(w.session()->endTime() > 9.9);

    MainWindow bad(false);
    ScreenshotJob missing(&bad, dir_.path() + QStringLiteral("/nothing.txt"), out);
    QSignalSpy failed(&missing, &ScreenshotJob::done);
    missing.start();
    QTRY_COMPARE_WITH_TIMEOUT(failed.count(), 1, kRunTimeout_ms);
    QCOMPARE(failed[0][0].toInt(), 1);
  }
};

QTEST_MAIN(MainWindowTest)
#include "test_main_window.moc"
