#include "rwtacho/analysis/svg_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace rwtacho::analysis {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string label(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// About five round tick values covering [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  std::vector<double> out;
  const double span = hi - lo;
  if (!(span > 0.0)) {
    return {lo};
  }
  const double raw = span / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  const double step = (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0) * mag;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * span && out.size() < 20; t += step) {
    out.push_back(std::fabs(t) < 1e-12 * span ? 0.0 : t);
  }
  return out;
}

}  // namespace

std::string escapeXml(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string renderSvg(const Chart& c) {
  const double left = 70.0, right = 170.0, top = 30.0, bottom = 45.0;
  const double pw = c.width - left - right;
  const double ph = c.height - top - bottom;
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  bool bars = false;
  for (const auto& s : c.series) {
    bars = bars || s.style == ChartSeries::Style::Bars;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double e = i < s.err.size() ? std::max(0.0, s.err[i]) : 0.0;
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (c.logY && s.y[i] - e <= 0.0 && s.y[i] <= 0.0)) {
        continue;
      }
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      const double yl = c.logY && s.y[i] - e <= 0.0 ? s.y[i] : s.y[i] - e;
      ylo = std::min(ylo, yl);
      yhi = std::max(yhi, s.y[i] + e);
    }
  }
  if (!std::isfinite(xlo)) {
    xlo = 0.0, xhi = 1.0, ylo = 0.0, yhi = 1.0;
  }
  if (bars) {
    xlo -= 0.6;
    xhi += 0.6;
    ylo = c.logY ? ylo : std::min(0.0, ylo);
  }
  if (!(xhi > xlo)) {
    xlo -= 0.5, xhi += 0.5;
  }
  if (c.logY) {
    ylo = std::log10(ylo), yhi = std::log10(yhi);
  }
  if (!(yhi > ylo)) {
    ylo -= 0.5, yhi += 0.5;
  }
  const double pad = 0.05 * (yhi - ylo);
  yhi += pad;
  ylo -= c.logY || ylo != 0.0 ? pad : 0.0;
  auto X = [&](double x) { return left + (x - xlo) / (xhi - xlo) * pw; };
  auto Y = [&](double y) {
    const double v = c.logY ? std::log10(std::max(y, 1e-300)) : y;
    return top + (1.0 - (v - ylo) / (yhi - ylo)) * ph;
  };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" role=\"img\" aria-label=\"" << escapeXml(c.title)
    << "\" width=\"" << c.width << "\" height=\"" << c.height << "\" viewBox=\"0 0 " << c.width << " " << c.height
    << "\">\n<rect x=\"0\" y=\"0\" width=\"" << c.width << "\" height=\"" << c.height << "\" fill=\"#fff\"/>\n";
  o << "<text x=\"" << num(left) << "\" y=\"18\" font-size=\"14\" font-weight=\"bold\">" << escapeXml(c.title)
    << "</text>\n";
  // axes and ticks
  o << "<g stroke=\"#999\" stroke-width=\"1\"><line x1=\"" << num(left) << "\" y1=\"" << num(top + ph) << "\" x2=\""
    << num(left + pw) << "\" y2=\"" << num(top + ph) << "\"/><line x1=\"" << num(left) << "\" y1=\"" << num(top)
    << "\" x2=\"" << num(left) << "\" y2=\"" << num(top + ph) << "\"/></g>\n<g font-size=\"11\" fill=\"#333\">\n";
  if (!c.categories.empty()) {
    for (std::size_t i = 0; i < c.categories.size(); ++i) {
      o << "<text x=\"" << num(X(static_cast<double>(i))) << "\" y=\"" << num(top + ph + 16)
        << "\" text-anchor=\"middle\">" << escapeXml(c.categories[i]) << "</text>\n";
    }
  } else {
    for (double t : ticks(xlo, xhi)) {
      o << "<text x=\"" << num(X(t)) << "\" y=\"" << num(top + ph + 16) << "\" text-anchor=\"middle\">" << label(t)
        << "</text>\n";
    }
  }
  for (double t : ticks(ylo, yhi)) {
    const double v = c.logY ? std::pow(10.0, t) : t;
    if (c.logY && std::fabs(t - std::round(t)) > 1e-9) {
      continue;  // decades only
    }
    o << "<line x1=\"" << num(left) << "\" y1=\"" << num(Y(v)) << "\" x2=\"" << num(left + pw) << "\" y2=\""
      << num(Y(v)) << "\" stroke=\"#eee\"/><text x=\"" << num(left - 6) << "\" y=\"" << num(Y(v) + 4)
      << "\" text-anchor=\"end\">" << label(v) << "</text>\n";
  }
  o << "<text x=\"" << num(left + pw / 2) << "\" y=\"" << num(c.height - 8.0) << "\" text-anchor=\"middle\">"
    << escapeXml(c.xLabel) << "</text>\n<text transform=\"translate(14," << num(top + ph / 2)
    << ") rotate(-90)\" text-anchor=\"middle\">" << escapeXml(c.yLabel) << "</text>\n</g>\n";
  // series
  std::size_t nBars = 0;
  for (const auto& s : c.series) {
    nBars += s.style == ChartSeries::Style::Bars ? 1U : 0U;
  }
  const double barSlot = pw / (xhi - xlo) * 0.8;
  std::size_t barIndex = 0;
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const auto& s = c.series[k];
    const std::size_t n = std::min(s.x.size(), s.y.size());
    o << "<g class=\"series\" data-name=\"" << escapeXml(s.name) << "\">";
    if (s.style == ChartSeries::Style::Line || s.style == ChartSeries::Style::Steps) {
      o << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"1.5\""
        << (s.dashed ? " stroke-dasharray=\"5,3\"" : "") << " points=\"";
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.y[i]) || (c.logY && s.y[i] <= 0.0)) {
          continue;
        }
        if (s.style == ChartSeries::Style::Steps && i > 0) {
          o << num(X(s.x[i - 1])) << "," << num(Y(s.y[i])) << " ";
        }
        o << num(X(s.x[i])) << "," << num(Y(s.y[i])) << " ";
      }
      o << "\"/>";
      for (std::size_t i = 0; i < n && n <= 2; ++i) {  // a line of one or two points: mark them
        o << "<circle cx=\"" << num(X(s.x[i])) << "\" cy=\"" << num(Y(s.y[i])) << "\" r=\"3\" fill=\"" << s.color
          << "\"/>";
      }
    } else if (s.style == ChartSeries::Style::Points) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.y[i])) {
          continue;
        }
        if (i < s.err.size() && s.err[i] > 0.0) {
          o << "<line x1=\"" << num(X(s.x[i])) << "\" y1=\"" << num(Y(s.y[i] - s.err[i])) << "\" x2=\""
            << num(X(s.x[i])) << "\" y2=\"" << num(Y(s.y[i] + s.err[i])) << "\" stroke=\"" << s.color << "\"/>";
        }
        o << "<circle cx=\"" << num(X(s.x[i])) << "\" cy=\"" << num(Y(s.y[i])) << "\" r=\"3\" fill=\"" << s.color
          << "\"/>";
      }
    } else {
      const double w = barSlot / static_cast<double>(std::max<std::size_t>(1, nBars));
      const double shift = (static_cast<double>(barIndex) - 0.5 * static_cast<double>(nBars - 1)) * w;
      const double base = c.logY ? std::pow(10.0, ylo) : std::max(0.0, ylo);
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.y[i])) {
          continue;
        }
        const double y0 = Y(base);
        const double y1 = Y(s.y[i]);
        o << "<rect x=\"" << num(X(s.x[i]) + shift - 0.45 * w) << "\" y=\"" << num(std::min(y0, y1)) << "\" width=\""
          << num(0.9 * w) << "\" height=\"" << num(std::fabs(y0 - y1)) << "\" fill=\"" << s.color << "\"/>";
      }
      ++barIndex;
    }
    // legend
    const double ly = top + 14.0 + 18.0 * static_cast<double>(k);
    o << "<rect x=\"" << num(left + pw + 12) << "\" y=\"" << num(ly - 9) << "\" width=\"14\" height=\"10\" fill=\""
      << s.color << "\"/><text x=\"" << num(left + pw + 32) << "\" y=\"" << num(ly) << "\" font-size=\"11\">"
      << escapeXml(s.name) << "</text></g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace rwtacho::analysis
