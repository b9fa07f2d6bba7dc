#include "tools/rsms/error_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace rsms::cli {
namespace {

constexpr int kWidth = 900;
constexpr int kPanelHeight = 220;
constexpr int kTop = 40;
constexpr int kLeft = 70;
constexpr int kRight = 20;
constexpr const char* kAngles[3] = {"lag", "flap", "pitch"};

// The vertical range: symmetric, at least the 0.1 deg bound, rounded up to a tenth.
double half_range(const std::vector<PlottedCase>& cases, int k) {
  double m = 0.1;
  for (const auto& c : cases) {
    if (!c.invalid) m = std::max(m, std::abs(c.error_deg[static_cast<std::size_t>(k)]));
  }
  return std::ceil(m * 1.15 * 10.0) / 10.0;
}

struct Geometry {
  int cases;
  double x(int case_number) const {
    return kLeft + (kWidth - kLeft - kRight) * (case_number - 0.5) / std::max(cases, 1);
  }
  static double y(int panel, double v, double range) {
    const double mid = kTop + panel * kPanelHeight + (kPanelHeight - 30) / 2.0;
    return mid - v / range * (kPanelHeight - 40) / 2.0;
  }
};

std::string svg(const std::string& title, const std::vector<PlottedCase>& cases) {
  const Geometry g{static_cast<int>(cases.size())};
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kTop + 3 * kPanelHeight
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << kWidth / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << title << "</text>\n";
  for (int k = 0; k < 3; ++k) {
    const double r = half_range(cases, k);
    auto line = [&](double v, const char* colour, const char* dash) {
      o << "<line x1=\"" << kLeft << "\" x2=\"" << kWidth - kRight << "\" y1=\"" << Geometry::y(k, v, r) << "\" y2=\""
        << Geometry::y(k, v, r) << "\" stroke=\"" << colour << "\"" << dash << "/>\n";
    };
    line(0.0, "black", "");
    for (double b : {0.1, -0.1}) line(b, "#2a7", " stroke-dasharray=\"4 3\"");
    if (r >= 0.5) {
      for (double b : {0.5, -0.5}) line(b, "#c33", " stroke-dasharray=\"6 3\"");
    }
    o << "<text x=\"8\" y=\"" << Geometry::y(k, 0.0, r) + 4 << "\">" << kAngles[k] << " (deg)</text>\n";
    for (double v : {r, -r}) {
      o << "<text x=\"" << kLeft - 6 << "\" y=\"" << Geometry::y(k, v, r) + 4 << "\" text-anchor=\"end\">" << v
        << "</text>\n";
    }
    for (const auto& c : cases) {
      const double x = g.x(c.case_number);
      if (c.invalid) {
        o << "<text x=\"" << x << "\" y=\"" << Geometry::y(k, 0.0, r) + 4
          << "\" text-anchor=\"middle\" fill=\"#c33\">x</text>\n";
        continue;
      }
      const double y = Geometry::y(k, c.error_deg[static_cast<std::size_t>(k)], r);
      o << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << Geometry::y(k, 0.0, r) << "\" y2=\"" << y
        << "\" stroke=\"#36c\" stroke-width=\"3\"/>\n";
      if (c.recovered) o << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\" fill=\"none\" stroke=\"#e80\"/>\n";
    }
  }
  for (const auto& c : cases) {
    if (c.case_number % 5 == 0 || c.case_number == 1) {
      o << "<text x=\"" << g.x(c.case_number) << "\" y=\"" << kTop + 3 * kPanelHeight - 12
        << "\" text-anchor=\"middle\">" << c.case_number << "</text>\n";
    }
  }
  o << "<text x=\"" << kWidth - kRight << "\" y=\"" << kTop + 3 * kPanelHeight - 12
    << "\" text-anchor=\"end\">case (Table 3); dashed: 0.1 deg desired, 0.5 deg mandatory; o RECOVERED, x "
       "INVALID</text>\n</svg>\n";
  return o.str();
}

cv::Mat png(const std::string& title, const std::vector<PlottedCase>& cases) {
  const Geometry g{static_cast<int>(cases.size())};
  cv::Mat img(kTop + 3 * kPanelHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto pt = [](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
  };
  cv::putText(img, title, {kLeft, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
  for (int k = 0; k < 3; ++k) {
    const double r = half_range(cases, k);
    const auto hline = [&](double v, cv::Scalar colour) {
      cv::line(img, pt(kLeft, Geometry::y(k, v, r)), pt(kWidth - kRight, Geometry::y(k, v, r)), colour, 1, cv::LINE_AA);
    };
    hline(0.0, {0, 0, 0});
    for (double b : {0.1, -0.1}) hline(b, {112, 170, 34});
    if (r >= 0.5) {
      for (double b : {0.5, -0.5}) hline(b, {51, 51, 204});
    }
    cv::putText(img, std::string(kAngles[k]) + " deg", pt(4, Geometry::y(k, 0.0, r) + 4), cv::FONT_HERSHEY_SIMPLEX,
                0.45, {0, 0, 0}, 1, cv::LINE_AA);
    char label[32];
    std::snprintf(label, sizeof label, "%+.1f", r);
    cv::putText(img, label, pt(kLeft - 45, Geometry::y(k, r, r) + 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
                cv::LINE_AA);
    for (const auto& c : cases) {
      const double x = g.x(c.case_number);
      if (c.invalid) {
        cv::drawMarker(img, pt(x, Geometry::y(k, 0.0, r)), {51, 51, 204}, cv::MARKER_TILTED_CROSS, 8, 2);
        continue;
      }
      const double y = Geometry::y(k, c.error_deg[static_cast<std::size_t>(k)], r);
      cv::line(img, pt(x, Geometry::y(k, 0.0, r)), pt(x, y), {204, 102, 51}, 3);
      if (c.recovered) cv::circle(img, pt(x, y), 5, {0, 136, 238}, 1, cv::LINE_AA);
    }
  }
  for (const auto& c : cases) {
    if (c.case_number % 5 == 0 || c.case_number == 1) {
      cv::putText(img, std::to_string(c.case_number), pt(g.x(c.case_number) - 6, kTop + 3 * kPanelHeight - 10),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
    }
  }
  return img;
}

}  // namespace

void write_error_plot(const std::string& path, const std::string& title, const std::vector<PlottedCase>& cases) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  if (ext == ".svg") {
    std::ofstream out(path);
    if (!(out << svg(title, cases))) throw std::runtime_error(path + ": cannot write the plot");
  } else if (ext == ".png") {
    if (!cv::imwrite(path, png(title, cases))) throw std::runtime_error(path + ": cannot write the plot");
  } else {
    throw std::runtime_error("--plot " + path + ": the file must end in .svg or .png");
  }
}

}  // namespace rsms::cli
