// strapdown-studio [FILE] [--replay FILE --screenshot OUT.png [--at SECONDS]] [--init-lla LAT,LON,H]
//                  [--init-rpy R,P,Y] [--aiding none|zupt|zupt+nhc] [--profile cart|foot] [--axes SPEC]
//                  [--mount-rpy R,P,Y] [--dark]
//                  [--simulate SCENARIO [--imu PRESET] [--seed N]] [--show-source] [--connect PORT]
//                  [--show-calibrate]
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QLineEdit>
#include <QTimer>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "core/nav/units.hpp"
#include "core/pipeline/motion_profile.hpp"
#include "core/pipeline/pipeline.hpp"
#include "ui/calibrate_panel.hpp"
#include "ui/main_window.hpp"
#include "ui/screenshot.hpp"
#include "ui/settings_panel.hpp"
#include "ui/sim_recording.hpp"
#include "ui/source_panel.hpp"

namespace {

int fail(const QString& message) {
  std::fprintf(stderr, "strapdown-studio: %s\n", message.toLocal8Bit().constData());
  return 1;
}

// "a,b,c" -> three numbers, or false.
bool triple(const QString& text, double out[3]) {
  const QStringList parts = text.split(QLatin1Char(','));
  if (parts.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    bool ok = false;
    out[i] = parts[i].trimmed().toDouble(&ok);
    if (!ok) return false;
  }
  return true;
}

// True when the command line only asks for help or the version. Those are answered without a GUI
// application, which would need a display (Qt aborts when no platform plugin can start).
bool onlyInformation(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--") == 0) return false;
    for (const char* flag : {"-h", "--help", "--help-all", "-?", "-v", "--version"}) {
      if (std::strcmp(argv[i], flag) == 0) return true;
    }
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const std::unique_ptr<QCoreApplication> app =
      onlyInformation(argc, argv) ? std::make_unique<QCoreApplication>(argc, argv)
                                  : std::make_unique<QApplication>(argc, argv);
  QCoreApplication::setApplicationName(QStringLiteral("Strapdown Studio"));
  QCoreApplication::setApplicationVersion(QStringLiteral(STRAPDOWN_VERSION));
  QCoreApplication::setOrganizationName(QStringLiteral("StrapdownStudio"));

  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("IMU strapdown navigation: the operator's window"));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(QStringLiteral("FILE"), QStringLiteral("recording to open (any supported format)"));
  const QCommandLineOption replay(QStringLiteral("replay"), QStringLiteral("recording to process"), QStringLiteral("FILE"));
  const QCommandLineOption shot(QStringLiteral("screenshot"), QStringLiteral("save the window as PNG and exit"),
                                QStringLiteral("OUT.png"));
  const QCommandLineOption at(QStringLiteral("at"), QStringLiteral("process only the first SECONDS of data"),
                              QStringLiteral("SECONDS"));
  const QCommandLineOption lla(QStringLiteral("init-lla"), QStringLiteral("start position, deg,deg,m"),
                               QStringLiteral("LAT,LON,H"));
  const QCommandLineOption rpy(QStringLiteral("init-rpy"), QStringLiteral("start roll,pitch,yaw in deg"),
                               QStringLiteral("R,P,Y"));
  const QCommandLineOption aiding(QStringLiteral("aiding"), QStringLiteral("none, zupt or zupt+nhc"),
                                  QStringLiteral("MODE"));
  const QCommandLineOption profile(QStringLiteral("profile"), QStringLiteral("motion profile: cart or foot"),
                                   QStringLiteral("NAME"));
  const QCommandLineOption mount(
      QStringLiteral("mount-rpy"),
      QStringLiteral("the IMU's roll,pitch,yaw on the vehicle in deg"), QStringLiteral("R,P,Y"));
  const QCommandLineOption axes(QStringLiteral("axes"),
                                QStringLiteral("sensor -> body axes, e.g. x,-y,-z for a z-up sensor (as strapdown)"),
                                QStringLiteral("SPEC"));
  const QCommandLineOption dark(QStringLiteral("dark"), QStringLiteral("dark theme"));
  const QCommandLineOption simulate(QStringLiteral("simulate"),
                                    QStringLiteral("simulate a test-cart SCENARIO (e.g. rectangle, seed_push, mixed) "
                                                   "into a temporary recording and open it"),
                                    QStringLiteral("SCENARIO"));
  const QCommandLineOption imu(QStringLiteral("imu"), QStringLiteral("IMU error preset for --simulate (default imu300cc)"),
                               QStringLiteral("PRESET"), QStringLiteral("imu300cc"));
  const QCommandLineOption seed(QStringLiteral("seed"), QStringLiteral("noise seed for --simulate"), QStringLiteral("N"),
                                QStringLiteral("1"));
  const QCommandLineOption show_source(QStringLiteral("show-source"), QStringLiteral("bring the Source tab to the front"));
  const QCommandLineOption connect_port(QStringLiteral("connect"),
                                        QStringLiteral("connect to the serial device PORT (a path) at start"),
                                        QStringLiteral("PORT"));
  const QCommandLineOption show_calibrate(
      QStringLiteral("show-calibrate"),
      QStringLiteral("bring the Calibrate tab to the front and capture the first still window once the file is processed"));
  parser.addOptions({replay, shot, at, lla, rpy, aiding, profile, mount, axes, dark, simulate, imu, seed,
                     show_source, connect_port, show_calibrate});
  parser.process(*app);  // answers --help / --version and exits

  QString file = parser.value(replay);
  if (file.isEmpty() && !parser.positionalArguments().isEmpty()) file = parser.positionalArguments().front();
  const bool screenshot = parser.isSet(shot);
  std::optional<sd::NavState> truth_start;
  if (parser.isSet(simulate)) {
    file = QDir::temp().filePath(QStringLiteral("strapdown-sim-%1.txt").arg(parser.value(simulate)));
    QString error;
    truth_start = sd::ui::writeSimulatedRecording(parser.value(simulate), parser.value(imu),
                                                  parser.value(seed).toULongLong(), file, error);
    if (!truth_start) return fail(QStringLiteral("--simulate: ") + error);
  }
  if (screenshot && file.isEmpty()) return fail(QStringLiteral("--screenshot needs a FILE (or --replay FILE)"));

  sd::ui::MainWindow window(!screenshot);
  if (truth_start) {
    // The simulation's true start, as an operator would enter a surveyed start point.
    const sd::EulerAngles e = sd::eulerFromDcm(truth_start->C_n_b);
    window.panel()->setInitialPosition(sd::units::radToDeg(truth_start->lat_rad),
                                       sd::units::radToDeg(truth_start->lon_rad), truth_start->height_m);
    window.panel()->setInitialAttitude(sd::units::radToDeg(e.roll_rad), sd::units::radToDeg(e.pitch_rad),
                                       sd::units::radToDeg(e.yaw_rad));
  }
  double v[3];
  if (parser.isSet(lla)) {
    if (!triple(parser.value(lla), v)) return fail(QStringLiteral("--init-lla: expected LAT,LON,H"));
    window.panel()->setInitialPosition(v[0], v[1], v[2]);
  }
  if (parser.isSet(rpy)) {
    if (!triple(parser.value(rpy), v)) return fail(QStringLiteral("--init-rpy: expected R,P,Y"));
    window.panel()->setInitialAttitude(v[0], v[1], v[2]);
  }
  if (parser.isSet(aiding)) {
    const QString m = parser.value(aiding);
    if (m == QStringLiteral("none")) window.panel()->setAiding(sd::AidingMode::None);
    else if (m == QStringLiteral("zupt")) window.panel()->setAiding(sd::AidingMode::Zupt);
    else if (m == QStringLiteral("zupt+nhc")) window.panel()->setAiding(sd::AidingMode::ZuptNhc);
    else return fail(QStringLiteral("--aiding: expected none, zupt or zupt+nhc, got '%1'").arg(m));
  }
  if (parser.isSet(profile)) {
    const auto p = sd::motionProfileFromString(parser.value(profile).toStdString());
    if (!p)
      return fail(QStringLiteral("--profile: expected cart or foot, got '%1'").arg(parser.value(profile)));
    window.panel()->setProfile(*p);
  }
  if (parser.isSet(mount)) {
    if (!triple(parser.value(mount), v)) return fail(QStringLiteral("--mount-rpy: expected R,P,Y"));
    window.panel()->setMount(v[0], v[1], v[2]);
  }
  if (parser.isSet(axes)) window.panel()->setAxesSpec(parser.value(axes));  // checked with the other fields
  if (parser.isSet(dark)) window.setDark(true);
  if (parser.isSet(at)) {
    bool ok = false;
    const double s = parser.value(at).toDouble(&ok);
    if (!ok || s <= 0.0) return fail(QStringLiteral("--at: expected a positive number of seconds"));
    window.setDataLimit(s);
  }
  if (!window.panel()->invalidReason().isEmpty()) return fail(window.panel()->invalidReason());
  if (parser.isSet(show_source) || parser.isSet(connect_port)) window.showSourceDock();
  if (parser.isSet(show_calibrate)) {
    window.showCalibrateDock();
    // Connected before the screenshot job, so the capture is on screen when it grabs.
    QObject::connect(&window, &sd::ui::MainWindow::runFinished, &window, [&window] {
      if (window.calibratePanel()->capture()) return;
      window.calibratePanel()->setMode(sd::ui::CalibratePanel::Mode::FirstStill);
      window.startCapture();
    });
  }
  window.show();

  if (screenshot) {
    auto* job = new sd::ui::ScreenshotJob(&window, file, parser.value(shot), app.get());
    int code = 1;
    QObject::connect(job, &sd::ui::ScreenshotJob::done, app.get(), [&code](int c, const QString& message) {
      code = c;
      if (c != 0) fail(message);
      QApplication::exit(c);
    });
    QTimer::singleShot(0, job, &sd::ui::ScreenshotJob::start);
    // A bound on the whole run, so automated checks never hang.
    QTimer::singleShot(600000, app.get(), [] { QApplication::exit(fail(QStringLiteral("timed out"))); });
    QApplication::exec();
    return code;
  }
  if (file.isEmpty()) file = window.lastFile();
  if (!file.isEmpty()) window.openFile(file);
  if (parser.isSet(connect_port)) {
    window.sourcePanel()->pathEdit()->setText(parser.value(connect_port));
    window.connectSerial();
  }
  return QApplication::exec();
}
