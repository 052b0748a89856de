#pragma once
// Messages from core speak to the command line ("use --format dmu", "name the columns with
// --columns"); the window has no flags. inWindowTerms() rewrites the flags a message can name into
// what the operator has in this window, so no message asks for something that is not there.

#include <QRegularExpression>
#include <QString>
#include <utility>

namespace sd::ui {

inline QString inWindowTerms(QString message) {
  // Whole phrases first (they read better than the word-for-word rewrite below).
  static const std::pair<const char*, const char*> phrases[] = {
      {"; use --format gyroview, csv, increments or dmu", "; the window reads GyroView, CSV, increments and DMU files"},
      {"; use --format dmu to decode it anyway", " (it is not a DMU recording the window can decode)"},
      {"name the columns with --columns", "give the file a header row naming its columns"},
      {"or csv with --columns", "or CSV with a header row naming its columns"},
      {"--columns: ", "column names: "},
  };
  for (const auto& [from, to] : phrases) message.replace(QString::fromLatin1(from), QString::fromLatin1(to));
  static const std::pair<const char*, const char*> flags[] = {
      {"format", "the file format"},
      {"columns", "the column names"},
      {"accel-sign", "the accelerometer sign"},
      {"init-lla", "the initial position (Settings)"},
      {"init-rpy", "the initial attitude (Settings)"},
      {"init-vel", "the initial velocity"},
      {"aiding", "the aiding mode (Settings)"},
      {"rest-capture-s", "the length of the still start"},
      {"imu", "the IMU noise figures"},
      {"sample-rate", "the sample rate"},
      {"axes", "the sensor axes (Settings)"},
      {"port", "the serial port (Source)"},
      {"baud", "the baud rate (Source)"},
  };
  for (const auto& [flag, words] : flags)
    message.replace(QRegularExpression(QStringLiteral("--%1\\b").arg(QString::fromLatin1(flag))), QString::fromLatin1(words));
  // Any other flag: drop the dashes rather than name an option the window does not have.
  static const QRegularExpression other(QStringLiteral("(^|[\\s(])--([a-z][a-z-]*)"));
  message.replace(other, QStringLiteral("\\1\\2"));
  return message;
}

}  // namespace sd::ui
