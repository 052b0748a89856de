#pragma once
// The keyboard and mouse reference of the window, one list: the Help dialog (F1) shows it, and the
// tests check that every menu shortcut of the window appears in it (so the two cannot drift apart).

#include <QString>
#include <vector>

namespace sd::ui {

struct ShortcutHelp {
  QString keys;  // QKeySequence::toString(PortableText) form for keys, plain words for mouse input
  QString action;
};

inline const std::vector<ShortcutHelp>& shortcutHelp() {
  static const std::vector<ShortcutHelp> list = {
      {QStringLiteral("Ctrl+O"), QStringLiteral("open a recording (a file inside a run folder opens the run)")},
      {QStringLiteral("Ctrl+Shift+O"), QStringLiteral("open a run folder (with the start, settings and annotations entered)")},
      {QStringLiteral("Ctrl+Shift+E"), QStringLiteral("export the run or the visible range (CSV, JSON, PDF, PNG, SVG, KML, GPX)")},
      {QStringLiteral("Ctrl+E"), QStringLiteral("export annotations as JSON")},
      {QStringLiteral("Ctrl+Q"), QStringLiteral("quit")},
      {QStringLiteral("F"), QStringLiteral("freeze / unfreeze the view (data keeps arriving and being recorded)")},
      {QStringLiteral("M"), QStringLiteral("marker at the crosshair (or the end of data)")},
      {QStringLiteral("R"), QStringLiteral("start / end a range")},
      {QStringLiteral("Del"), QStringLiteral("delete the selected annotations")},
      {QStringLiteral("Home"), QStringLiteral("show the whole run")},
      {QStringLiteral("+"), QStringLiteral("zoom time in")},
      {QStringLiteral("-"), QStringLiteral("zoom time out")},
      {QStringLiteral("Esc"), QStringLiteral("hide the crosshair")},
      {QStringLiteral("Ctrl+T"), QStringLiteral("dark / light theme")},
      {QStringLiteral("Ctrl+K"), QStringLiteral("Calibrate dock: capture a still bias window")},
      {QStringLiteral("Ctrl+L"), QStringLiteral("level from the accelerometers (roll, pitch)")},
      {QStringLiteral("F1"), QStringLiteral("this list")},
      {QStringLiteral("wheel"), QStringLiteral("zoom time about the cursor")},
      {QStringLiteral("drag"), QStringLiteral("pan; right drag or Shift+drag: zoom to the band")},
      {QStringLiteral("double click"), QStringLiteral("show the whole run")},
  };
  return list;
}

}  // namespace sd::ui
