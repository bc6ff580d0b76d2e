#include "followahead/train/curve_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace followahead::train {

std::string curveCsv(const std::vector<CurvePoint>& curve) {
  std::string out = "iteration,loss,eval_return\n";
  char line[96];
  for (const CurvePoint& p : curve) {
    if (std::isnan(p.eval_return))
      std::snprintf(line, sizeof line, "%lld,%.9g,\n", static_cast<long long>(p.iteration), p.loss);
    else
      std::snprintf(line, sizeof line, "%lld,%.9g,%.6g\n", static_cast<long long>(p.iteration), p.loss,
                    p.eval_return);
    out += line;
  }
  return out;
}

namespace {

const cv::Scalar kBlack(0, 0, 0), kGrey(200, 200, 200), kBlue(180, 90, 20), kRed(40, 40, 200),
    kGreen(40, 140, 40);

std::string tickText(double v) {
  char buf[32];
  if (v != 0.0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-2))
    std::snprintf(buf, sizeof buf, "%.0e", v);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A "nice" tick step for a range: 1, 2 or 5 times a power of ten, about `count` ticks.
double niceStep(double range, int count) {
  const double raw = range / std::max(count, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  return (norm < 1.5 ? 1.0 : norm < 3.5 ? 2.0 : norm < 7.5 ? 5.0 : 10.0) * mag;
}

struct Panel {
  cv::Rect area;
  double x0, x1, y0, y1;
  bool log_y = false;
  cv::Point map(double x, double y) const {
    const double fy = log_y ? (std::log10(y) - y0) / (y1 - y0) : (y - y0) / (y1 - y0);
    const double fx = (x - x0) / (x1 - x0);
    return {area.x + static_cast<int>(std::lround(fx * area.width)),
            area.y + area.height - static_cast<int>(std::lround(fy * area.height))};
  }
};

void drawAxes(cv::Mat& img, const Panel& p, const std::string& title, const std::string& x_label,
              const std::string& y_label) {
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  // Grid and y ticks.
  if (p.log_y) {
    for (int e = static_cast<int>(std::floor(p.y0)); e <= static_cast<int>(std::ceil(p.y1)); ++e) {
      if (e < p.y0 - 1e-9 || e > p.y1 + 1e-9) continue;
      const cv::Point a = p.map(p.x0, std::pow(10.0, e)), b = p.map(p.x1, std::pow(10.0, e));
      cv::line(img, a, b, kGrey, 1);
      cv::putText(img, tickText(std::pow(10.0, e)), {p.area.x - 58, a.y + 5}, font, 0.42, kBlack, 1,
                  cv::LINE_AA);
    }
  } else {
    const double step = niceStep(p.y1 - p.y0, 5);
    for (double v = std::ceil(p.y0 / step) * step; v <= p.y1 + 1e-9; v += step) {
      const cv::Point a = p.map(p.x0, v), b = p.map(p.x1, v);
      cv::line(img, a, b, kGrey, 1);
      cv::putText(img, tickText(std::abs(v) < step * 1e-6 ? 0.0 : v), {p.area.x - 58, a.y + 5}, font, 0.42,
                  kBlack, 1, cv::LINE_AA);
    }
  }
  const double xstep = niceStep(p.x1 - p.x0, 6);
  for (double v = std::ceil(p.x0 / xstep) * xstep; v <= p.x1 + 1e-9; v += xstep) {
    const cv::Point a = p.map(v, p.log_y ? std::pow(10.0, p.y0) : p.y0);
    cv::line(img, a, {a.x, a.y + 5}, kBlack, 1);
    const std::string t = tickText(v);
    cv::putText(img, t, {a.x - 4 * static_cast<int>(t.size()), a.y + 20}, font, 0.42, kBlack, 1, cv::LINE_AA);
  }
  cv::rectangle(img, p.area, kBlack, 1);
  cv::putText(img, title, {p.area.x, p.area.y - 10}, font, 0.55, kBlack, 1, cv::LINE_AA);
  cv::putText(img, x_label, {p.area.x + p.area.width / 2 - 30, p.area.y + p.area.height + 40}, font, 0.45,
              kBlack, 1, cv::LINE_AA);
  // Vertical y label: draw horizontally on a strip and rotate it.
  int base = 0;
  const cv::Size ts = cv::getTextSize(y_label, font, 0.45, 1, &base);
  cv::Mat strip(ts.height + base + 4, ts.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(strip, y_label, {2, ts.height + 1}, font, 0.45, kBlack, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int x = std::max(0, p.area.x - 80);
  const int y = std::max(0, p.area.y + p.area.height / 2 - rotated.rows / 2);
  if (x + rotated.cols <= img.cols && y + rotated.rows <= img.rows)
    rotated.copyTo(img(cv::Rect(x, y, rotated.cols, rotated.rows)));
}

}  // namespace

std::string curvePng(const std::vector<CurvePoint>& curve, double random_return, int width, int height) {
  if (curve.empty()) throw std::runtime_error("curvePng: empty curve");
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const double x0 = 0.0, x1 = static_cast<double>(std::max<std::int64_t>(curve.back().iteration, 1));
  const int left = 100, right = 30, top = 40, gap = 80, bottom = 60;
  const int panel_h = (height - top - gap - bottom) / 2;

  double lo = INFINITY, hi = -INFINITY;
  for (const CurvePoint& p : curve)
    if (p.loss > 0 && std::isfinite(p.loss)) lo = std::min(lo, p.loss), hi = std::max(hi, p.loss);
  if (!std::isfinite(lo)) lo = 1e-3, hi = 1.0;
  Panel loss{{left, top, width - left - right, panel_h},
             x0,
             x1,
             std::floor(std::log10(lo)),
             std::ceil(std::log10(hi)),
             true};
  if (loss.y1 <= loss.y0) loss.y1 = loss.y0 + 1;
  drawAxes(img, loss, "training loss (Huber, mean per curve period)", "iteration", "loss (log)");
  for (std::size_t i = 1; i < curve.size(); ++i)
    if (curve[i - 1].loss > 0 && curve[i].loss > 0)
      cv::line(img, loss.map(static_cast<double>(curve[i - 1].iteration), curve[i - 1].loss),
               loss.map(static_cast<double>(curve[i].iteration), curve[i].loss), kBlue, 2, cv::LINE_AA);

  double rlo = random_return, rhi = random_return;
  std::vector<const CurvePoint*> evals;
  for (const CurvePoint& p : curve)
    if (!std::isnan(p.eval_return))
      evals.push_back(&p), rlo = std::min(rlo, p.eval_return), rhi = std::max(rhi, p.eval_return);
  if (!std::isfinite(rlo) || !std::isfinite(rhi)) rlo = -1, rhi = 1;
  const double pad = std::max(1.0, 0.08 * (rhi - rlo));
  Panel ret{{left, top + panel_h + gap, width - left - right, panel_h}, x0, x1, rlo - pad, rhi + pad, false};
  drawAxes(img, ret, "closed-loop return, circle walk (sum of eq. 1 over the evaluation steps)", "iteration",
           "return");
  if (std::isfinite(random_return)) {
    const cv::Point a = ret.map(x0, random_return), b = ret.map(x1, random_return);
    for (int x = a.x; x < b.x; x += 12)
      cv::line(img, {x, a.y}, {std::min(x + 6, b.x), a.y}, kRed, 1, cv::LINE_AA);
    cv::putText(img, "random policy", {b.x - 120, a.y - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.42, kRed, 1,
                cv::LINE_AA);
  }
  for (std::size_t i = 0; i < evals.size(); ++i) {
    const cv::Point pt = ret.map(static_cast<double>(evals[i]->iteration), evals[i]->eval_return);
    cv::circle(img, pt, 3, kGreen, cv::FILLED, cv::LINE_AA);
    if (i > 0)
      cv::line(img, ret.map(static_cast<double>(evals[i - 1]->iteration), evals[i - 1]->eval_return), pt,
               kGreen, 2, cv::LINE_AA);
  }
  if (!evals.empty())
    cv::putText(img, "greedy Q (drl)", {ret.area.x + 8, ret.area.y + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.42,
                kGreen, 1, cv::LINE_AA);

  std::vector<uchar> buf;
  if (!cv::imencode(".png", img, buf)) throw std::runtime_error("curvePng: PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

void writeFileAtomic(const std::filesystem::path& path, const std::string& bytes) {
  const std::filesystem::path tmp =
      path.parent_path() / (path.filename().string() + ".tmp." + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + path.string() + ": cannot create " + tmp.string());
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write " + path.string() + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path.string() + ": " + ec.message());
  }
}

}  // namespace followahead::train
