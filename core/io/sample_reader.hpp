#pragma once
// The interface every sample source in core/io implements: a pull-based stream of ImuSample that never
// holds the whole file in memory.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "core/io/input_problem.hpp"
#include "core/nav/axes_map.hpp"
#include "core/nav/imu_sample.hpp"

namespace sd {

class SampleReader {
 public:
  virtual ~SampleReader() = default;

  // Next good sample, in the body frame when an axes map is set; false at the end of the input or when
  // the policy stopped the read.
  bool next(ImuSample& out) {
    if (!read(out)) return false;
    if (C_body_sensor_) applyAxes(out, *C_body_sensor_);
    return true;
  }
  // The sensor -> body axes map (`--axes`, core/nav/axes_map.hpp) applied to every sample returned.
  void setAxes(const Eigen::Matrix3d& C_body_sensor) { C_body_sensor_ = C_body_sensor; }

  const ProblemLog& problems() const { return problems_; }
  // Things worth telling that rejected nothing: gaps (samples flagged kGap), a sign convention the data
  // contradicts. Never stop a read.
  const ProblemLog& warnings() const { return warnings_; }
  // True when the read ended on a problem under ErrorPolicy::StopAtFirst (or could not start).
  bool stoppedOnError() const { return stopped_on_error_; }
  const std::string& sourceName() const { return source_name_; }
  // The reader reads a spooled copy of a stream (input_spool.hpp): keep the copy alive as long as the
  // reader, and name the stream, not the copy, in every message.
  void adoptSpool(std::shared_ptr<void> keep_alive, const std::string& display_name) {
    spool_ = std::move(keep_alive);
    problems_.renameFile(source_name_, display_name);
    warnings_.renameFile(source_name_, display_name);
    source_name_ = display_name;
  }

 protected:
  // The next good sample in the source's own axes.
  virtual bool read(ImuSample& out) = 0;

  // Record a problem; returns false when the policy says stop.
  bool report(InputProblem p) {
    problems_.add(std::move(p));
    if (policy_ == ErrorPolicy::StopAtFirst) {
      stopped_on_error_ = true;
      return false;
    }
    return true;
  }
  void warn(InputProblem p) { warnings_.add(std::move(p)); }
  // `s` as next() will return it (in the body frame under an axes map): for checks that judge the
  // body's axes, such as gravity's sign at the start.
  ImuSample inBodyAxes(const ImuSample& s) const {
    ImuSample b = s;
    if (C_body_sensor_) applyAxes(b, *C_body_sensor_);
    return b;
  }
  void failOpen(std::string reason) {
    problems_.add({source_name_, 0, 0, std::move(reason)});
    stopped_on_error_ = true;
  }

  std::string source_name_;
  ErrorPolicy policy_ = ErrorPolicy::SkipAndCount;
  ProblemLog problems_, warnings_;
  bool stopped_on_error_ = false;

 private:
  std::shared_ptr<void> spool_;
  std::optional<Eigen::Matrix3d> C_body_sensor_;
};

}  // namespace sd
