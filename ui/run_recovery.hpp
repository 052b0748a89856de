#pragma once
// The window's offer to recover an interrupted run (run.json state still "recording": the recorder was
// killed or lost power) when one is opened. Non-modal (QMessageBox::open), so nothing waits on it
// (tests, scripted screenshots); "Recover" runs core/io's recoverRun (cuts the partial last row,
// counts the samples, state "recovered") and reopens the run; "Open as is" leaves it untouched.
// Header-only: one call from MainWindow::openFile.

#include <QMessageBox>
#include <QPushButton>
#include <QString>
#include <functional>
#include <string>

#include "core/io/run_format.hpp"

namespace sd::ui {

inline constexpr const char* kRecoverRunPromptName = "recoverRunPrompt";

inline void offerRunRecovery(QWidget* parent, const QString& path, std::function<void()> reopen) {
  const std::string dir = path.toStdString();
  if (!isRunFolder(dir) || !inspectRun(dir).interrupted) return;
  auto* box = new QMessageBox(QMessageBox::Warning, QObject::tr("Interrupted run"),
                              QObject::tr("%1 was not closed by its recorder (killed, crashed or power lost): its "
                                          "last row may be cut off and its sample count is missing.\n\nRecover it "
                                          "now (drop the partial row, count the samples, mark it recovered)?")
                                  .arg(path),
                              QMessageBox::NoButton, parent);
  box->setObjectName(QString::fromLatin1(kRecoverRunPromptName));
  box->setAttribute(Qt::WA_DeleteOnClose);
  QPushButton* recover = box->addButton(QObject::tr("Recover"), QMessageBox::AcceptRole);
  box->addButton(QObject::tr("Open as is"), QMessageBox::RejectRole);
  box->setDefaultButton(recover);
  QObject::connect(box, &QMessageBox::finished, parent, [box, recover, dir, parent, reopen = std::move(reopen)] {
    if (box->clickedButton() != recover) return;
    std::string error;
    if (recoverRun(dir, error)) {
      reopen();
    } else {
      QMessageBox::warning(parent, QObject::tr("Interrupted run"),
                           QObject::tr("Recovery failed: %1").arg(QString::fromStdString(error)));
    }
  });
  box->open();
}

}  // namespace sd::ui
