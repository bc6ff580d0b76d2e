#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace followahead::train {

/// Progress of one long phase on a stream: on a terminal a redrawn bar with rate and ETA, otherwise
/// (CI logs, pipes) a plain line at most every `line_period`. Not thread-safe: call from one thread at a
/// time (generateDataset's callback already is).
class Progress {
 public:
  /// `tty` < 0: detect with isatty on `stream`.
  Progress(std::string label, std::int64_t total, std::string unit, std::FILE* stream = stderr, int tty = -1,
           std::chrono::milliseconds line_period = std::chrono::seconds(10));

  /// Reports `done` of total; `extra` is appended (e.g. "loss 0.12").
  void update(std::int64_t done, const std::string& extra = {});
  /// Final line with the elapsed time; idempotent.
  void finish(const std::string& extra = {});
  double elapsedSeconds() const;

 private:
  void draw(std::int64_t done, const std::string& extra, bool final_line);

  std::string label_, unit_;
  std::int64_t total_;
  std::FILE* stream_;
  bool tty_;
  std::chrono::milliseconds line_period_;
  std::chrono::steady_clock::time_point start_, last_;
  std::int64_t done_ = 0;
  bool finished_ = false;
};

/// "1.2M", "350k", "12" for rates and counts.
std::string humanCount(double value);
/// "1:05:03" / "4:07" for a duration in seconds.
std::string humanDuration(double seconds);

}  // namespace followahead::train
