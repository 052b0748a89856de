#pragma once
// The run report as a PDF (QPdfWriter + QPainter) and the report's plots as PNG or SVG files. Qt Gui
// (and Svg) only: callable from the command line (offscreen) and from the GUI. A QGuiApplication must
// exist (text layout needs the platform's fonts): see GuiAppScope.
//
// PDF pages (A4 portrait): 1 summary table and the north-east track; 2 attitude; 3 velocity and
// position; then calibration, detector settings, error budget and health counters (as many pages as
// the tables need).

#include <QString>
#include <QStringList>
#include <memory>

#include "report/report_data.hpp"

class QGuiApplication;

namespace sd::report {

// Writes the report to `path`, whole or not at all (a partial file renamed into place, as every output:
// core/io/output_file.hpp); false with `error` = "path: reason".
bool writePdfReport(const ReportData& data, const QString& path, QString* error);

enum class ImageFormat { Png, Svg };
// Writes attitude, velocity, position and track .png or .svg into `dir` (created when missing), each
// whole or not at all; the paths written go to `written`. False with `error`.
bool writePlotImages(const ReportData& data, const QString& dir, ImageFormat format, QStringList* written,
                     QString* error);

// Makes sure a QGuiApplication exists while this object lives: creates one when there is none, on the
// "offscreen" platform when QT_QPA_PLATFORM is unset and there is no X11 or Wayland display (headless
// machines, tests). Does nothing when the process already has one (the GUI).
class GuiAppScope {
 public:
  GuiAppScope();
  ~GuiAppScope();
  GuiAppScope(const GuiAppScope&) = delete;
  GuiAppScope& operator=(const GuiAppScope&) = delete;
  bool ok() const;  // a QGuiApplication exists

 private:
  int argc_ = 1;
  char name_[16] = "strapdown";
  char* argv_[2] = {name_, nullptr};
  std::unique_ptr<QGuiApplication> app_;
};

}  // namespace sd::report
