#include <QByteArray>
#include <QGuiApplication>
#include <cstdio>

#include "report/pdf_report.hpp"

namespace sd::report {

namespace {
QtMessageHandler g_previous = nullptr;

// Headless runs (ssh, CI) have no XDG_RUNTIME_DIR; Qt falls back to /tmp/runtime-<user> and says so on
// every report. Only that notice is dropped; everything else goes where it went before.
void quietHandler(QtMsgType type, const QMessageLogContext& context, const QString& message) {
  if (type == QtWarningMsg && message.startsWith(QStringLiteral("QStandardPaths: XDG_RUNTIME_DIR not set"))) return;
  if (g_previous) {
    g_previous(type, context, message);
  } else {
    std::fprintf(stderr, "%s\n", qPrintable(qFormatLogMessage(type, context, message)));
  }
}
}  // namespace

GuiAppScope::GuiAppScope() {
  if (QCoreApplication::instance()) return;
  const bool display = !qEnvironmentVariableIsEmpty("DISPLAY") || !qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY");
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && !display) qputenv("QT_QPA_PLATFORM", QByteArrayLiteral("offscreen"));
  g_previous = qInstallMessageHandler(quietHandler);
  app_ = std::make_unique<QGuiApplication>(argc_, argv_);
}

GuiAppScope::~GuiAppScope() {
  if (!app_) return;
  app_.reset();
  qInstallMessageHandler(g_previous);
}

bool GuiAppScope::ok() const { return qobject_cast<QGuiApplication*>(QCoreApplication::instance()) != nullptr; }

}  // namespace sd::report
