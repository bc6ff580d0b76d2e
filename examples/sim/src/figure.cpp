#include "followahead/sim/figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "followahead/occupancy_grid.hpp"
#include "text.hpp"

namespace followahead::sim {

cv::Scalar rainbow(double f) {
  f = std::clamp(f, 0.0, 1.0);
  // HSV with hue from 270 deg (purple) down to 0 deg (red), full saturation and value.
  const double hue = 270.0 * (1.0 - f) / 60.0;
  const int sector = static_cast<int>(std::floor(hue)) % 6;
  const double frac = hue - std::floor(hue);
  const double q = 1.0 - frac, p = frac;
  double r = 0, g = 0, b = 0;
  switch (sector) {
    case 0:
      r = 1, g = p, b = 0;
      break;
    case 1:
      r = q, g = 1, b = 0;
      break;
    case 2:
      r = 0, g = 1, b = p;
      break;
    case 3:
      r = 0, g = q, b = 1;
      break;
    case 4:
      r = p, g = 0, b = 1;
      break;
    default:
      r = 1, g = 0, b = q;
      break;
  }
  return cv::Scalar(255 * b, 255 * g, 255 * r);
}

namespace {

struct Frame {
  double min_x, max_y, scale;
  cv::Point px(double x, double y) const {
    return cv::Point(static_cast<int>(std::lround((x - min_x) * scale)),
                     static_cast<int>(std::lround((max_y - y) * scale)));
  }
};

TimedPose traceAt(const std::vector<TimedPose>& trace, double t) {
  auto it =
      std::lower_bound(trace.begin(), trace.end(), t, [](const TimedPose& p, double v) { return p.t < v; });
  if (it == trace.end()) return trace.back();
  return *it;
}

void arrow(cv::Mat& img, const Frame& fr, double x, double y, double th, double len) {
  cv::arrowedLine(img, fr.px(x, y), fr.px(x + len * std::cos(th), y + len * std::sin(th)),
                  cv::Scalar(0, 150, 0), 2, cv::LINE_AA, 0, 0.3);
}

}  // namespace

cv::Mat drawRun(const RunResult& run, const World& world, const FigureOptions& opt) {
  if (run.robot_trace.empty() || run.steps.empty()) throw std::invalid_argument("drawRun: empty run");
  const double t_end = run.robot_trace.back().t;
  double min_x = 1e18, min_y = 1e18, max_x = -1e18, max_y = -1e18;
  auto grow = [&](double x, double y) {
    min_x = std::min(min_x, x), max_x = std::max(max_x, x), min_y = std::min(min_y, y),
    max_y = std::max(max_y, y);
  };
  for (const TimedPose& p : run.robot_trace) grow(p.x, p.y);
  for (const StepRecord& s : run.steps) grow(s.person.x, s.person.y);
  min_x -= opt.margin, min_y -= opt.margin, max_x += opt.margin, max_y += opt.margin;
  const double scale = std::min(opt.pixels_per_metre, opt.max_side / std::max(max_x - min_x, max_y - min_y));
  const int w = std::max(1, static_cast<int>(std::ceil((max_x - min_x) * scale)));
  const int h = std::max(1, static_cast<int>(std::ceil((max_y - min_y) * scale)));
  const Frame fr{min_x, max_y, scale};

  cv::Mat plot(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  if (const auto* grid = dynamic_cast<const OccupancyGrid*>(&world)) {
    for (int v = 0; v < h; ++v) {
      auto* row = plot.ptr<cv::Vec3b>(v);
      for (int u = 0; u < w; ++u) {
        const double x = min_x + (u + 0.5) / scale, y = max_y - (v + 0.5) / scale;
        const Eigen::Vector2i c = grid->worldToCell(x, y);
        const CellState s = grid->cell(c.x(), c.y());
        if (s == CellState::Occupied)
          row[u] = cv::Vec3b(40, 40, 40);
        else if (s == CellState::Unknown)
          row[u] = cv::Vec3b(190, 190, 190);
      }
    }
  }
  // 1 m grid, faint, on free space only (drawn on a layer, then kept where the map is white).
  cv::Mat grid_layer = plot.clone();
  for (double x = std::ceil(min_x); x <= max_x; x += 1.0)
    cv::line(grid_layer, fr.px(x, min_y), fr.px(x, max_y), cv::Scalar(225, 225, 225), 1);
  for (double y = std::ceil(min_y); y <= max_y; y += 1.0)
    cv::line(grid_layer, fr.px(min_x, y), fr.px(max_x, y), cv::Scalar(225, 225, 225), 1);
  cv::Mat white;
  cv::inRange(plot, cv::Scalar(255, 255, 255), cv::Scalar(255, 255, 255), white);
  grid_layer.copyTo(plot, white);

  // Person: a rainbow line through the scored steps at 0.5 s and the finer trace in between.
  for (std::size_t i = 1; i < run.steps.size(); ++i) {
    const StepRecord& a = run.steps[i - 1];
    const StepRecord& b = run.steps[i];
    cv::line(plot, fr.px(a.person.x, a.person.y), fr.px(b.person.x, b.person.y), rainbow(b.t / t_end), 3,
             cv::LINE_AA);
  }
  // Robot: rainbow points.
  const int every = std::max(1, opt.robot_every);
  for (std::size_t i = 0; i < run.robot_trace.size(); i += static_cast<std::size_t>(every)) {
    const TimedPose& p = run.robot_trace[i];
    cv::circle(plot, fr.px(p.x, p.y), 3, rainbow(p.t / t_end), cv::FILLED, cv::LINE_AA);
  }
  // Contacts.
  for (const StepRecord& s : run.steps)
    if (s.in_collision)
      cv::drawMarker(plot, fr.px(s.robot.x, s.robot.y), cv::Scalar(0, 0, 255), cv::MARKER_TILTED_CROSS, 12,
                     2);
  // Arrows: robot and person orientation at the chosen times.
  for (double ta : opt.arrows_at) {
    const TimedPose r = traceAt(run.robot_trace, ta);
    auto it = std::min_element(
        run.steps.begin(), run.steps.end(),
        [&](const StepRecord& a, const StepRecord& b) { return std::abs(a.t - ta) < std::abs(b.t - ta); });
    arrow(plot, fr, r.x, r.y, r.theta, 0.6);
    arrow(plot, fr, it->person.x, it->person.y, it->person.theta, 0.6);
    cv::putText(plot, fmt("%.0f s", ta), fr.px(it->person.x, it->person.y) + cv::Point(6, 16),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 110, 0), 1, cv::LINE_AA);
  }
  // Start markers: robot square, person circle.
  cv::rectangle(plot, fr.px(run.robot_trace[0].x, run.robot_trace[0].y) - cv::Point(5, 5),
                fr.px(run.robot_trace[0].x, run.robot_trace[0].y) + cv::Point(5, 5), cv::Scalar(0, 0, 0), 1);
  cv::circle(plot, fr.px(run.steps[0].person.x, run.steps[0].person.y), 6, cv::Scalar(0, 0, 0), 1,
             cv::LINE_AA);
  // 1 m scale bar.
  const cv::Point sb(10, h - 12);
  cv::line(plot, sb, sb + cv::Point(static_cast<int>(scale), 0), cv::Scalar(0, 0, 0), 2);
  cv::putText(plot, "1 m", sb + cv::Point(static_cast<int>(scale) + 5, 4), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::rectangle(plot, cv::Point(0, 0), cv::Point(w - 1, h - 1), cv::Scalar(0, 0, 0), 1);

  // Canvas: title above, colour bar right.
  const int title_h = 44, bar_w = 80, pad = 10;
  const int ch = std::max(h, 200) + title_h + pad;
  // At least wide enough for the title and the metrics line.
  cv::Mat canvas(ch, std::max(w + bar_w + 2 * pad, 470), CV_8UC3, cv::Scalar(255, 255, 255));
  plot.copyTo(canvas(cv::Rect(pad, title_h, w, h)));
  cv::putText(canvas, opt.title, cv::Point(pad, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  const RunMetrics& m = run.metrics;
  const std::string sub = "R = " + fmt("%.2f", m.reward_sum) + "   d = " + fmt("%.2f", m.distance_mean) +
                          " m   alpha = " + fmt("%.0f", m.alpha_mean) + " deg   contacts " +
                          std::to_string(m.collisions);
  cv::putText(canvas, sub, cv::Point(pad, 36), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(60, 60, 60), 1,
              cv::LINE_AA);
  const int bx = pad + w + 14, by0 = title_h + 10, bh = std::max(h, 200) - 20;
  for (int i = 0; i < bh; ++i)
    cv::line(canvas, cv::Point(bx, by0 + i), cv::Point(bx + 16, by0 + i),
             rainbow(1.0 - static_cast<double>(i) / (bh - 1)));
  cv::rectangle(canvas, cv::Point(bx, by0), cv::Point(bx + 16, by0 + bh - 1), cv::Scalar(0, 0, 0), 1);
  for (int k = 0; k <= 4; ++k) {
    const int y = by0 + bh - 1 - k * (bh - 1) / 4;
    cv::line(canvas, cv::Point(bx + 16, y), cv::Point(bx + 20, y), cv::Scalar(0, 0, 0), 1);
    cv::putText(canvas, fmt("%.0f", t_end * k / 4), cv::Point(bx + 23, y + 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(canvas, "t (s)", cv::Point(bx - 2, by0 - 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0),
              1, cv::LINE_AA);
  return canvas;
}

cv::Mat drawMap(const OccupancyGrid& grid, double pixels_per_metre, const WorldBounds* area) {
  const WorldBounds b = area ? *area : grid.bounds();
  const double scale = pixels_per_metre;
  const int w = static_cast<int>(std::ceil((b.max_x - b.min_x) * scale));
  const int h = static_cast<int>(std::ceil((b.max_y - b.min_y) * scale));
  const Frame fr{b.min_x, b.max_y, scale};
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int v = 0; v < h; ++v) {
    auto* row = img.ptr<cv::Vec3b>(v);
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector2i c = grid.worldToCell(b.min_x + (u + 0.5) / scale, b.max_y - (v + 0.5) / scale);
      const CellState s = grid.cell(c.x(), c.y());
      if (s == CellState::Occupied)
        row[u] = cv::Vec3b(40, 40, 40);
      else if (s == CellState::Unknown)
        row[u] = cv::Vec3b(190, 190, 190);
    }
  }
  // Labels every 5 m, or every metre when zoomed in far enough to read them.
  const double label_every = scale >= 30.0 ? 1.0 : 5.0;
  for (double x = std::ceil(b.min_x); x <= b.max_x; x += 1.0) {
    const bool major = std::fmod(std::abs(x), 5.0) < 1e-9;
    cv::line(img, fr.px(x, b.min_y), fr.px(x, b.max_y),
             major ? cv::Scalar(255, 120, 120) : cv::Scalar(255, 210, 210), 1);
    if (std::fmod(std::abs(x), label_every) < 1e-9)
      cv::putText(img, fmt("%.0f", x), fr.px(x, b.min_y) + cv::Point(2, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                  cv::Scalar(200, 0, 0), 1);
  }
  for (double y = std::ceil(b.min_y); y <= b.max_y; y += 1.0) {
    const bool major = std::fmod(std::abs(y), 5.0) < 1e-9;
    cv::line(img, fr.px(b.min_x, y), fr.px(b.max_x, y),
             major ? cv::Scalar(255, 120, 120) : cv::Scalar(255, 210, 210), 1);
    if (std::fmod(std::abs(y), label_every) < 1e-9)
      cv::putText(img, fmt("%.0f", y), fr.px(b.min_x, y) + cv::Point(2, -3), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                  cv::Scalar(200, 0, 0), 1);
  }
  return img;
}

cv::Mat sideBySide(const std::vector<cv::Mat>& images) {
  int h = 0, w = 0;
  for (const cv::Mat& m : images) h = std::max(h, m.rows), w += m.cols;
  cv::Mat out(std::max(h, 1), std::max(w, 1), CV_8UC3, cv::Scalar(255, 255, 255));
  int x = 0;
  for (const cv::Mat& m : images) {
    m.copyTo(out(cv::Rect(x, 0, m.cols, m.rows)));
    x += m.cols;
  }
  return out;
}

void writePng(const cv::Mat& image, const std::filesystem::path& path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  if (!cv::imwrite(path.string(), image)) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace followahead::sim
