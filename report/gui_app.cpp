#include <QByteArray>
#include <QGuiApplication>

#include "report/pdf_report.hpp"

namespace sd::report {

GuiAppScope::GuiAppScope() {
  if (QCoreApplication::instance()) return;
  const bool display = !qEnvironmentVariableIsEmpty("DISPLAY") || !qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY");
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && !display) qputenv("QT_QPA_PLATFORM", QByteArrayLiteral("offscreen"));
  app_ = std::make_unique<QGuiApplication>(argc_, argv_);
}

GuiAppScope::~GuiAppScope() = default;

bool GuiAppScope::ok() const { return qobject_cast<QGuiApplication*>(QCoreApplication::instance()) != nullptr; }

}  // namespace sd::report
