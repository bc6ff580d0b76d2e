#include "followahead/train/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace followahead::train {

std::string humanCount(double v) {
  char buf[32];
  if (v >= 1e9)
    std::snprintf(buf, sizeof buf, "%.2fG", v / 1e9);
  else if (v >= 1e6)
    std::snprintf(buf, sizeof buf, "%.2fM", v / 1e6);
  else if (v >= 1e4)
    std::snprintf(buf, sizeof buf, "%.1fk", v / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}

std::string humanDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

Progress::Progress(std::string label, std::int64_t total, std::string unit, std::FILE* stream, int tty,
                   std::chrono::milliseconds line_period)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(std::max<std::int64_t>(total, 1)),
      stream_(stream),
      tty_(tty < 0 ? ::isatty(::fileno(stream)) != 0 : tty != 0),
      line_period_(line_period),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

double Progress::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(std::int64_t done, const std::string& extra) {
  done_ = done;
  const auto now = std::chrono::steady_clock::now();
  const auto period = tty_ ? std::chrono::milliseconds(100) : line_period_;
  if (now - last_ < period && done < total_) return;
  last_ = now;
  draw(done, extra, false);
}

void Progress::finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  draw(done_, extra, true);
}

void Progress::draw(std::int64_t done, const std::string& extra, bool final_line) {
  const double elapsed = elapsedSeconds();
  const double fraction = std::clamp(static_cast<double>(done) / static_cast<double>(total_), 0.0, 1.0);
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : NAN;
  const std::string tail = extra.empty() ? "" : "  " + extra;
  if (final_line) {
    std::fprintf(stream_, "%s%s: %s %s in %s (%s %s/s)%s\n", tty_ ? "\r\033[K" : "", label_.c_str(),
                 humanCount(static_cast<double>(done)).c_str(), unit_.c_str(), humanDuration(elapsed).c_str(),
                 humanCount(rate).c_str(), unit_.c_str(), tail.c_str());
  } else if (tty_) {
    constexpr int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), '.');
    std::fprintf(stream_, "\r\033[K%s [%s] %3.0f%% %s/s ETA %s%s", label_.c_str(), bar.c_str(),
                 fraction * 100, humanCount(rate).c_str(), humanDuration(eta).c_str(), tail.c_str());
  } else {
    std::fprintf(stream_, "%s: %s/%s %s (%.0f%%), %s %s/s, ETA %s%s\n", label_.c_str(),
                 humanCount(static_cast<double>(done)).c_str(),
                 humanCount(static_cast<double>(total_)).c_str(), unit_.c_str(), fraction * 100,
                 humanCount(rate).c_str(), unit_.c_str(), humanDuration(eta).c_str(), tail.c_str());
  }
  std::fflush(stream_);
}

}  // namespace followahead::train
