// The report end to end: `strapdown export RUN --pdf --png --svg` on a simulated run folder, the PDF
// rendered back with pdftoppm (when installed) and every page, PNG and SVG checked for ink.

#include <gtest/gtest.h>

#include <QImage>
#include <QPainter>
#include <QSvgRenderer>
#include <cstdlib>
#include <filesystem>

#include "report/pdf_report.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/run_test_util.hpp"

using namespace sd;

namespace {

// Fraction of pixels that are clearly not white. A page with only the header and footer lines has
// about 0.1 % ink at 30 dpi; a plot or a table page has several percent.
double inkFraction(const QImage& image) {
  const QImage img = image.convertToFormat(QImage::Format_RGB32);
  std::size_t ink = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      if (qGray(img.pixel(x, y)) < 200) ++ink;
    }
  }
  return static_cast<double>(ink) / (static_cast<double>(img.width()) * img.height());
}

// Pixels of the annotation colour (orange, kAnnotation in report/plot_painter.cpp) or its shading.
std::size_t orangePixels(const QImage& image) {
  const QImage img = image.convertToFormat(QImage::Format_RGB32);
  std::size_t n = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const QRgb c = img.pixel(x, y);
      if (qRed(c) > 180 && qGreen(c) > 70 && qGreen(c) < 190 && qBlue(c) < 80) ++n;
    }
  }
  return n;
}

struct Exported {
  std::string dir, pdf, png, svg;
  test::CliResult result;
};

const Exported& exported() {
  static const Exported e = [] {
    Exported x;
    x.dir = test::writeSimulatedRun("report_run");
    x.pdf = test::scratchPath("report.pdf");
    x.png = test::scratchPath("report_png");
    x.svg = test::scratchPath("report_svg");
    x.result = test::runCli({"export", x.dir, "--aiding", "zupt", "--pdf", x.pdf, "--png", x.png, "--svg", x.svg});
    return x;
  }();
  return e;
}

}  // namespace

TEST(PdfReport, ExportWritesThePdfAndThePlots) {
  const Exported& e = exported();
  ASSERT_EQ(e.result.code, 0) << e.result.err;
  EXPECT_NE(e.result.out.find("report       " + e.pdf), std::string::npos) << e.result.out;
  const std::string pdf = test::readFile(e.pdf);
  ASSERT_GT(pdf.size(), 10000u);
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  for (const char* name : {"attitude", "velocity", "position", "track"}) {
    EXPECT_TRUE(std::filesystem::exists(e.png + "/" + name + ".png")) << name;
    EXPECT_TRUE(std::filesystem::exists(e.svg + "/" + name + ".svg")) << name;
  }
  // Each written whole through a partial file renamed into place: none is left behind.
  for (const std::string& dir : {e.png, e.svg, std::filesystem::path(e.pdf).parent_path().string()})
    for (const auto& f : std::filesystem::directory_iterator(dir))
      EXPECT_EQ(f.path().filename().string().find(".partial-"), std::string::npos) << f.path();
}

TEST(PdfReport, PagesRenderAndAreNotBlank) {
#ifndef STRAPDOWN_PDFTOPPM
  FAIL() << "pdftoppm (poppler-utils) not found at configure time: scripts/setup-deps.sh installs it";
#else
  const Exported& e = exported();
  ASSERT_EQ(e.result.code, 0) << e.result.err;
  const std::string prefix = test::scratchPath("report_page");
  const std::string cmd = std::string(STRAPDOWN_PDFTOPPM) + " -png -r 30 '" + e.pdf + "' '" + prefix + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // Summary + track, attitude, velocity + position, then the tables (one or two pages). A page with
  // only the header and footer lines has ~0.2 % ink at 30 dpi; plot pages have several percent.
  int pages = 0;
  for (int k = 1; k <= 9; ++k) {
    const std::string page = prefix + "-" + std::to_string(k) + ".png";
    if (!std::filesystem::exists(page)) break;
    ++pages;
    QImage img(QString::fromStdString(page));
    ASSERT_FALSE(img.isNull()) << page;
    EXPECT_GT(inkFraction(img), k <= 3 ? 0.02 : 0.008) << page << " looks blank";
    // Annotations on the time plots (pages 2, 3): dashed marker lines across each plot.
    if (k == 2 || k == 3) {
      EXPECT_GT(orangePixels(img), 20u) << page << ": annotations not drawn";
    }
  }
  EXPECT_GE(pages, 4);
  EXPECT_LE(pages, 5);
#endif
}

TEST(PdfReport, PngAndSvgPlotsHaveInkAndAnnotations) {
  const Exported& e = exported();
  ASSERT_EQ(e.result.code, 0) << e.result.err;
  for (const char* name : {"attitude", "velocity", "position", "track"}) {
    const QImage png(QString::fromStdString(e.png + "/" + name + ".png"));
    ASSERT_FALSE(png.isNull()) << name;
    EXPECT_EQ(png.width(), 1400) << name;
    EXPECT_GT(inkFraction(png), 0.01) << name;
    EXPECT_GT(orangePixels(png), 50u) << name << ": annotations not drawn";

    const std::string svg_path = e.svg + "/" + name + ".svg";
    const std::string svg = test::readFile(svg_path);
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_NE(svg.find(std::string(name) == "track" ? "east [m]" : "device time [s]"), std::string::npos) << name;
    report::GuiAppScope gui;  // QSvgRenderer draws text
    QSvgRenderer renderer(QString::fromStdString(svg_path));
    ASSERT_TRUE(renderer.isValid()) << name;
    QImage img(700, 450, QImage::Format_RGB32);
    img.fill(Qt::white);
    {
      QPainter p(&img);
      renderer.render(&p);
    }
    EXPECT_GT(inkFraction(img), 0.01) << name;
    EXPECT_GT(orangePixels(img), 20u) << name;
    // To look at the SVG as Qt draws it: STRAPDOWN_TEST_RENDER_DIR=/tmp/x ./test_report
    if (const char* keep = std::getenv("STRAPDOWN_TEST_RENDER_DIR")) {
      img.save(QString::fromLocal8Bit(keep) + QStringLiteral("/") + QString::fromLatin1(name) + QStringLiteral("_svg.png"));
    }
  }
}

TEST(PdfReport, UnwritableOutputsAreReported) {
  const std::string run = test::writeSimulatedRun("report_run_bad");
  auto r = test::runCli({"export", run, "--pdf", "/nonexistent-dir/x.pdf"});
  EXPECT_EQ(r.code, 1);
  // Refused before the run is processed (docs/cli.md, "Outputs").
  EXPECT_NE(r.err.find("--pdf /nonexistent-dir/x.pdf: no such directory /nonexistent-dir"), std::string::npos) << r.err;
  const std::string file = test::writeFile("not_a_dir", "x");
  r = test::runCli({"export", run, "--png", file + "/plots"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--png " + file + "/plots: " + file + " is not a directory"), std::string::npos) << r.err;
}

TEST(PdfReport, PlainFileWithoutRunMetadata) {
  // A plain IMU file (no run.json): the report still has every page; the sections say where their
  // values come from. 40 samples: the tables fit on one page.
  const std::string pdf = test::scratchPath("plain.pdf");
  const auto r = test::runCli({"export", test::testData("increments_sample.txt"), "--format", "increments",
                               "--init-lla", "40.75,-89.67,250", "--pdf", pdf, "--from", "0.05"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(test::readFile(pdf).rfind("%PDF-", 0), 0u);
#ifdef STRAPDOWN_PDFTOPPM
  const std::string prefix = test::scratchPath("plain_page");
  const std::string cmd = std::string(STRAPDOWN_PDFTOPPM) + " -png -r 20 '" + pdf + "' '" + prefix + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_TRUE(std::filesystem::exists(prefix + "-4.png"));
  EXPECT_FALSE(std::filesystem::exists(prefix + "-5.png"));
#endif
}
