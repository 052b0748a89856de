// The Source dock driven through its real widgets, offscreen: connect to a DMU on a pseudo-terminal
// (tests/live/pty_device.hpp) and to the real `strapdown emulate`, see samples reach the SessionModel
// and the run folder; replay a recording with pause and seek.
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QSpinBox>
#include <QUdpSocket>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "core/io/dmu_protocol.hpp"
#include "core/io/run_format.hpp"
#include "core/live/live_controller.hpp"
#include "tests/live/pty_device.hpp"
#include "ui/main_window.hpp"
#include "ui/session_model.hpp"
#include "ui/settings_panel.hpp"
#include "ui/source_panel.hpp"
#include "tests/ui/ui_fixture.hpp"

using namespace sd;
using namespace sd::ui;

using test_ui::kWait_ms;

class SourceTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString file_;

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    file_ = test_ui::writeCartRecording(dir_.path());
  }

  void ptyDeviceStreamsIntoTheModelAndRecords() {
    const std::string link = (dir_.path() + QStringLiteral("/dmu-link")).toStdString();
    test::PtyDevice dev(link);
    QVERIFY(dev.plug());
    const QString runs = dir_.path() + QStringLiteral("/runs");
    {
      MainWindow w(false);
      w.setRunsFolder(runs);
      w.show();
      SourcePanel* sp = w.sourcePanel();
      QCOMPARE(sp->stateText(), QStringLiteral("idle"));
      sp->pathEdit()->setText(QString::fromStdString(link));
      QTest::mouseClick(sp->connectButton(), Qt::LeftButton);
      QCOMPARE(w.source(), MainWindow::Source::Serial);
      // One second of the device's 207 Hz stream.
      QTRY_VERIFY_WITH_TIMEOUT(w.session()->raw().size() >= 207, kWait_ms);
      QCOMPARE(sp->stateText(), QStringLiteral("live"));
      QCOMPARE(w.stateChipText(), QStringLiteral("live"));  // the status bar's copy, always visible
      QVERIFY(w.session()->job() > MainWindow::kLiveJobBase);
      QCOMPARE(w.lastHealth().nominal_rate_hz, 207.0);
      QCOMPARE(w.lastHealth().checksum_failures, quint64{0});
      QCOMPARE(w.lastHealth().lost_packets, quint64{0});
      QVERIFY(sp->healthLabel()->text().contains(QStringLiteral("207 Hz")));
      // The plotted rates are the device's counts scaled by the range (value = raw * range * 1.5 / 2^15),
      // in packet order; float storage: 1e-4 deg/s at these magnitudes (< 10 deg/s).
      const auto sent = dev.sent();
      const History& raw = w.session()->raw();
      QVERIFY(sent.size() >= raw.size());
      for (std::size_t k = 0; k < raw.size(); k += 37) {
        const double expect = dmu::rateDegS(sent[k].rate[0], 100.0);
        const double got = static_cast<double>(raw.channel(SessionModel::kGyroX)[k]);
        QVERIFY2(std::abs(got - expect) < 1e-4,
                 qPrintable(QStringLiteral("sample %1: %2 vs %3").arg(k).arg(got).arg(expect)));
      }
      // The solution follows the samples (outputs may lag by the ZUPT look-ahead, never lead).
      QVERIFY(!w.session()->nav().empty());
      QVERIFY(w.session()->nav().time().back() <= raw.time().back() + 1e-9);
      // The device's axes were fixed at Connect: the Settings field says so instead of taking edits
      // that could not reach the samples.
      QLineEdit* axes = w.panel()->field(QStringLiteral("axes"));
      QVERIFY(!axes->isEnabled());
      QVERIFY(axes->toolTip().contains(QStringLiteral("Disconnect")));

      QTest::mouseClick(sp->disconnectButton(), Qt::LeftButton);
      QTRY_VERIFY_WITH_TIMEOUT(w.session()->complete(), kWait_ms);
      QCOMPARE(sp->stateText(), QStringLiteral("idle"));
      QCOMPARE(w.source(), MainWindow::Source::Offline);
      QVERIFY(axes->isEnabled());
      // The run folder holds every sample the window showed, and is closed.
      const QString run = w.lastRunFolder();
      QVERIFY(run.startsWith(runs));
      const sd::RunInfo info = sd::inspectRun(run.toStdString());
      QCOMPARE(QString::fromStdString(info.state), QStringLiteral("closed"));
      QCOMPARE(info.samples_in_metadata, static_cast<std::uint64_t>(w.session()->raw().size()));
    }
    dev.unplug();
  }

  // Issue 17: the text protocol through the panel's own fields: UDP, the operator's columns and the
  // sample rate, with the Settings' sensor axes (a z-up sensor: body z = -sensor z), exactly as a file
  // would be read.
  void textOverUdpUsesTheOperatorsMappingAndAxes() {
    QUdpSocket probe;  // a free local port
    QVERIFY(probe.bind(QHostAddress::LocalHost, 0));
    const quint16 port = probe.localPort();
    probe.close();
    MainWindow w(false);
    w.setRunsFolder(dir_.path() + QStringLiteral("/runs-udp"));
    w.show();
    SourcePanel* sp = w.sourcePanel();
    sp->protocolBox()->setCurrentIndex(sp->protocolBox()->findData(QStringLiteral("text")));
    sp->linkBox()->setCurrentIndex(1);
    QVERIFY(sp->udpPortBox()->isVisibleTo(sp));
    sp->udpPortBox()->setValue(port);
    sp->columnsEdit()->setText(QStringLiteral("gx [deg/s],gy [deg/s],gz [deg/s],ax [g],ay [g],az [g]"));
    sp->sampleRateBox()->setValue(100.0);
    // A reflection is refused where it was typed, in the window's words, and Connect does not start.
    QLineEdit* axes = w.panel()->field(QStringLiteral("axes"));
    axes->setText(QStringLiteral("x,y,-z"));
    QVERIFY(axes->property("invalid").toBool());
    QVERIFY(axes->toolTip().contains(QStringLiteral("reflection")));
    QVERIFY(!axes->toolTip().contains(QStringLiteral("--")));
    QVERIFY(!w.panel()->invalidReason().contains(QStringLiteral("--")));
    QTest::mouseClick(sp->connectButton(), Qt::LeftButton);
    QCOMPARE(w.source(), MainWindow::Source::Offline);
    axes->setText(QStringLiteral("x,-y,-z"));
    QVERIFY(!axes->property("invalid").toBool());
    QTest::mouseClick(sp->connectButton(), Qt::LeftButton);
    QCOMPARE(w.source(), MainWindow::Source::Serial);
    QUdpSocket device;
    // 1 deg/s about sensor y, gravity on sensor +z (z up): body y rate -1 deg/s, body z accel -1 g.
    for (int k = 0; k < 300 && w.session()->raw().size() < 150; ++k) {
      const QByteArray line("0.0,1.0,0.0,0.0,0.0,1.0\n");
      device.writeDatagram(line, QHostAddress::LocalHost, port);
      QTest::qWait(5);
    }
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->raw().size() >= 150, kWait_ms);
    const History& raw = w.session()->raw();
    QVERIFY(std::abs(static_cast<double>(raw.channel(SessionModel::kGyroY)[10]) + 1.0) < 1e-5);
    QVERIFY(std::abs(static_cast<double>(raw.channel(SessionModel::kAccelZ)[10]) + 9.80665) < 1e-5);
    QVERIFY(std::abs(raw.time()[11] - raw.time()[10] - 0.01) < 1e-9);  // timed by the sample rate
    QTest::mouseClick(sp->disconnectButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->complete(), kWait_ms);
  }

  void emulatorButtonConnectsToStrapdownEmulate() {
    MainWindow w(false);
    w.setRunsFolder(dir_.path() + QStringLiteral("/runs-emu"));
    w.setCliPath(QStringLiteral(STRAPDOWN_CLI_PATH));
    w.show();
    w.openFile(file_);
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->complete(), kWait_ms);
    QTest::mouseClick(w.sourcePanel()->emulatorButton(), Qt::LeftButton);
    // The live run's own samples (the model holds the file's until the first live batch arrives).
    QTRY_VERIFY_WITH_TIMEOUT(w.source() == MainWindow::Source::Serial && w.session()->job() > MainWindow::kLiveJobBase &&
                                 w.session()->raw().size() >= 100,
                             kWait_ms);
    QCOMPARE(w.sourcePanel()->stateText(), QStringLiteral("live"));
    QVERIFY(w.sourcePanel()->pathEdit()->text().startsWith(QStringLiteral("/dev/")));
    // The file's level rest reads f_b = (0, 0, -g): g = 9.79 m/s^2, noise +-0.01 m/s^2, one count of
    // the 2 g accelerometer is 2 * 1.5 / 2^15 g = 0.9 mm/s^2.
    const auto& az = w.session()->raw().channel(SessionModel::kAccelZ);
    for (std::size_t k = 0; k < 100; ++k) {
      const double a = static_cast<double>(az[k]);
      QVERIFY2(std::abs(a + 9.79) < 0.02, qPrintable(QString::number(a)));
    }
    // Disconnect ends the session and, shortly after, the emulator process.
    QTest::mouseClick(w.sourcePanel()->disconnectButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->complete(), kWait_ms);
    QTRY_VERIFY_WITH_TIMEOUT(!w.emulatorRunning(), kWait_ms);
  }

  void replayPausesAndSeeks() {
    MainWindow w(false);
    w.show();
    w.openFile(file_);
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->complete(), kWait_ms);
    // The offline solution, for the identity check after the seek.
    const History offline = w.session()->nav();
    SourcePanel* sp = w.sourcePanel();
    sp->speedBox()->setCurrentIndex(0);  // 1x
    QTest::mouseClick(sp->playButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->job() > MainWindow::kLiveJobBase && w.session()->raw().size() > 40,
                             kWait_ms);
    QCOMPARE(sp->stateText(), QStringLiteral("replay"));
    QTest::mouseClick(sp->pauseButton(), Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(sp->stateText(), QStringLiteral("replay paused"), kWait_ms);
    QTest::qWait(100);  // a batch already in flight may still land
    const double paused_at = w.session()->endTime();
    QVERIFY(paused_at < 10.0);  // 1x: a few hundred ms in, not the whole file
    QTest::qWait(500);          // 100 samples at 200 Hz if it were still running
    QCOMPARE(w.session()->endTime(), paused_at);

    // Seek with the slider to 3/4 of the span [0.005, 20] s: 15.00125 s.
    const quint64 job = w.session()->job();
    const double target = 0.005 + (20.0 - 0.005) * 0.75;
    sp->seekSlider()->setValue(750);
    // Data up to the target, within one sample period (5 ms), and still paused there.
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->job() > job && std::abs(w.session()->endTime() - target) < 0.005,
                             kWait_ms);
    QCOMPARE(sp->stateText(), QStringLiteral("replay paused"));
    QTest::qWait(300);
    QVERIFY(std::abs(w.session()->endTime() - target) < 0.005);
    // The seek restarts from a checkpoint at or before the target: the solution there is the same
    // as the uninterrupted offline run's (same Pipeline, same samples; float storage).
    const History& nav = w.session()->nav();
    QVERIFY(!nav.empty());
    QVERIFY(w.session()->startTime() <= target);
    const std::size_t i = nav.size() - 1, j = offline.nearest(nav.time()[i]);
    QCOMPARE(offline.time()[j], nav.time()[i]);
    for (int c : {SessionModel::kVelN, SessionModel::kPosN, SessionModel::kRoll})
      QVERIFY2(std::abs(offline.channel(c)[j] - nav.channel(c)[i]) < 1e-4f,
               qPrintable(QStringLiteral("channel %1").arg(c)));

    // Play resumes from there at the chosen pace.
    sp->speedBox()->setCurrentIndex(4);  // max
    QTest::mouseClick(sp->playButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(w.session()->complete(), kWait_ms);
    QVERIFY(std::abs(w.session()->endTime() - 20.0) < 0.005);
    // The end of the file is shown as such, in the dock and in the status bar.
    QTRY_COMPARE_WITH_TIMEOUT(sp->stateText(), QStringLiteral("replay finished"), kWait_ms);
    QCOMPARE(w.stateChipText(), QStringLiteral("replay finished"));
    QVERIFY(w.replayFinished());
    QVERIFY(w.statusText().contains(QStringLiteral("replay finished")));

    // New sensor axes mean new samples: the replay (read with the old ones) gives way to the whole
    // file re-read with the new ones.
    const quint64 replay_job = w.session()->job();
    w.panel()->field(QStringLiteral("axes"))->setText(QStringLiteral("x,-y,-z"));
    QTRY_VERIFY_WITH_TIMEOUT(w.source() == MainWindow::Source::Offline && w.session()->complete() &&
                                 w.session()->job() != replay_job && w.session()->job() < MainWindow::kLiveJobBase,
                             kWait_ms);
    QVERIFY(w.session()->raw().channel(SessionModel::kAccelZ)[0] > 0.0f);  // the file's -g on z, turned
    QVERIFY(std::abs(w.session()->endTime() - 20.0) < 0.005);
  }
};

QTEST_MAIN(SourceTest)
#include "test_source.moc"
