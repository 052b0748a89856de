#include "report/pdf_report.hpp"

#include <QDir>
#include <QFileInfo>
#include <QFontMetricsF>
#include <QGuiApplication>
#include <QImage>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSvgGenerator>
#include <QTextOption>
#include <cmath>
#include <cstdio>

#include "core/io/output_file.hpp"
#include "core/nav/units.hpp"
#include "report/plot_painter.hpp"

namespace sd::report {

namespace {

// Writes through `write(partial path)` and renames the result onto `path` only when it succeeded; a
// path written in place (a device, a FIFO) is written directly. A failed rename sets `why`.
template <typename Write>
bool writeWhole(const QString& path, QString& why, Write write) {
  const std::string target = path.toStdString(), partial = partialPathFor(target);
  if (!write(partial.empty() ? path : QString::fromStdString(partial))) {
    if (!partial.empty()) std::remove(partial.c_str());
    return false;
  }
  std::string error;
  if (!partial.empty() && !renameIntoPlace(partial, target, error)) {
    // The reason alone: "PATH: write failed: ..." without its PATH.
    why = QString::fromStdString(error.rfind(target + ": ", 0) == 0 ? error.substr(target.size() + 2) : error);
    return false;
  }
  return true;
}

constexpr int kPdfDpi = 300;

QString q(const std::string& s) { return QString::fromStdString(s); }

QFont textFont(double size_pt, bool bold = false) {
  QFont f(QStringLiteral("DejaVu Sans"));
  f.setStyleHint(QFont::SansSerif);
  f.setPointSizeF(size_pt);
  f.setBold(bold);
  return f;
}

// Lays the report out top to bottom, starting a page when the next block does not fit.
class PageFlow {
 public:
  PageFlow(QPdfWriter& writer, QPainter& p, const ReportData& data)
      : writer_(writer), p_(p), data_(data), pt_(kPdfDpi / 72.0) {
    const double margin = 40.0 * pt_;
    content_ = QRectF(margin, margin, writer.width() - 2.0 * margin, writer.height() - 2.0 * margin);
    decorate();
  }

  double pt() const { return pt_; }
  const QRectF& content() const { return content_; }
  double y() const { return y_; }
  double remaining() const { return content_.bottom() - y_; }
  void advance(double h) { y_ += h; }

  void newPage() {
    writer_.newPage();
    ++page_;
    decorate();
  }
  void ensure(double h) {
    if (h > remaining() && y_ > content_.top() + 1.0) newPage();
  }

  // A heading line.
  void heading(const QString& text, double size_pt) {
    const QFont f = textFont(size_pt, true);
    const QFontMetricsF fm(f, p_.device());
    ensure(fm.height() * 3.0);
    p_.setFont(f);
    p_.setPen(Qt::black);
    p_.drawText(QRectF(content_.left(), y_, content_.width(), fm.height() * 1.4), Qt::AlignLeft | Qt::AlignVCenter, text);
    y_ += fm.height() * 1.5;
  }

  // Wrapped paragraph.
  void paragraph(const QString& text, double size_pt = 8.0, QColor color = QColor(60, 60, 60)) {
    if (text.isEmpty()) return;
    const QFont f = textFont(size_pt);
    p_.setFont(f);
    const QRectF box(content_.left(), y_, content_.width(), 1e6);
    const QRectF need = p_.boundingRect(box, Qt::TextWordWrap, text);
    ensure(need.height());
    p_.setPen(color);
    p_.drawText(QRectF(content_.left(), y_, content_.width(), need.height()), Qt::TextWordWrap, text);
    y_ += need.height() + 4.0 * pt_;
  }

  // A table; `widths` are fractions of the content width. The header repeats on a new page.
  void table(const QStringList& header, const std::vector<QStringList>& rows, const std::vector<double>& widths) {
    const QFont body = textFont(8.0), bold = textFont(8.0, true);
    const double pad = 2.5 * pt_;
    QTextOption wrap;
    wrap.setWrapMode(QTextOption::WrapAtWordBoundaryOrAnywhere);  // words first, long paths anywhere
    auto rowHeight = [&](const QStringList& cells, const QFont& f) {
      p_.setFont(f);
      double h = 0.0;
      for (int c = 0; c < cells.size(); ++c) {
        const double w = widths[static_cast<std::size_t>(c)] * content_.width() - 2.0 * pad;
        h = std::max(h, p_.boundingRect(QRectF(0, 0, w, 1e6), cells[c], wrap).height());
      }
      return h + 2.0 * pad;
    };
    auto drawRow = [&](const QStringList& cells, const QFont& f, double h, QColor fill) {
      p_.setFont(f);
      double x = content_.left();
      if (fill.isValid()) p_.fillRect(QRectF(x, y_, content_.width(), h), fill);
      // The rule above the row, after its fill (a rule below would be half painted over by the next).
      p_.setPen(QPen(QColor(185, 185, 185), 0.6 * pt_));
      p_.drawLine(QPointF(x, y_), QPointF(content_.right(), y_));
      p_.setPen(Qt::black);
      for (int c = 0; c < cells.size(); ++c) {
        const double w = widths[static_cast<std::size_t>(c)] * content_.width();
        p_.drawText(QRectF(x + pad, y_ + pad, w - 2.0 * pad, h - 2.0 * pad), cells[c], wrap);
        x += w;
      }
      y_ += h;
    };
    const double header_h = header.isEmpty() ? 0.0 : rowHeight(header, bold);
    bool first = true;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const double h = rowHeight(rows[r], body);
      if (first || h > remaining()) {
        ensure(header_h + h);
        if (!header.isEmpty()) drawRow(header, bold, header_h, QColor(232, 238, 246));
        first = false;
      }
      drawRow(rows[r], body, h, r % 2 ? QColor(246, 246, 246) : QColor());
    }
    p_.setPen(QPen(QColor(185, 185, 185), 0.6 * pt_));
    p_.drawLine(QPointF(content_.left(), y_), QPointF(content_.right(), y_));
    y_ += 8.0 * pt_;
  }

 private:
  // Page header and footer.
  void decorate() {
    y_ = content_.top();
    const QFont f = textFont(7.0);
    const QFontMetricsF fm(f, p_.device());
    p_.setFont(f);
    p_.setPen(QColor(110, 110, 110));
    const QRectF top(content_.left(), content_.top() - 2.2 * fm.height(), content_.width(), fm.height() * 1.2);
    p_.drawText(top, Qt::AlignLeft | Qt::AlignVCenter, q(data_.title));
    p_.drawText(top, Qt::AlignRight | Qt::AlignVCenter, fm.elidedText(q(data_.subtitle), Qt::ElideMiddle, content_.width() * 0.6));
    const QRectF bottom(content_.left(), content_.bottom() + 0.8 * fm.height(), content_.width(), fm.height() * 1.2);
    p_.drawText(bottom, Qt::AlignLeft | Qt::AlignVCenter, q(data_.footer));
    p_.drawText(bottom, Qt::AlignRight | Qt::AlignVCenter, QStringLiteral("page %1").arg(page_));
  }

  QPdfWriter& writer_;
  QPainter& p_;
  const ReportData& data_;
  double pt_;
  QRectF content_;
  double y_ = 0.0;
  int page_ = 1;
};

std::vector<QStringList> keyValueRows(const std::vector<KeyValue>& kv) {
  std::vector<QStringList> rows;
  for (const auto& r : kv) rows.push_back({q(r.key), q(r.value)});
  return rows;
}

void budgetTable(PageFlow& flow, const ReportData& d) {
  flow.heading(QStringLiteral("Error budget (free-inertial growth, 1-sigma)"), 11.0);
  const ErrorBudgetInputs& in = d.budget_inputs;
  const double dph = units::radPerSecToDegPerHour(1.0);
  flow.paragraph(QStringLiteral("Inputs: gyro bias uncertainty %1 deg/h, accelerometer bias uncertainty %2 mg, angle "
                                "random walk %3 deg/sqrt(h), velocity random walk %4 m/s/sqrt(h), g %5 m/s^2.")
                     .arg(in.gyro_bias_rad_s * dph, 0, 'g', 4)
                     .arg(in.accel_bias_m_s2 / in.g_m_s2 * 1e3, 0, 'g', 4)
                     .arg(units::radToDeg(in.gyro_arw_rad_sqrt_s) * 60.0, 0, 'g', 4)
                     .arg(in.accel_vrw_m_s_sqrt_s * 60.0, 0, 'g', 4)
                     .arg(in.g_m_s2, 0, 'f', 5) +
                 QStringLiteral(" ") + q(d.budget_note));
  std::vector<QStringList> rows;
  auto m = [](double v) { return QString::number(v, 'g', 4); };
  for (const ErrorBudgetRow& r : d.budget) {
    rows.push_back({QString::number(r.t_s, 'g', 6), m(units::radToDeg(r.heading_rad)), m(r.pos_gyro_bias_m),
                    m(r.pos_accel_bias_m), m(r.pos_arw_m), m(r.pos_vrw_m), m(r.pos_total_m)});
  }
  flow.table({QStringLiteral("t [s]"), QStringLiteral("heading [deg]"), QStringLiteral("position from gyro bias [m]"),
              QStringLiteral("from accel bias [m]"), QStringLiteral("from ARW [m]"), QStringLiteral("from VRW [m]"),
              QStringLiteral("position total [m]")},
             rows, {0.10, 0.14, 0.16, 0.16, 0.14, 0.14, 0.16});
}

}  // namespace

// The report into `path` as it is given; false with the reason alone in `error`.
static bool writePdfReportTo(const ReportData& data, const QString& path, QString* error) {
  auto fail = [&](const QString& why) {
    if (error) *error = why;
    return false;
  };
  if (!qobject_cast<QGuiApplication*>(QCoreApplication::instance())) return fail(QStringLiteral("needs a QGuiApplication"));
  QPdfWriter writer(path);
  writer.setResolution(kPdfDpi);
  writer.setPageSize(QPageSize(QPageSize::A4));
  writer.setPageMargins(QMarginsF(0, 0, 0, 0));
  writer.setTitle(q(data.title));
  writer.setCreator(QStringLiteral("Strapdown Studio"));
  QPainter p;
  if (!p.begin(&writer)) return fail(QStringLiteral("cannot open for writing"));
  PageFlow flow(writer, p, data);
  const double pt = flow.pt();

  // Page 1: title, summary, track.
  flow.heading(q(data.title), 16.0);
  flow.paragraph(q(data.subtitle), 9.0);
  flow.table({QStringLiteral("item"), QStringLiteral("value")}, keyValueRows(data.summary), {0.30, 0.70});
  if (flow.remaining() < 250.0 * pt) flow.newPage();
  const QRectF& c = flow.content();
  paintFigure(p, QRectF(c.left(), flow.y(), c.width(), flow.remaining()), data, Figure::Track, pt);

  // Page 2: attitude; page 3: velocity and position.
  flow.newPage();
  paintFigure(p, c, data, Figure::Attitude, pt);
  flow.newPage();
  const double half = (c.height() - 14.0 * pt) / 2.0;
  paintFigure(p, QRectF(c.left(), c.top(), c.width(), half), data, Figure::Velocity, pt);
  paintFigure(p, QRectF(c.left(), c.bottom() - half, c.width(), half), data, Figure::Position, pt);

  // Then the settings and health tables.
  flow.newPage();
  for (const Section& s : data.sections) {
    flow.heading(q(s.title), 11.0);
    flow.table({QStringLiteral("item"), QStringLiteral("value")}, keyValueRows(s.rows), {0.40, 0.60});
    flow.paragraph(q(s.note));
  }
  if (!data.budget.empty()) budgetTable(flow, data);
  if (!p.end()) return fail(QStringLiteral("write failed"));
  if (QFileInfo(path).size() <= 0) return fail(QStringLiteral("write failed (empty file)"));
  return true;
}

bool writePdfReport(const ReportData& data, const QString& path, QString* error) {
  QString inner, why;
  const bool ok = writeWhole(path, why, [&](const QString& target) { return writePdfReportTo(data, target, &inner); });
  if (!ok && error) *error = path + QStringLiteral(": ") + (why.isEmpty() ? inner : why);
  return ok;
}

bool writePlotImages(const ReportData& data, const QString& dir, ImageFormat format, QStringList* written,
                     QString* error) {
  auto fail = [&](const QString& where, const QString& why) {
    if (error) *error = where + QStringLiteral(": ") + why;
    return false;
  };
  if (!qobject_cast<QGuiApplication*>(QCoreApplication::instance())) return fail(dir, QStringLiteral("needs a QGuiApplication"));
  if (!QDir().mkpath(dir)) return fail(dir, QStringLiteral("cannot create the folder"));
  for (const Figure f : kAllFigures) {
    if (format == ImageFormat::Png) {
      const QString path = QDir(dir).filePath(figureName(f) + QStringLiteral(".png"));
      constexpr int kDpi = 120;
      QImage image(1400, f == Figure::Attitude ? 1100 : 800, QImage::Format_RGB32);
      image.setDotsPerMeterX(static_cast<int>(std::lround(kDpi / 0.0254)));
      image.setDotsPerMeterY(static_cast<int>(std::lround(kDpi / 0.0254)));
      image.fill(Qt::white);
      {
        QPainter p(&image);
        const double pt = kDpi / 72.0;
        paintFigure(p, QRectF(12.0 * pt, 10.0 * pt, image.width() - 24.0 * pt, image.height() - 20.0 * pt), data, f, pt);
      }
      QString why;
      if (!writeWhole(path, why, [&](const QString& target) { return image.save(target, "PNG"); }))
        return fail(path, why.isEmpty() ? QStringLiteral("cannot write") : why);
      if (written) written->push_back(path);
    } else {
      const QString path = QDir(dir).filePath(figureName(f) + QStringLiteral(".svg"));
      constexpr int kDpi = 90;  // QSvgGenerator's default
      const QSize size(1000, f == Figure::Attitude ? 800 : 580);
      QString why = QStringLiteral("write failed");
      auto paint = [&](const QString& target) {
        QSvgGenerator svg;
        svg.setFileName(target);
        svg.setResolution(kDpi);
        svg.setSize(size);
        svg.setViewBox(QRect(QPoint(0, 0), size));
        svg.setTitle(q(data.title) + QStringLiteral(": ") + figureName(f));
        svg.setDescription(q(data.subtitle));
        QPainter p;
        if (!p.begin(&svg)) {
          why = QStringLiteral("cannot open for writing");
          return false;
        }
        const double pt = kDpi / 72.0;
        p.fillRect(QRectF(QPointF(0, 0), QSizeF(size)), Qt::white);
        paintFigure(p, QRectF(12.0 * pt, 10.0 * pt, size.width() - 24.0 * pt, size.height() - 20.0 * pt), data, f, pt);
        return p.end() && QFileInfo(target).size() > 0;
      };
      if (!writeWhole(path, why, paint)) return fail(path, why);
      if (written) written->push_back(path);
    }
  }
  return true;
}

}  // namespace sd::report
