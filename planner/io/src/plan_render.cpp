#include "followahead/io/plan_render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "followahead/octomap_world.hpp"

namespace followahead::io {
namespace {

// Sub-pixel drawing: OpenCV takes fixed-point coordinates with this many fractional bits.
constexpr int kShift = 4;
constexpr double kFixed = 1 << kShift;

cv::Scalar bgr(Rgb c) { return {double(c.b), double(c.g), double(c.r)}; }

cv::Point fixedPoint(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x * kFixed)), static_cast<int>(std::lround(p.y * kFixed))};
}

// Ok edges run from amber (lowest mean value in this tree) to dark purple (highest): the tree's own range,
// since Q values have no fixed scale.
constexpr Rgb kLowValue{255, 190, 60};
constexpr Rgb kHighValue{80, 20, 140};
constexpr Rgb kPathColor{0, 110, 0};
constexpr Rgb kHistoryColor{120, 120, 120};

Rgb lerp(Rgb a, Rgb b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  auto mix = [t](std::uint8_t u, std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(u + (v - u) * t));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

double meanValue(const Node& node) { return node.visits > 0 ? node.value / node.visits : node.own_value; }

// map_server's trinary colours, one byte per cell, top row = highest y.
cv::Mat gridCells(const OccupancyGrid& grid, std::uint8_t free, std::uint8_t occupied, std::uint8_t unknown) {
  const GridInfo& info = grid.info();
  cv::Mat img(info.height, info.width, CV_8UC1);
  for (int cy = 0; cy < info.height; ++cy) {
    auto* row = img.ptr<std::uint8_t>(info.height - 1 - cy);
    for (int cx = 0; cx < info.width; ++cx) {
      switch (grid.cell(cx, cy)) {
        case CellState::Free:
          row[cx] = free;
          break;
        case CellState::Occupied:
          row[cx] = occupied;
          break;
        case CellState::Unknown:
          row[cx] = unknown;
          break;
      }
    }
  }
  return img;
}

std::vector<std::uint8_t> encodePng(const cv::Mat& img) {
  std::vector<std::uint8_t> out;
  if (!cv::imencode(".png", img, out)) throw std::runtime_error("PNG encoding failed");
  return out;
}

void drawStar(cv::Mat& img, cv::Point2d centre, double outer, Rgb fill) {
  std::array<cv::Point, 10> pts;
  for (int k = 0; k < 10; ++k) {
    const double r = (k % 2 == 0) ? outer : outer * 0.45;
    const double a = -std::numbers::pi / 2 + k * std::numbers::pi / 5;  // first tip straight up
    pts[k] = fixedPoint({centre.x + r * std::cos(a), centre.y + r * std::sin(a)});
  }
  const cv::Point* poly = pts.data();
  const int n = static_cast<int>(pts.size());
  cv::fillPoly(img, &poly, &n, 1, bgr(fill), cv::LINE_AA, kShift);
  cv::polylines(img, &poly, &n, 1, true, cv::Scalar(0, 0, 0), 1, cv::LINE_AA, kShift);
}

void drawArrowHead(cv::Mat& img, cv::Point2d tip, double heading_px, double size, cv::Scalar colour) {
  // heading_px: direction in image coordinates (y down), radians.
  std::array<cv::Point, 3> pts{
      fixedPoint(tip),
      fixedPoint({tip.x - size * std::cos(heading_px - 0.45), tip.y - size * std::sin(heading_px - 0.45)}),
      fixedPoint({tip.x - size * std::cos(heading_px + 0.45), tip.y - size * std::sin(heading_px + 0.45)})};
  const cv::Point* poly = pts.data();
  const int n = 3;
  cv::fillPoly(img, &poly, &n, 1, colour, cv::LINE_AA, kShift);
}

struct Painter {
  cv::Mat& img;
  const PixelTransform& tf;
  double line_px;  // a "normal" line width, grows with big images

  cv::Point2d px(double x, double y) const { return tf.toPixel(x, y); }
  void line(double x0, double y0, double x1, double y1, Rgb c, double width) const {
    cv::line(img, fixedPoint(px(x0, y0)), fixedPoint(px(x1, y1)), bgr(c),
             std::max(1, static_cast<int>(std::lround(width))), cv::LINE_AA, kShift);
  }
  void disc(double x, double y, double radius_px, Rgb c) const {
    cv::circle(img, fixedPoint(px(x, y)), static_cast<int>(std::lround(radius_px * kFixed)), bgr(c),
               cv::FILLED, cv::LINE_AA, kShift);
  }
  void ring(double x, double y, double radius_px, Rgb c) const {
    cv::circle(img, fixedPoint(px(x, y)), static_cast<int>(std::lround(radius_px * kFixed)), bgr(c), 1,
               cv::LINE_AA, kShift);
  }
  // A pose: disc plus heading tick of `length_px`.
  void pose(double x, double y, double theta, double radius_px, Rgb c) const {
    disc(x, y, radius_px, c);
    ring(x, y, radius_px, {0, 0, 0});
    const cv::Point2d a = px(x, y);
    const cv::Point2d b = px(x + std::cos(theta), y + std::sin(theta));
    const double dx = b.x - a.x, dy = b.y - a.y, n = std::hypot(dx, dy);
    if (n <= 0) return;
    const double len = radius_px * 1.8;
    cv::line(img, fixedPoint(a), fixedPoint({a.x + dx / n * len, a.y + dy / n * len}), cv::Scalar(0, 0, 0),
             std::max(1, static_cast<int>(std::lround(line_px))), cv::LINE_AA, kShift);
  }
};

void drawText(cv::Mat& img, const std::string& text, cv::Point at, double scale,
              cv::Scalar colour = {0, 0, 0}) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

void drawLegend(cv::Mat& img, const PlanResult& result, double value_min, double value_max) {
  const double font = 0.42;
  const int row = 17, pad = 8, swatch = 26;
  struct Item {
    const char* label;
    int kind;  // 0 line, 1 gradient, 2 star, 3 disc, 4 dotted
    Rgb colour;
  };
  const std::array<Item, 8> items{{{"tree edge, value low -> high", 1, {}},
                                   {"collision (pruned)", 0, kCollisionColor},
                                   {"occluded (value -1)", 0, kOcclusionColor},
                                   {"best path", 0, kPathColor},
                                   {"person history", 4, kHistoryColor},
                                   {"predicted person", 0, kPredictionColor},
                                   {"robot", 3, kRobotColor},
                                   {"goal", 2, kGoalColor}}};
  char head[160];
  if (result.status == PlanStatus::Ok) {
    std::snprintf(head, sizeof head, "ok: %d nodes, %d exp., value %.3f", result.stats.nodes,
                  result.stats.expansions, result.value);
  } else {
    std::snprintf(head, sizeof head, "%s: %.60s", toString(result.status), result.reason.c_str());
  }
  char range[96];
  std::snprintf(range, sizeof range, "shading: value %.2f .. %.2f (p5..p95)", value_min, value_max);

  int text_w = 0;
  for (const auto* s : {head, range}) {
    int base = 0;
    text_w = std::max(text_w, cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, font, 1, &base).width);
  }
  for (const auto& it : items) {
    int base = 0;
    text_w = std::max(text_w,
                      swatch + 6 + cv::getTextSize(it.label, cv::FONT_HERSHEY_SIMPLEX, font, 1, &base).width);
  }
  const int rows = static_cast<int>(items.size()) + 2;
  cv::Rect box(6, 6, std::min(text_w + 2 * pad, img.cols - 12),
               std::min(rows * row + 2 * pad, img.rows - 12));
  if (box.width <= 0 || box.height <= 0) return;
  cv::Mat roi = img(box);
  cv::Mat white(roi.size(), roi.type(), cv::Scalar(255, 255, 255));
  cv::addWeighted(roi, 0.15, white, 0.85, 0.0, roi);
  cv::rectangle(img, box, cv::Scalar(60, 60, 60), 1);

  int y = box.y + pad + 12;
  const int x = box.x + pad;
  drawText(img, head, {x, y}, font);
  y += row;
  drawText(img, range, {x, y}, font);
  for (const auto& it : items) {
    y += row;
    const int mid = y - 5;
    switch (it.kind) {
      case 0:
        cv::line(img, {x, mid}, {x + swatch, mid}, bgr(it.colour), 2, cv::LINE_AA);
        break;
      case 1:
        for (int k = 0; k < swatch; ++k) {
          cv::line(img, {x + k, mid - 1}, {x + k, mid + 1},
                   bgr(lerp(kLowValue, kHighValue, k / double(swatch - 1))));
        }
        break;
      case 2:
        drawStar(img, {x + swatch / 2.0, double(mid)}, 7, it.colour);
        break;
      case 3:
        cv::circle(img, {x + swatch / 2, mid}, 5, bgr(it.colour), cv::FILLED, cv::LINE_AA);
        break;
      case 4:
        for (int k = 0; k < swatch; k += 6) cv::circle(img, {x + k + 2, mid}, 2, bgr(it.colour), cv::FILLED);
        break;
    }
    drawText(img, it.label, {x + swatch + 6, y}, font);
  }
}

void drawScaleBar(cv::Mat& img, double pixels_per_metre) {
  static constexpr std::array<double, 12> kNice{0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500};
  double metres = kNice.back();
  for (double m : kNice) {
    if (m * pixels_per_metre >= 60) {
      metres = m;
      break;
    }
  }
  const int len = static_cast<int>(std::lround(metres * pixels_per_metre));
  if (len > img.cols - 30) return;
  char label[32];
  std::snprintf(label, sizeof label, metres < 1 ? "%.1f m" : "%.0f m", metres);
  const int x0 = 12, y0 = img.rows - 14;
  cv::Rect box(x0 - 6, y0 - 24, len + 12, 32);
  box &= cv::Rect(0, 0, img.cols, img.rows);
  cv::Mat roi = img(box);
  cv::Mat white(roi.size(), roi.type(), cv::Scalar(255, 255, 255));
  cv::addWeighted(roi, 0.15, white, 0.85, 0.0, roi);
  cv::rectangle(img, {x0, y0 - 3}, {x0 + len, y0 + 3}, cv::Scalar(0, 0, 0), cv::FILLED);
  drawText(img, label, {x0, y0 - 8}, 0.45);
}

}  // namespace

cv::Point2d PixelTransform::toPixel(double x, double y) const {
  const double dx = x - origin_x, dy = y - origin_y;
  const double u = cos_t * dx + sin_t * dy;
  const double v = -sin_t * dx + cos_t * dy;
  return {u * pixels_per_metre, height - v * pixels_per_metre};
}

void RenderOptions::validate() const {
  if (min_size < 16) throw std::invalid_argument("RenderOptions.min_size must be >= 16");
  if (max_size < min_size || max_size > 4096) {
    throw std::invalid_argument("RenderOptions.max_size must be in [min_size, 4096]");
  }
  if (!(free_space_margin >= 0.0) || !std::isfinite(free_space_margin)) {
    throw std::invalid_argument("RenderOptions.free_space_margin must be finite and >= 0");
  }
}

std::vector<std::uint8_t> renderGridPng(const OccupancyGrid& grid) {
  return encodePng(gridCells(grid, 254, 0, 205));
}

const OccupancyGrid* drawableGrid(const World& world) {
  if (const auto* grid = dynamic_cast<const OccupancyGrid*>(&world)) return grid;
  if (const auto* octo = dynamic_cast<const OctoMapWorld*>(&world)) return &octo->slice();
  return nullptr;
}

PixelTransform planPixelTransform(const OccupancyGrid* grid, const PlanRequest& request,
                                  const PlanResult& result, const RenderOptions& options) {
  options.validate();
  PixelTransform tf;
  if (grid != nullptr) {
    const GridInfo& info = grid->info();
    const int longer = std::max(info.width, info.height);
    double cell_px = 1.0;
    if (longer > options.max_size) cell_px = double(options.max_size) / longer;
    if (longer < options.min_size) cell_px = double(options.min_size) / longer;
    tf.origin_x = info.origin.x;
    tf.origin_y = info.origin.y;
    tf.cos_t = std::cos(info.origin.theta);
    tf.sin_t = std::sin(info.origin.theta);
    tf.width = std::max(1, static_cast<int>(std::lround(info.width * cell_px)));
    tf.height = std::max(1, static_cast<int>(std::lround(info.height * cell_px)));
    tf.pixels_per_metre = cell_px / info.resolution;
    return tf;
  }
  // Free space: everything the picture shows, plus a margin; at least 2 m across.
  double min_x = request.robot.x, max_x = request.robot.x, min_y = request.robot.y, max_y = request.robot.y;
  auto grow = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    min_x = std::min(min_x, x), max_x = std::max(max_x, x);
    min_y = std::min(min_y, y), max_y = std::max(max_y, y);
  };
  for (const auto& n : result.tree.nodes()) grow(n.robot.x, n.robot.y);
  for (const auto& h : request.history) grow(h.x, h.y);
  for (const auto& p : request.prediction) grow(p.x, p.y);
  for (const auto& p : result.human_prediction) grow(p.x, p.y);
  for (const auto& p : result.path) grow(p.x, p.y);
  const double cx = 0.5 * (min_x + max_x), cy = 0.5 * (min_y + max_y);
  const double half_w = std::max(1.0, 0.5 * (max_x - min_x) + options.free_space_margin);
  const double half_h = std::max(1.0, 0.5 * (max_y - min_y) + options.free_space_margin);
  const double longer_m = 2.0 * std::max(half_w, half_h);
  tf.pixels_per_metre = options.min_size / longer_m;
  tf.origin_x = cx - half_w;
  tf.origin_y = cy - half_h;
  tf.width = std::max(1, static_cast<int>(std::lround(2.0 * half_w * tf.pixels_per_metre)));
  tf.height = std::max(1, static_cast<int>(std::lround(2.0 * half_h * tf.pixels_per_metre)));
  return tf;
}

cv::Mat renderPlanImage(const OccupancyGrid* grid, const PlanRequest& request, const PlanResult& result,
                        const RenderOptions& options, PixelTransform* transform_out) {
  const PixelTransform tf = planPixelTransform(grid, request, result, options);
  if (transform_out != nullptr) *transform_out = tf;

  cv::Mat img;
  if (grid != nullptr) {
    // Darker obstacles and lighter unknown than map_server's, so the coloured tree stands out.
    cv::Mat cells = gridCells(*grid, 255, 70, 215);
    cv::Mat scaled;
    const bool shrink = tf.width < cells.cols;
    cv::resize(cells, scaled, cv::Size(tf.width, tf.height), 0, 0,
               shrink ? cv::INTER_AREA : cv::INTER_NEAREST);
    cv::cvtColor(scaled, img, cv::COLOR_GRAY2BGR);
  } else {
    img = cv::Mat(tf.height, tf.width, CV_8UC3, cv::Scalar(255, 255, 255));
    // A faint 1 m grid so distances read at a glance.
    const cv::Scalar faint(235, 235, 235);
    for (double gx = std::ceil(tf.origin_x); tf.toPixel(gx, tf.origin_y).x < tf.width; gx += 1.0) {
      const double x = tf.toPixel(gx, tf.origin_y).x;
      cv::line(img, fixedPoint({x, 0}), fixedPoint({x, double(tf.height)}), faint, 1, cv::LINE_8, kShift);
    }
    for (double gy = std::ceil(tf.origin_y); tf.toPixel(tf.origin_x, gy).y > 0; gy += 1.0) {
      const double y = tf.toPixel(tf.origin_x, gy).y;
      cv::line(img, fixedPoint({0, y}), fixedPoint({double(tf.width), y}), faint, 1, cv::LINE_8, kShift);
    }
  }

  const double line_px = std::clamp(tf.pixels_per_metre * 0.02, 1.0, 3.0);
  const double pose_px = std::clamp(tf.pixels_per_metre * 0.15, 4.0, 14.0);
  Painter paint{img, tf, line_px};

  const auto& nodes = result.tree.nodes();
  // Shading spans the 5th..95th percentile of the ok nodes' mean values: a few outliers (deep rollouts that
  // found -1 everywhere) would otherwise squeeze every other edge into one colour.
  std::vector<double> values;
  values.reserve(nodes.size());
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    const double v = meanValue(nodes[i]);
    if (nodes[i].status == NodeStatus::Ok && std::isfinite(v)) values.push_back(v);
  }
  double vmin = 0.0, vmax = 0.0;
  if (!values.empty()) {
    std::sort(values.begin(), values.end());
    vmin = values[values.size() * 5 / 100];
    vmax = values[(values.size() - 1) * 95 / 100];
  }

  auto edge = [&](std::size_t i) {
    const Node& n = nodes[i];
    if (n.parent < 0 || static_cast<std::size_t>(n.parent) >= nodes.size()) return;
    const Node& p = nodes[n.parent];
    Rgb c = kCollisionColor;
    if (n.status == NodeStatus::Occluded) c = kOcclusionColor;
    if (n.status == NodeStatus::Ok) {
      c = lerp(kLowValue, kHighValue, vmax > vmin ? (meanValue(n) - vmin) / (vmax - vmin) : 1.0);
    }
    paint.line(p.robot.x, p.robot.y, n.robot.x, n.robot.y, c, line_px);
  };
  // Ok edges first, then the pruned ones on top so a red or blue edge is never hidden.
  for (auto status : {NodeStatus::Ok, NodeStatus::Occluded, NodeStatus::Collision}) {
    for (std::size_t i = 1; i < nodes.size(); ++i) {
      if (nodes[i].status == status) edge(i);
    }
  }

  for (std::size_t i = 1; i < result.path.size(); ++i) {
    const auto &a = result.path[i - 1], &b = result.path[i];
    paint.line(a.x, a.y, b.x, b.y, kPathColor, line_px * 2.5);
  }

  for (const auto& h : request.history) paint.disc(h.x, h.y, std::max(2.0, pose_px * 0.35), kHistoryColor);
  const auto& prediction = result.human_prediction.empty() ? request.prediction : result.human_prediction;
  for (std::size_t i = 1; i < prediction.size(); ++i) {
    const auto &a = prediction[i - 1], &b = prediction[i];
    paint.line(a.x, a.y, b.x, b.y, kPredictionColor, line_px * 1.5);
    paint.disc(b.x, b.y, std::max(2.0, pose_px * 0.3), kPredictionColor);
  }
  if (prediction.size() >= 2) {
    const auto &a = prediction[prediction.size() - 2], &b = prediction.back();
    const cv::Point2d pa = tf.toPixel(a.x, a.y), pb = tf.toPixel(b.x, b.y);
    if (std::hypot(pb.x - pa.x, pb.y - pa.y) > 1e-6) {
      drawArrowHead(img, pb, std::atan2(pb.y - pa.y, pb.x - pa.x), pose_px * 1.2, bgr(kPredictionColor));
    }
  }
  if (!prediction.empty()) {
    paint.pose(prediction.front().x, prediction.front().y, prediction.front().theta, pose_px * 0.8,
               kPredictionColor);
  } else if (!request.history.empty()) {
    const auto& h = request.history.back();
    paint.disc(h.x, h.y, pose_px * 0.8, kPredictionColor);
  }

  paint.pose(request.robot.x, request.robot.y, request.robot.theta, pose_px, kRobotColor);

  if (result.status == PlanStatus::Ok) {
    const cv::Point2d g = tf.toPixel(result.goal.x, result.goal.y);
    const double star = std::clamp(tf.pixels_per_metre * 0.25, 9.0, 22.0);
    // Heading tick starts outside the star so the star's centre pixel keeps the goal colour.
    const cv::Point2d h =
        tf.toPixel(result.goal.x + std::cos(result.goal.theta), result.goal.y + std::sin(result.goal.theta));
    const double dx = h.x - g.x, dy = h.y - g.y, n = std::hypot(dx, dy);
    if (n > 0) {
      cv::line(img, fixedPoint({g.x + dx / n * star, g.y + dy / n * star}),
               fixedPoint({g.x + dx / n * star * 1.8, g.y + dy / n * star * 1.8}), bgr(kPathColor),
               std::max(1, static_cast<int>(std::lround(line_px * 2))), cv::LINE_AA, kShift);
    }
    drawStar(img, g, star, kGoalColor);
  }

  if (options.legend) drawLegend(img, result, vmin, vmax);
  if (options.scale_bar) drawScaleBar(img, tf.pixels_per_metre);
  return img;
}

std::vector<std::uint8_t> renderPlanPng(const World& world, const PlanRequest& request,
                                        const PlanResult& result, const RenderOptions& options) {
  return encodePng(renderPlanImage(drawableGrid(world), request, result, options));
}

}  // namespace followahead::io
