#pragma once
// What the plots read: the processed run as columnar histories in display units (deg, m, m/s, deg/s,
// m/s^2). Fed only with values, by whoever processes samples: today the offline re-run
// (reprocess_worker.hpp), later the live controller. A run is
//   beginRun(job, info) -> append(job, batch)* -> endRun(job)
// and batches of any other job are dropped, so a superseded re-run can never mix into the plots.

#include <QObject>
#include <QString>
#include <QStringList>
#include <memory>
#include <vector>

#include "core/nav/geodesy.hpp"
#include "core/nav/rotation.hpp"
#include "core/pipeline/pipeline.hpp"
#include "ui/plot/history.hpp"
#include "ui/plot/time_plot.hpp"

namespace sd::ui {

// The rates of one input sample (sampleRates of core/calib), SI.
struct RateSample {
  double time_s = 0.0;
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
};

struct SessionBatch {
  std::vector<PipelineOutput> outputs;  // in time order
  std::vector<RateSample> rates;        // the input samples of the same stretch
};

struct RunInfo {
  QString source;                 // file name or port
  Geodetic origin;                // start position: positions are plotted NED relative to it
  bool aided = false;
  double rate_hz = 0.0;           // measured input rate
  quint64 samples = 0;            // input samples (of the whole source when known)
  quint64 rejected = 0;           // rejected input lines or packets
};

class SessionModel : public QObject {
  Q_OBJECT
 public:
  enum Nav {
    kRoll, kPitch, kYaw, kVelN, kVelE, kVelD, kPosN, kPosE, kPosD,
    kPosNHi, kPosNLo, kPosEHi, kPosELo,      // position +- 1 sigma (NaN without aiding)
    kSigmaN, kSigmaE, kSigmaD, kSigmaYaw,    // m, m, m, deg
    kCorrNE,                                 // north-east error correlation (the error ellipse)
    kStatistic, kThreshold, kStationary, kNavChannels
  };
  enum Raw { kGyroX, kGyroY, kGyroZ, kAccelX, kAccelY, kAccelZ, kRawChannels };

  explicit SessionModel(QObject* parent = nullptr);

  void beginRun(quint64 job, const RunInfo& info);
  void append(quint64 job, const SessionBatch& batch);
  void endRun(quint64 job);

  quint64 job() const { return job_; }
  bool complete() const { return complete_; }
  // Bumped by every accepted change; the window redraws when it moved.
  quint64 revision() const { return revision_; }
  const RunInfo& info() const { return info_; }
  const History& nav() const { return nav_; }
  const History& raw() const { return raw_; }
  const Intervals& stationary() const { return stationary_; }
  // Link gaps: [last output before, first output after] (PipelineOutput::gap_before_s), device time.
  const Intervals& gaps() const { return gaps_; }
  // Time span of the data [s] (0, 0 when empty).
  double startTime() const;
  double endTime() const;

 Q_SIGNALS:
  void runStarted(quint64 job);
  void appended(quint64 job);
  void runFinished(quint64 job);

 private:
  History nav_{kNavChannels};
  History raw_{kRawChannels};
  Intervals stationary_;
  Intervals gaps_;
  bool open_interval_ = false;
  EulerTracker euler_;
  double yaw_offset_deg_ = 0.0;
  RunInfo info_;
  quint64 job_ = 0;
  bool complete_ = false;
  quint64 revision_ = 0;
};

}  // namespace sd::ui
