// The import preview (issue 20 item 1): opening a text file the reader cannot map shows the detected
// columns, units, rate and axes; the operator corrects them and the file is read as corrected. No
// message in the dialog names a command-line flag.
#include <QApplication>
#include <QComboBox>
#include <QLineEdit>
#include <QTemporaryDir>
#include <QTest>
#include <cstdio>

#include "tests/ui/ui_fixture.hpp"
#include "ui/import_dialog.hpp"
#include "ui/settings_panel.hpp"

using namespace sd;
using namespace sd::ui;

namespace {
// 4 s at 100 Hz from a z-up sensor, no time column, a packet counter, rates in deg/s, accelerations in
// g, two header rows separated by ';' (as RepoIMU's).
QString writeCounterFile(const QString& dir) {
  const QString path = dir + QStringLiteral("/counter.csv");
  std::FILE* f = std::fopen(path.toLocal8Bit().constData(), "w");
  std::fprintf(f, "PacketCounter;Gyroscope (deg/s);;;Accelerometer (g);;\n;X;Y;Z;X;Y;Z\n");
  for (int k = 0; k < 400; ++k) std::fprintf(f, "%d;0.01;-0.02;0.03;0.001;-0.002;1.0005\n", 1000 + k);
  std::fclose(f);
  return path;
}
bool flagFree(const QString& text) { return !text.contains(QStringLiteral("--")); }
}  // namespace

class ImportTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private Q_SLOTS:
  void previewShowsWhatWasDetected() {
    const QString path = writeCounterFile(dir_.path());
    const ImportPreview p = previewImport(path.toStdString(), ReaderOptions{});
    QVERIFY(p.needs_mapping);  // a counter is not a time and there is no rate
    QCOMPARE(p.format, std::string("csv"));
    QCOMPARE(p.columns.size(), std::size_t{7});
    QCOMPARE(p.columns[0].quantity, Quantity::Counter);
    QCOMPARE(p.columns[1].name, std::string("Gyroscope X (deg/s)"));
    QCOMPARE(p.columns[1].quantity, Quantity::Gyro);
    QCOMPARE(p.columns[1].unit, std::string("deg/s"));
    QCOMPARE(p.columns[6].quantity, Quantity::Accel);
    QCOMPARE(p.columns[6].axis, 2);
    QCOMPARE(p.gravity_axis, std::string("+z"));
    QCOMPARE(p.rows.size(), std::size_t{5});
    ImportDialog d(path, p);
    QCOMPARE(d.role(0), QStringLiteral("counter"));
    QCOMPARE(d.role(4), QStringLiteral("accel x"));
    QVERIFY(flagFree(d.message()));
    QVERIFY(d.message().contains(QStringLiteral("a sample rate (a counter is not a time)")));
    d.setSampleRate(100.0);
    QVERIFY(d.message().contains(QStringLiteral("Ready to read.")));
    // Gravity reads +z (a z-up sensor): the dialog suggests the axes that read it as body down.
    QCOMPARE(d.axesEdit()->text(), QStringLiteral("x,-y,-z"));
    // A reflection is refused in the window's words and blocks the read; a rotation is ready again.
    d.axesEdit()->setText(QStringLiteral("x,y,-z"));
    QVERIFY(d.message().contains(QStringLiteral("rotation")));
    QVERIFY(!d.message().contains(QStringLiteral("Ready to read.")));
    QVERIFY(flagFree(d.message()));
    d.axesEdit()->setText(QStringLiteral("x,-y,-z"));
    QVERIFY(d.message().contains(QStringLiteral("Ready to read.")));
    // The options read the file: time from the counter at 100 Hz, deg/s and g from the header, the
    // z-up sensor's gravity as body down (x,-y,-z: body z = -sensor z).
    const ReaderOptions o = d.options();
    QCOMPARE(o.axes, std::string("x,-y,-z"));
    std::string error;
    auto reader = openReader(path.toStdString(), o, error);
    QVERIFY2(reader, error.c_str());
    ImuSample s;
    std::size_t n = 0;
    double last_t = 0.0;
    Eigen::Vector3d f0 = Eigen::Vector3d::Zero();
    while (reader->next(s)) {
      if (n == 0) f0 = s.accel_m_s2;
      last_t = s.time_s, ++n;
    }
    QCOMPARE(n, std::size_t{400});
    QVERIFY(std::abs(last_t - 3.99) < 1e-9);
    QVERIFY(std::abs(f0.z() + 1.0005 * units::kStandardGravity_m_s2) < 1e-9);
    // Settings' axes that already read gravity as down are kept (they may fix the heading axis too).
    ImportDialog kept(path, p, QStringLiteral("-x,y,-z"));
    QCOMPARE(kept.axesEdit()->text(), QStringLiteral("-x,y,-z"));
  }

  void operatorCorrectsAColumn() {
    // A header the reader does not know: the operator names every column.
    const QString path = dir_.path() + QStringLiteral("/unknown.csv");
    std::FILE* f = std::fopen(path.toLocal8Bit().constData(), "w");
    std::fprintf(f, "stamp,c1,c2,c3,c4,c5,c6\n");
    for (int k = 1; k <= 300; ++k) std::fprintf(f, "%d,0,0,0.5,0,0,-9.8\n", k * 10);
    std::fclose(f);
    const ImportPreview p = previewImport(path.toStdString(), ReaderOptions{});
    QVERIFY(p.needs_mapping);
    ImportDialog d(path, p);
    QVERIFY(flagFree(d.message()));
    QVERIFY(d.message().contains(QStringLiteral("three rate columns")));
    const QStringList roles = {QStringLiteral("time"),    QStringLiteral("gyro x"),  QStringLiteral("gyro y"),
                               QStringLiteral("gyro z"),  QStringLiteral("accel x"), QStringLiteral("accel y"),
                               QStringLiteral("accel z")};
    for (int c = 0; c < 7; ++c) d.setRole(c, roles[c]);
    d.setRole(2, QStringLiteral("gyro x"));
    QVERIFY(d.message().contains(QStringLiteral("gyro x twice")));
    d.setRole(2, QStringLiteral("gyro y"));
    d.setUnits(QStringLiteral("ms"), QStringLiteral("deg/s"), QStringLiteral("m/s^2"));
    QVERIFY(d.message().contains(QStringLiteral("Ready to read.")));
    std::string error;
    auto reader = openReader(path.toStdString(), d.options(), error);
    QVERIFY2(reader, error.c_str());
    ImuSample s;
    QVERIFY(reader->next(s));
    QVERIFY(std::abs(s.time_s - 0.01) < 1e-12);
    QVERIFY(std::abs(s.gyro_rad_s.z() - 0.5 * units::kRadPerDeg) < 1e-12);
  }

  void windowAsksThenReads() {
    const QString path = writeCounterFile(dir_.path());
    MainWindow w(false);
    w.show();
    w.openFile(path);
    auto* dialog = w.findChild<ImportDialog*>(QStringLiteral("ImportDialog"));
    QVERIFY(dialog);
    dialog->setSampleRate(100.0);
    dialog->accept();
    QTRY_COMPARE_WITH_TIMEOUT(w.session()->raw().size(), std::size_t{400}, test_ui::kWait_ms);
    QCOMPARE(w.readerOptions().sample_rate_hz, 100.0);
    // The dialog's axes became the Settings' and the session reads gravity as body down.
    QCOMPARE(w.panel()->field(QStringLiteral("axes"))->text(), QStringLiteral("x,-y,-z"));
    QCOMPARE(w.readerOptions().axes, std::string("x,-y,-z"));
    QVERIFY(w.session()->raw().channel(SessionModel::kAccelZ)[0] < 0.0f);
    // A file the reader maps by itself opens without a dialog.
    MainWindow w2(false);
    w2.show();
    w2.openFile(test_ui::writeCartRecording(dir_.path()));
    QVERIFY(!w2.findChild<ImportDialog*>(QStringLiteral("ImportDialog")));
  }
};

QTEST_MAIN(ImportTest)
#include "test_import.moc"
