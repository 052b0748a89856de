// MainWindow, the plots: the seven time plots on one shared time axis (with the 1-sigma readouts), the
// attitude indicator and the N-E track, laid out as the central widget.
#include <QGridLayout>
#include <QSplitter>
#include <cmath>

#include "ui/attitude_indicator.hpp"
#include "ui/main_window.hpp"
#include "ui/plot/time_axis.hpp"
#include "ui/plot/time_plot.hpp"
#include "ui/plot/track_view.hpp"
#include "ui/session_model.hpp"

namespace sd::ui {

namespace {
const QColor kRed(214, 60, 50), kGreen(50, 160, 70), kBlue(40, 110, 220);
}  // namespace

void MainWindow::buildPlots() {
  const History* nav = &session_->nav();
  const History* raw = &session_->raw();
  using S = SessionModel;
  auto plot = [&](const QString& title, const QString& unit, bool log_y = false) {
    auto* p = new TimePlot(axis_, title, unit, log_y);
    p->setAnnotations(annotations_);
    connect(p, &TimePlot::cursorMoved, this, [this](double t) {
      cursor_set_ = true;
      onCursor(t);
    });
    plots_.push_back(p);
    return p;
  };
  auto* rp = plot(QStringLiteral("roll, pitch [deg]"), QStringLiteral("deg"));
  rp->addSeries({QStringLiteral("roll"), nav, S::kRoll, kRed});
  rp->addSeries({QStringLiteral("pitch"), nav, S::kPitch, kGreen});
  rp->setMinimumYSpan(0.5);
  // The CSV's and the PDF's yaw convention: heading from north, clockwise, 0..360 deg, cut where it wraps.
  auto* yaw = plot(QStringLiteral("yaw from north, cw [deg, 0..360]"), QStringLiteral("deg"));
  yaw->setValueModulus(360.0);
  yaw->addSeries({QStringLiteral("yaw"), nav, S::kYaw, kBlue});
  yaw->setMinimumYSpan(1.0);
  auto* vel = plot(QStringLiteral("velocity [m/s]"), QStringLiteral("m/s"));
  vel->addSeries({QStringLiteral("N"), nav, S::kVelN, kRed});
  vel->addSeries({QStringLiteral("E"), nav, S::kVelE, kGreen});
  vel->addSeries({QStringLiteral("D"), nav, S::kVelD, kBlue});
  vel->setMinimumYSpan(0.05);
  auto* pos = plot(QStringLiteral("position from start [m]"), QStringLiteral("m"));
  pos->addSeries({QStringLiteral("N"), nav, S::kPosN, kRed});
  pos->addSeries({QStringLiteral("E"), nav, S::kPosE, kGreen});
  pos->addSeries({QStringLiteral("D"), nav, S::kPosD, kBlue});
  pos->addSeries({QStringLiteral("N+1s"), nav, S::kPosNHi, kRed.lighter(140), true, false});
  pos->addSeries({QStringLiteral("N-1s"), nav, S::kPosNLo, kRed.lighter(140), true, false});
  pos->addSeries({QStringLiteral("E+1s"), nav, S::kPosEHi, kGreen.lighter(140), true, false});
  pos->addSeries({QStringLiteral("E-1s"), nav, S::kPosELo, kGreen.lighter(140), true, false});
  pos->setMinimumYSpan(0.5);
  // 1-sigma beside the solution (NaN without aiding): N/E/D position here, yaw on the yaw plot.
  pos->setExtraReadout([nav](double t) {
    if (nav->empty()) return QString();
    const std::size_t i = nav->nearest(t);
    const double sn = nav->channel(S::kSigmaN)[i];
    if (std::isnan(sn)) return QStringLiteral("1&sigma;: no aiding");
    return QStringLiteral("1&sigma; %1/%2/%3 m")
        .arg(sn, 0, 'f', 2)
        .arg(static_cast<double>(nav->channel(S::kSigmaE)[i]), 0, 'f', 2)
        .arg(static_cast<double>(nav->channel(S::kSigmaD)[i]), 0, 'f', 2);
  });
  yaw->setExtraReadout([nav](double t) {
    if (nav->empty()) return QString();
    const double s = nav->channel(S::kSigmaYaw)[nav->nearest(t)];
    return std::isnan(s) ? QString() : QStringLiteral("1&sigma; %1 deg").arg(s, 0, 'f', 2);
  });
  auto* gyro = plot(QStringLiteral("angular rate [deg/s]"), QStringLiteral("deg/s"));
  gyro->addSeries({QStringLiteral("x"), raw, S::kGyroX, kRed});
  gyro->addSeries({QStringLiteral("y"), raw, S::kGyroY, kGreen});
  gyro->addSeries({QStringLiteral("z"), raw, S::kGyroZ, kBlue});
  gyro->setMinimumYSpan(0.5);
  auto* acc = plot(QStringLiteral("specific force [m/s^2]"), QStringLiteral("m/s^2"));
  acc->addSeries({QStringLiteral("x"), raw, S::kAccelX, kRed});
  acc->addSeries({QStringLiteral("y"), raw, S::kAccelY, kGreen});
  acc->addSeries({QStringLiteral("z"), raw, S::kAccelZ, kBlue});
  acc->setMinimumYSpan(0.5);
  auto* det = plot(QStringLiteral("detector statistic [-]"), QString(), true);
  det->addSeries({QStringLiteral("statistic"), nav, S::kStatistic, kBlue});
  det->addSeries({QStringLiteral("threshold"), nav, S::kThreshold, kRed, true});
  det->setStationary(&session_->stationary());
  for (TimePlot* p : plots_) p->setGaps(&session_->gaps());

  auto* grid_host = new QWidget;
  auto* grid = new QGridLayout(grid_host);
  grid->setContentsMargins(2, 2, 2, 2);
  grid->setSpacing(2);
  for (int i = 0; i < 6; ++i) grid->addWidget(plots_[i], i / 2, i % 2);
  grid->addWidget(det, 3, 0, 1, 2);

  auto* right = new QSplitter(Qt::Vertical);
  horizon_ = new AttitudeIndicator;
  track_ = new TrackView(nav, S::kPosN, S::kPosE);
  track_->setUncertainty(S::kSigmaN, S::kSigmaE, S::kCorrNE);
  right->addWidget(horizon_);
  right->addWidget(track_);
  right->setStretchFactor(0, 2);
  right->setStretchFactor(1, 3);

  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(grid_host);
  split->addWidget(right);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 1);
  split->setSizes({960, 330});
  setCentralWidget(split);
}

}  // namespace sd::ui
