#include "core/batch/report_figure.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace scs::batch {
namespace {

struct Rgb {
  int r, g, b;
};
// Blue for the first series, red for the second: the arbitration paper's beginner/expert.
constexpr Rgb kPalette[] = {{52, 101, 164}, {204, 0, 0}, {78, 154, 6}, {245, 121, 0}};
constexpr Rgb kBlack{0, 0, 0}, kGrey{160, 160, 160};

// What both renderers draw: the figure laid out once, in pixels, y down.
struct Line {
  double x0, y0, x1, y1;
  Rgb color;
  double width;
};
struct Rect {
  double x, y, w, h;
  Rgb fill, stroke;
};
struct Text {
  double x, y;
  std::string text;
  double size_px;
  int anchor;  // -1 start, 0 middle, 1 end
};
struct Layout {
  int width = 800, height = 480;
  std::vector<Rect> rects;
  std::vector<Line> lines;
  std::vector<Text> texts;
};

// The top of the value axis: a round number above every value drawn.
double axis_top(const Figure& f) {
  if (f.y_max) return *f.y_max;
  double top = 0.0;
  for (const FigureSeries& s : f.series) {
    for (const FigureCell& c : s.cells) {
      if (c.box) {
        top = std::max({top, c.box->whisker_high, c.box->q3});
        for (double o : c.box->outliers) top = std::max(top, o);
      }
      if (c.bar) top = std::max(top, *c.bar + c.err);
    }
  }
  if (top <= 0.0) return 1.0;
  const double step = std::pow(10.0, std::floor(std::log10(top)));
  for (double m : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0}) {
    if (m * step >= top * 1.05) return m * step;
  }
  return 10.0 * step;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void draw_cell(Layout& l, const FigureCell& c, double x, double w, Rgb color,
               const std::function<double(double)>& y_of) {
  if (c.box) {
    const study::BoxStats& b = *c.box;
    const double xm = x + w / 2;
    l.lines.push_back({xm, y_of(b.whisker_low), xm, y_of(b.q1), kBlack, 1});
    l.lines.push_back({xm, y_of(b.q3), xm, y_of(b.whisker_high), kBlack, 1});
    l.lines.push_back(
        {x + w / 4, y_of(b.whisker_low), x + 3 * w / 4, y_of(b.whisker_low), kBlack, 1});
    l.lines.push_back(
        {x + w / 4, y_of(b.whisker_high), x + 3 * w / 4, y_of(b.whisker_high), kBlack, 1});
    l.rects.push_back({x, y_of(b.q3), w, std::max(1.0, y_of(b.q1) - y_of(b.q3)), color, kBlack});
    l.lines.push_back({x, y_of(b.median), x + w, y_of(b.median), kBlack, 2});
    for (double o : b.outliers) {
      l.rects.push_back({xm - 2, y_of(o) - 2, 4, 4, {255, 255, 255}, kBlack});
    }
  } else if (c.bar) {
    l.rects.push_back({x, y_of(*c.bar), w, std::max(1.0, y_of(0.0) - y_of(*c.bar)), color, kBlack});
    if (c.err > 0.0) {
      const double xm = x + w / 2;
      l.lines.push_back({xm, y_of(*c.bar - c.err), xm, y_of(*c.bar + c.err), kBlack, 1});
      for (double v : {*c.bar - c.err, *c.bar + c.err}) {
        l.lines.push_back({x + w / 4, y_of(v), x + 3 * w / 4, y_of(v), kBlack, 1});
      }
    }
  }
}

Layout layout(const Figure& f) {
  Layout l;
  l.width = std::max(800, 125 * static_cast<int>(f.categories.size()) + 90);
  const double left = 70, right = l.width - 20.0, top = 50, bottom = l.height - 80.0;
  const double y_max = axis_top(f);
  const auto y_of = [&](double v) {
    return bottom - (std::clamp(v, 0.0, y_max) / y_max) * (bottom - top);
  };
  l.texts.push_back({l.width / 2.0, 22, f.title, 16, 0});
  l.texts.push_back({8, 40, f.y_label, 12, -1});
  for (int k = 0; k <= 5; ++k) {
    const double v = y_max * k / 5;
    l.lines.push_back({left, y_of(v), right, y_of(v), kGrey, 0.5});
    l.texts.push_back({left - 6, y_of(v) + 4, number(v), 11, 1});
  }
  l.lines.push_back({left, top, left, bottom, kBlack, 1});
  l.lines.push_back({left, bottom, right, bottom, kBlack, 1});
  const std::size_t n_cat = std::max<std::size_t>(1, f.categories.size());
  const std::size_t n_ser = std::max<std::size_t>(1, f.series.size());
  const double slot = (right - left) / static_cast<double>(n_cat);
  const double w = slot * 0.7 / static_cast<double>(n_ser);
  for (std::size_t c = 0; c < f.categories.size(); ++c) {
    const double x0 = left + slot * static_cast<double>(c) + slot * 0.15;
    l.texts.push_back(
        {left + slot * (static_cast<double>(c) + 0.5), bottom + 18, f.categories[c], 11, 0});
    for (std::size_t s = 0; s < f.series.size(); ++s) {
      if (c >= f.series[s].cells.size()) continue;
      draw_cell(l, f.series[s].cells[c], x0 + w * static_cast<double>(s), w * 0.9,
                kPalette[s % std::size(kPalette)], y_of);
    }
  }
  for (std::size_t s = 0; s < f.series.size(); ++s) {
    const double x = left + 140.0 * static_cast<double>(s);
    l.rects.push_back({x, l.height - 34.0, 14, 14, kPalette[s % std::size(kPalette)], kBlack});
    l.texts.push_back({x + 20, l.height - 22.0, f.series[s].name, 12, -1});
  }
  return l;
}

std::string escaped(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '&') {
      out += "&amp;";
    } else if (ch == '<') {
      out += "&lt;";
    } else if (ch == '>') {
      out += "&gt;";
    } else {
      out += ch;
    }
  }
  return out;
}

std::string rgb(Rgb c) {
  return "rgb(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + ")";
}

cv::Scalar bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }

cv::Mat raster(const Layout& l) {
  cv::Mat img(l.height, l.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto pt = [](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
  };
  for (const Rect& r : l.rects) {
    cv::rectangle(img, pt(r.x, r.y), pt(r.x + r.w, r.y + r.h), bgr(r.fill), cv::FILLED);
    cv::rectangle(img, pt(r.x, r.y), pt(r.x + r.w, r.y + r.h), bgr(r.stroke), 1);
  }
  for (const Line& ln : l.lines) {
    cv::line(img, pt(ln.x0, ln.y0), pt(ln.x1, ln.y1), bgr(ln.color),
             std::max(1, static_cast<int>(std::lround(ln.width))), cv::LINE_AA);
  }
  for (const Text& t : l.texts) {
    // Hershey simplex: about 22 px tall at scale 1.
    const double scale = t.size_px / 22.0;
    int baseline = 0;
    const cv::Size size = cv::getTextSize(t.text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
    const double x = t.anchor < 0 ? t.x : t.anchor == 0 ? t.x - size.width / 2.0 : t.x - size.width;
    cv::putText(img, t.text, pt(x, t.y), cv::FONT_HERSHEY_SIMPLEX, scale, bgr(kBlack), 1,
                cv::LINE_AA);
  }
  return img;
}

}  // namespace

std::string figure_svg(const Figure& f) {
  const Layout l = layout(f);
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << l.width << "\" height=\"" << l.height
    << "\" viewBox=\"0 0 " << l.width << " " << l.height << "\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const Rect& r : l.rects) {
    s << "<rect x=\"" << r.x << "\" y=\"" << r.y << "\" width=\"" << r.w << "\" height=\"" << r.h
      << "\" fill=\"" << rgb(r.fill) << "\" stroke=\"" << rgb(r.stroke) << "\"/>\n";
  }
  for (const Line& ln : l.lines) {
    s << "<line x1=\"" << ln.x0 << "\" y1=\"" << ln.y0 << "\" x2=\"" << ln.x1 << "\" y2=\"" << ln.y1
      << "\" stroke=\"" << rgb(ln.color) << "\" stroke-width=\"" << ln.width << "\"/>\n";
  }
  for (const Text& t : l.texts) {
    s << "<text x=\"" << t.x << "\" y=\"" << t.y << "\" font-family=\"sans-serif\" font-size=\""
      << t.size_px << "\" text-anchor=\""
      << (t.anchor < 0    ? "start"
          : t.anchor == 0 ? "middle"
                          : "end")
      << "\">" << escaped(t.text) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

Expected<void> write_figure(const Figure& f, const std::string& stem) {
  const std::string svg_path = stem + ".svg", png_path = stem + ".png";
  std::ofstream svg(svg_path, std::ios::binary);
  svg << figure_svg(f);
  if (!svg.flush()) return Diagnostic{svg_path, 0, 0, "cannot write the figure", ""};
  const cv::Mat img = raster(layout(f));
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(img.cols);
  png.height = static_cast<png_uint_32>(img.rows);
  png.format = PNG_FORMAT_BGR;
  if (png_image_write_to_file(&png, png_path.c_str(), 0, img.data,
                              static_cast<png_int_32>(img.step[0]), nullptr) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    return Diagnostic{png_path, 0, 0, "cannot write the figure: " + why, ""};
  }
  return {};
}

}  // namespace scs::batch
