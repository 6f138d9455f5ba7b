#pragma once
// A minimal line-plot writer for the examples: one SVG per figure, one or more panels stacked
// vertically, each with named series sharing the time axis. Enough to look at a run without
// any plotting package.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace examples {

struct Series {
  std::string name;
  std::vector<double> y;
};

struct Panel {
  std::string title, y_label;
  std::vector<Series> series;
};

inline bool write_svg(const std::string& path, const std::string& title, const std::vector<double>& t,
                      const std::vector<Panel>& panels) {
  const double w = 900, ph = 240, left = 70, right = 170, top = 40, gap = 50;
  const double h = top + panels.size() * (ph + gap);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  static const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};
  std::fprintf(f, "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='sans-serif' font-size='12'>\n", w, h);
  std::fprintf(f, "<rect width='100%%' height='100%%' fill='white'/>\n<text x='%.0f' y='22' font-size='15'>%s</text>\n", left, title.c_str());
  const double t0 = t.empty() ? 0 : t.front(), t1 = t.empty() ? 1 : t.back();
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const Panel& pn = panels[p];
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& s : pn.series)
      for (double v : s.y)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(lo < hi)) lo -= 1, hi += 1;
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
    const double y0 = top + p * (ph + gap), x0 = left, pw = w - left - right;
    auto X = [&](double tv) { return x0 + (tv - t0) / (t1 - t0) * pw; };
    auto Y = [&](double v) { return y0 + ph - (v - lo) / (hi - lo) * ph; };
    std::fprintf(f, "<rect x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='none' stroke='#444'/>\n", x0, y0, pw, ph);
    std::fprintf(f, "<text x='%.1f' y='%.1f'>%s</text>\n", x0, y0 - 6, pn.title.c_str());
    for (int k = 0; k <= 4; ++k) {
      double v = lo + (hi - lo) * k / 4, tv = t0 + (t1 - t0) * k / 4;
      std::fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='end'>%.3g</text>\n", x0 - 4, Y(v) + 4, v);
      std::fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='middle'>%.3g</text>\n", X(tv), y0 + ph + 14, tv);
    }
    std::fprintf(f, "<text x='14' y='%.1f' transform='rotate(-90 14 %.1f)' text-anchor='middle'>%s</text>\n", y0 + ph / 2, y0 + ph / 2, pn.y_label.c_str());
    for (std::size_t s = 0; s < pn.series.size(); ++s) {
      const auto& sr = pn.series[s];
      const char* c = kColors[s % 6];
      std::fprintf(f, "<polyline fill='none' stroke='%s' stroke-width='1.3' points='", c);
      std::size_t step = std::max<std::size_t>(1, sr.y.size() / 1500);  // at most ~1500 points
      for (std::size_t i = 0; i < sr.y.size() && i < t.size(); i += step)
        if (std::isfinite(sr.y[i])) std::fprintf(f, "%.1f,%.1f ", X(t[i]), Y(sr.y[i]));
      std::fprintf(f, "'/>\n<text x='%.1f' y='%.1f' fill='%s'>%s</text>\n", x0 + pw + 8, y0 + 16 + 16.0 * s, c, sr.name.c_str());
    }
  }
  std::fprintf(f, "</svg>\n");
  return std::fclose(f) == 0;
}

}  // namespace examples
