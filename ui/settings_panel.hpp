#pragma once
// The left panel: start position and attitude (degrees, metres; validated; "Level from accelerometers"
// and "Gyrocompass" ask the window to fill them from a still window), aiding mode, the detector
// settings (kind, window, multiplier, per-axis variance thresholds) and the applied calibration (biases
// from the Calibrate dock). Builds the PipelineOptions of a run; changed() fires on every edit that
// leaves the panel valid (the window debounces it into a re-run).

#include <QWidget>
#include <optional>

#include "core/pipeline/motion_profile.hpp"
#include "core/pipeline/pipeline.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSettings;
class QSpinBox;

namespace sd::ui {

class SettingsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SettingsPanel(QWidget* parent = nullptr);

  // nullopt while a field is invalid (invalidReason() says which).
  std::optional<PipelineOptions> options() const;
  QString invalidReason() const;

  void setInitialPosition(double lat_deg, double lon_deg, double height_m);
  void setInitialAttitude(double roll_deg, double pitch_deg, double yaw_deg);
  void setAiding(AidingMode mode);
  // The IMU's attitude on the vehicle (PipelineOptions::mount), degrees; the attitude fields above and
  // every attitude shown are then the vehicle's.
  void setMount(double roll_deg, double pitch_deg, double yaw_deg);
  QCheckBox* estimateMountBox() const { return estimate_mount_; }
  // The sensor -> body axes SPEC of files and text devices (core/nav/axes_map.hpp: "x,-y,-z" for a
  // sensor whose z points up); empty: the sensor's axes are the body's. Not PipelineOptions: the
  // reader applies it, so the pipeline, the plots and the exports all see body axes.
  QString axesSpec() const;
  void setAxesSpec(const QString& spec);
  // A run folder's samples were recorded in body axes: the field is shown, not applied, and says why.
  void setAxesApplies(bool applies, const QString& why = {});
  // The calibration every sample is corrected by (PipelineOptions gyro/accel bias); zero clears it.
  void setCalibration(const Eigen::Vector3d& gyro_bias_rad_s, const Eigen::Vector3d& accel_bias_m_s2);
  Eigen::Vector3d gyroBias_rad_s() const { return gyro_bias_rad_s_; }
  Eigen::Vector3d accelBias_m_s2() const { return accel_bias_m_s2_; }
  // The alignment's verdict under the attitude fields (error: shown in red).
  void setAlignmentMessage(const QString& text, bool error);
  QString alignmentMessage() const;

  // Per-axis window-variance thresholds [(rad/s)^2, (m/s^2)^2]: the fixed thresholds of the variance
  // detector (when "fixed" is chosen) and always the Calibrate dock's motion check.
  Eigen::Vector3d gyroVarThreshold_rad2_s2() const;
  Eigen::Vector3d accelVarThreshold_m2_s4() const;
  // True: thresholds = multiplier x the still start's variance (default); false: the fixed ones.
  bool thresholdsFromRest() const;
  void setThresholdsFromRest(bool from_rest);

  void save(QSettings& s) const;
  void restore(const QSettings& s);

  // For tests: the editable widgets by name ("lat", "lon", "height", "roll", "pitch", "yaw",
  // "axes", "mount_roll", "mount_pitch", "mount_yaw",
  // "false_alarm", "var_gx", "var_gy", "var_gz" [(deg/s)^2], "var_ax", "var_ay", "var_az" [(m/s^2)^2]).
  QLineEdit* field(const QString& name) const;
  QComboBox* aidingBox() const { return aiding_; }
  QComboBox* detectorBox() const { return kind_; }
  QComboBox* profileBox() const { return profile_; }
  // Roll and pitch levelled from the still start (PipelineOptions::level_from_rest), the default; off
  // once an attitude is typed or set (setInitialAttitude).
  bool levelFromRest() const;
  void setLevelFromRest(bool level);
  // The motion profile (cart or foot, as --profile): its defaults under the fields' settings.
  MotionProfile profile() const;
  void setProfile(MotionProfile p);
  QSpinBox* windowBox() const { return window_; }
  QDoubleSpinBox* multiplierBox() const { return multiplier_; }
  QSpinBox* residualWindowBox() const { return residual_window_; }
  QComboBox* thresholdModeBox() const { return threshold_mode_; }
  QPushButton* levelButton() const { return level_; }
  QPushButton* gyrocompassButton() const { return gyrocompass_; }

 Q_SIGNALS:
  void changed();
  void levelRequested();
  void gyrocompassRequested();

 private:
  QLineEdit* addField(const QString& name, double lo, double hi, int decimals, const QString& value);
  void onEdited();

  QList<QLineEdit*> numberFields() const;

  QLineEdit *lat_, *lon_, *height_, *roll_, *pitch_, *yaw_, *false_alarm_;
  QLineEdit *axes_, *mount_roll_, *mount_pitch_, *mount_yaw_;
  QString axesProblem() const;
  void markAxes();
  QCheckBox *estimate_mount_, *auto_level_;
  QLineEdit* var_[6];
  QComboBox *aiding_, *profile_, *kind_, *threshold_mode_;
  int cart_kind_index_ = 0;  // the operator's cart detector while a profile shows its own
  int cartKindIndex() const;
  QPushButton *level_, *gyrocompass_, *clear_calibration_;
  QLabel *align_status_, *calibration_;
  Eigen::Vector3d gyro_bias_rad_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2_ = Eigen::Vector3d::Zero();
  QSpinBox *window_, *residual_window_;
  QDoubleSpinBox* multiplier_;
  QLabel* status_;
};

}  // namespace sd::ui
