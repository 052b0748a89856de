#pragma once
// A one-line label that never asks for more width than it gets: a long text (a link-lost message, the
// status line with a long run folder) is drawn elided at the right ("...") with the whole text in the
// tooltip, so it cannot push the buttons and counters beside it out of view.

#include <QLabel>
#include <QPainter>
#include <QStyle>
#include <QStyleOption>

namespace sd::ui {

class ElidedLabel : public QLabel {
 public:
  explicit ElidedLabel(const QString& text = {}, QWidget* parent = nullptr) : QLabel(text, parent) {
    setTextFormat(Qt::PlainText);
    setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    setToolTip(text);
  }
  void setText(const QString& text) {
    QLabel::setText(text);
    setToolTip(text);
  }
  // Whether the text is shown whole at the current width.
  bool elided() const { return fontMetrics().horizontalAdvance(text()) > contentsRect().width(); }
  QSize minimumSizeHint() const override { return {fontMetrics().averageCharWidth() * 8, QLabel::minimumSizeHint().height()}; }
  QSize sizeHint() const override { return {fontMetrics().horizontalAdvance(text()) + 8, QLabel::sizeHint().height()}; }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    QStyleOption opt;
    opt.initFrom(this);
    style()->drawPrimitive(QStyle::PE_Widget, &opt, &p, this);
    const QRect r = contentsRect();
    p.setPen(palette().color(foregroundRole()));
    p.drawText(r, static_cast<int>(alignment()) | Qt::TextSingleLine,
               fontMetrics().elidedText(text(), Qt::ElideRight, r.width()));
  }
};

}  // namespace sd::ui
