// The Calibrate dock and the Level / Gyrocompass buttons driven through their real widgets, offscreen,
// on simulated recordings (core/sim) whose biases and attitude are known.
#include <QCheckBox>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "core/io/sample_writer.hpp"
#include "core/nav/units.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/scenarios.hpp"
#include "core/sim/simulate.hpp"
#include "tests/ui/ui_fixture.hpp"
#include "ui/calibrate_panel.hpp"
#include "ui/main_window.hpp"
#include "ui/settings_panel.hpp"

using namespace sd;
using namespace sd::ui;

namespace {
constexpr double kRate_hz = 207.0;
const Eigen::Vector3d kGyroBias_rad_s = Eigen::Vector3d(0.5, -0.3, 0.2) * units::kRadPerDeg;
const Eigen::Vector3d kAccelBias_m_s2(0.05, -0.03, 0.02);

// IMU300CC-grade noise and quantisation with a known fixed bias and nothing else (no turn-on bias,
// drift, scale factor, misalignment or temperature term), so the truth of a capture is exactly the bias.
sim::ImuErrorModel knownBiasModel(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias) {
  sim::ImuErrorModel m = *sim::imuPreset("imu300cc");
  for (sim::SensorErrors* e : {&m.gyro, &m.accel}) {
    e->turn_on_sigma.setZero();
    e->instability_sigma.setZero();
    e->scale_factor.setZero();
    e->misalignment.setZero();
    e->temp_coefficient.setZero();
  }
  m.gyro.bias = gyro_bias;
  m.accel.bias = accel_bias;
  return m;
}

QString writeSim(const QString& path, const sim::Scenario& sc, const sim::ImuErrorModel& model) {
  WriterOptions wo;
  std::string err;
  auto writer = openWriter(path.toStdString(), wo, err);
  if (!writer) return QString::fromStdString(err);
  sim::Simulator simulator(sc, model, 7);
  sim::SimSample s;
  while (simulator.next(s)) writer->write(s.imu);
  return writer->close() ? QString() : QString::fromStdString(writer->error());
}

const sim::ScenarioOptions kPlace;  // 40.752169 N, 89.672332 W, 250 m

void enterPlace(SettingsPanel* p) {
  p->setInitialPosition(units::radToDeg(kPlace.origin.lat_rad), units::radToDeg(kPlace.origin.lon_rad),
                        kPlace.origin.height_m);
}
}  // namespace

class CalibrateTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString yaw360_, tilted_;
  sim::ImuErrorModel model_ = knownBiasModel(kGyroBias_rad_s, kAccelBias_m_s2);
  const EulerAngles tilt_{units::degToRad(3.0), units::degToRad(-2.0), units::degToRad(30.0)};

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    // yaw360: 10 s rest, 360 deg yaw on the spot in 8 s, 10 s rest.
    std::string err;
    const auto sc = sim::makeScenario("yaw360", kPlace, err);
    QVERIFY2(sc, err.c_str());
    yaw360_ = dir_.path() + QStringLiteral("/yaw360.txt");
    QCOMPARE(writeSim(yaw360_, *sc, model_), QString());
    // A still start tilted by roll 3, pitch -2 deg (heading 30 deg), 12 s.
    sim::Scenario tilted{"tilted", "tilted rest", sim::TrajectoryBuilder(kPlace.origin, tilt_).rest(12.0).build()};
    tilted_ = dir_.path() + QStringLiteral("/tilted.txt");
    QCOMPARE(writeSim(tilted_, tilted, model_), QString());
  }

  void captureMatchesKnownBiasThenApplySaveLoad() {
    MainWindow w(false);
    enterPlace(w.panel());
    w.show();
    w.openFile(yaw360_);
    QVERIFY(test_ui::waitRun(w, 0));
    CalibratePanel* c = w.calibratePanel();
    c->setMode(CalibratePanel::Mode::FirstStill);
    c->samplesBox()->setValue(1000);
    QTest::mouseClick(c->captureButton(), Qt::LeftButton);
    QVERIFY2(c->capture().has_value(), qPrintable(c->message()));
    QCOMPARE(c->progressBar()->value(), c->progressBar()->maximum());
    const CaptureFile& f = *c->capture();
    QCOMPARE(f.result.samples, std::size_t{1000});
    // Tolerance 4 sigma / sqrt(N): sigma the per-sample noise of the model (white noise and the
    // quantisation step / sqrt(12)), N = 1000 still samples; 0.068 deg/s and 4.6 mm/s^2 here, well
    // below the biases themselves (0.2 .. 0.5 deg/s, 20 .. 50 mm/s^2).
    const sim::NoiseDensities nd = sim::noiseDensities(model_);
    const Eigen::Vector3d tol_g = 4.0 * nd.gyroSampleSigma_rad_s(kRate_hz) / std::sqrt(1000.0);
    const Eigen::Vector3d tol_a = 4.0 * nd.accelSampleSigma_m_s2(kRate_hz) / std::sqrt(1000.0);
    for (int i = 0; i < 3; ++i) {
      QVERIFY2(std::abs(f.biases.gyro_rad_s(i) - kGyroBias_rad_s(i)) < tol_g(i),
               qPrintable(QStringLiteral("gyro %1: %2 vs %3 deg/s").arg(i).arg(units::radToDeg(f.biases.gyro_rad_s(i))).arg(units::radToDeg(kGyroBias_rad_s(i)))));
      QVERIFY2(std::abs(f.biases.accel_m_s2(i) - kAccelBias_m_s2(i)) < tol_a(i),
               qPrintable(QStringLiteral("accel %1: %2 vs %3").arg(i).arg(f.biases.accel_m_s2(i)).arg(kAccelBias_m_s2(i))));
      // The reported standard error is the white-noise sigma / sqrt(N) of the data (within 20 %: the
      // sample sigma of 1000 samples scatters by ~2 %).
      const double se = f.result.gyro_std_error_rad_s(i), expect = tol_g(i) / 4.0;
      QVERIFY2(std::abs(se - expect) < 0.2 * expect, qPrintable(QString::number(se / expect)));
    }
    // The table shows the mean in deg/s (gyro x: bias + earth-rate part, < 0.005 deg/s).
    QVERIFY(std::abs(c->resultTable()->item(0, 0)->text().toDouble() - 0.5) < units::radToDeg(tol_g(0)) + 0.005);
    // The accelerometer bias column is in mg (50 mm/s^2 = 5.1 mg), the mean in m/s^2.
    QCOMPARE(c->resultTable()->item(3, 4)->toolTip(), QStringLiteral("mg"));
    QCOMPARE(c->resultTable()->item(3, 0)->toolTip(), QStringLiteral("m/s^2"));
    QVERIFY(std::abs(c->resultTable()->item(3, 4)->text().toDouble() - kAccelBias_m_s2.x() * 1000.0 / 9.80665) <
            tol_a.x() * 1000.0 / 9.80665);
    // Every axis' window variance was shown against its threshold, and was below it (still).
    for (int i = 0; i < 6; ++i) {
      QVERIFY(!c->varianceTable()->item(i, 0)->text().isEmpty());
      QVERIFY(c->varianceTable()->item(i, 0)->text().toDouble() < c->varianceTable()->item(i, 1)->text().toDouble());
    }

    // Apply (gyro and accelerometer): the re-run's pipeline removes exactly these biases.
    c->applyAccelBox()->setChecked(true);
    const quint64 job = w.session()->job();
    QTest::mouseClick(c->applyButton(), Qt::LeftButton);
    QVERIFY(test_ui::waitRun(w, job));
    QVERIFY(w.lastRunOptions());
    QCOMPARE(w.lastRunOptions()->gyro_bias_rad_s, c->capture()->biases.gyro_rad_s);
    QCOMPARE(w.lastRunOptions()->accel_bias_m_s2, c->capture()->biases.accel_m_s2);
    QVERIFY(w.panel()->findChild<QLabel*>(QStringLiteral("CalibrationLabel"))->text().contains(QStringLiteral("deg/s")));

    // Save (JSON beside the recording by default) and load back: the same numbers.
    QVERIFY(w.defaultCapturePath().startsWith(dir_.path()));
    QString error;
    const QString json = dir_.path() + QStringLiteral("/bias.json"), csv = dir_.path() + QStringLiteral("/bias.csv");
    QVERIFY2(w.saveCapture(json, error), qPrintable(error));
    QVERIFY2(w.saveCapture(csv, error), qPrintable(error));
    QFile table(csv);
    QVERIFY(table.open(QIODevice::ReadOnly));
    QVERIFY(table.readAll().contains("axis,unit,mean,min,max,std_error,variance,bias\ngyro_x,rad/s,"));
    const CaptureBiases saved = c->capture()->biases;
    const std::size_t n = c->capture()->result.samples;
    MainWindow other(false);
    QVERIFY2(other.loadCapture(json, error), qPrintable(error));
    QVERIFY(other.calibratePanel()->capture());
    QCOMPARE(other.calibratePanel()->capture()->biases.gyro_rad_s, saved.gyro_rad_s);  // shortest round trip
    QCOMPARE(other.calibratePanel()->capture()->biases.accel_m_s2, saved.accel_m_s2);
    QCOMPARE(other.calibratePanel()->capture()->result.samples, n);
    QVERIFY(!other.loadCapture(csv, error));  // not JSON: a clear reason, no crash
    QVERIFY(error.contains(csv));
  }

  void motionDuringCaptureAborts() {
    MainWindow w(false);
    enterPlace(w.panel());
    w.show();
    w.openFile(yaw360_);
    QVERIFY(test_ui::waitRun(w, 0));
    CalibratePanel* c = w.calibratePanel();
    // 8..16 s: 2 s still (414 samples), then the turn starts at 10 s, before 1000 still samples.
    c->setMode(CalibratePanel::Mode::Range);
    c->setRange(8.0, 16.0);
    c->samplesBox()->setValue(1000);
    QTest::mouseClick(c->captureButton(), Qt::LeftButton);
    QVERIFY(!c->capturing());
    QVERIFY(!c->capture().has_value());
    QVERIFY2(c->message().contains(QStringLiteral("ABORTED")) && c->message().contains(QStringLiteral("motion")),
             qPrintable(c->message()));
    // The turn is seen within about a second of its start: a minimum-jerk turn's rate grows as t^2, and
    // the z window variance (17 samples) passes its 1 (deg/s)^2 threshold near t = 0.85 s.
    const qsizetype at = c->message().indexOf(QStringLiteral("t = "));
    const double t = c->message().mid(at + 4).section(QLatin1Char(' '), 0, 0).toDouble();
    QVERIFY2(t > 10.0 && t < 11.5, qPrintable(c->message()));
    QVERIFY(c->progressBar()->value() < c->progressBar()->maximum());
    QVERIFY(!c->applyButton()->isEnabled());
    // The first still window of the same file still captures (and Capture is enabled again).
    QVERIFY(c->captureButton()->isEnabled());
    c->setMode(CalibratePanel::Mode::FirstStill);
    QTest::mouseClick(c->captureButton(), Qt::LeftButton);
    QVERIFY(c->capture().has_value());
  }

  // Issue 20: without an attitude entered the window levels roll and pitch from the still start (as
  // `process` without --init-rpy) and says so; typing a roll or pitch makes the attitude the operator's.
  void aTiltedStartIsLevelledUnlessAnAttitudeIsTyped() {
    MainWindow w(false);
    enterPlace(w.panel());
    QVERIFY(w.panel()->levelFromRest());  // the default
    w.panel()->field(QStringLiteral("yaw"))->setText(QStringLiteral("12.5"));
    w.show();
    w.openFile(tilted_);
    QVERIFY(test_ui::waitRun(w, 0));
    QVERIFY(w.lastRunOptions()->level_from_rest);
    const History& nav = w.session()->nav();
    const double n = 5.0 * kRate_hz;  // as in the test below: bias as tilt plus the noise of the mean
    const double tol_deg = units::radToDeg((kAccelBias_m_s2.head<2>().norm() +
                                            4.0 * sim::noiseDensities(model_).accelSampleSigma_m_s2(kRate_hz).x() / std::sqrt(n)) /
                                           9.80);
    const double roll0 = nav.channel(SessionModel::kRoll)[0], pitch0 = nav.channel(SessionModel::kPitch)[0];
    QVERIFY2(std::abs(roll0 - 3.0) < tol_deg, qPrintable(QString::number(roll0)));
    QVERIFY(std::abs(pitch0 + 2.0) < tol_deg);
    QVERIFY(std::abs(static_cast<double>(nav.channel(SessionModel::kYaw)[0]) - 12.5) < 1e-3);  // the operator's heading
    QVERIFY2(w.panel()->alignmentMessage().startsWith(QStringLiteral("levelled from the still start: roll")),
             qPrintable(w.panel()->alignmentMessage()));
    QLineEdit* roll = w.panel()->field(QStringLiteral("roll"));
    roll->selectAll();
    QTest::keyClicks(roll, QStringLiteral("1"));
    QVERIFY(!w.panel()->levelFromRest());
    const quint64 job = w.session()->job();
    QVERIFY(test_ui::waitRun(w, job));
    QVERIFY(!w.lastRunOptions()->level_from_rest);
    QVERIFY(std::abs(static_cast<double>(nav.channel(SessionModel::kRoll)[0]) - 1.0) < 1e-4);
  }

  void levelAndGyrocompassOnTiltedStart() {
    MainWindow w(false);
    enterPlace(w.panel());
    w.panel()->setInitialAttitude(0.0, 0.0, 12.5);
    w.show();
    w.openFile(tilted_);
    QVERIFY(test_ui::waitRun(w, 0));
    QTest::mouseClick(w.panel()->levelButton(), Qt::LeftButton);
    const double roll = w.panel()->field(QStringLiteral("roll"))->text().toDouble();
    const double pitch = w.panel()->field(QStringLiteral("pitch"))->text().toDouble();
    // Levelling error: the horizontal accelerometer bias reads as tilt (b / g) plus the noise of the
    // mean (4 sigma / sqrt(N), N = 5 s x 207 Hz of still start): 0.15 deg here.
    const double n = 5.0 * kRate_hz;
    const double tol_deg = units::radToDeg((kAccelBias_m_s2.head<2>().norm() +
                                            4.0 * sim::noiseDensities(model_).accelSampleSigma_m_s2(kRate_hz).x() / std::sqrt(n)) /
                                           9.80);
    QVERIFY2(std::abs(roll - 3.0) < tol_deg, qPrintable(QStringLiteral("roll %1, tol %2").arg(roll).arg(tol_deg)));
    QVERIFY2(std::abs(pitch + 2.0) < tol_deg, qPrintable(QStringLiteral("pitch %1, tol %2").arg(pitch).arg(tol_deg)));
    QCOMPARE(w.panel()->field(QStringLiteral("yaw"))->text().toDouble(), 12.5);  // levelling keeps the heading
    QVERIFY(w.panel()->alignmentMessage().contains(QStringLiteral("still start")));
    // The filled angles reach the engine (the edit re-runs).
    const quint64 job = w.session()->job();
    QVERIFY2(test_ui::waitRun(w, job), qPrintable(w.statusText() + QStringLiteral(" | ") + w.panel()->invalidReason()));
    QVERIFY(std::abs(units::radToDeg(eulerFromDcm(w.lastRunOptions()->initial.C_n_b).roll_rad) - roll) < 1e-6);

    // Gyrocompass: an IMU300CC-grade gyro (0.54 deg/s a sample, 0.5 deg/s bias) cannot see earth rate:
    // refused with the reason, heading kept, roll and pitch still levelled.
    QTest::mouseClick(w.panel()->gyrocompassButton(), Qt::LeftButton);
    QVERIFY2(w.panel()->alignmentMessage().contains(QStringLiteral("gyrocompass refused")),
             qPrintable(w.panel()->alignmentMessage()));
    QCOMPARE(w.panel()->field(QStringLiteral("yaw"))->text().toDouble(), 12.5);
    QVERIFY(std::abs(w.panel()->field(QStringLiteral("roll"))->text().toDouble() - 3.0) < tol_deg);
  }
};

QTEST_MAIN(CalibrateTest)
#include "test_calibrate.moc"
