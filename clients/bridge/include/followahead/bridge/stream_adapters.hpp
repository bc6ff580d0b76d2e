#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

#include "followahead/bridge/bridge_core.hpp"

namespace followahead::bridge {

/// Where the bridge's `now` comes from in the NDJSON and UDP adapters. Both are on the clock of the message
/// stamps, so the robot and the bridge need no clock synchronisation.
enum class ClockMode {
  /// now = the newest stamp read so far. Time stands still between lines, so a script or simulator drives
  /// the loop (and can run it faster than real time). A tick at time T runs once every line stamped <= T has
  /// been read: on the first line stamped later, or on a sync line. Nothing happens when input stops.
  Stamps,
  /// now = the newest stamp + the (steady) time passed since it arrived. Ticks run on a timer, so when the
  /// input stops the inputs go stale and the bridge holds. For live robots.
  Live,
};

/// The clock of ClockMode. Thread-compatible.
class StampClock {
 public:
  explicit StampClock(ClockMode mode) : mode_(mode) {}
  void observe(double stamp);
  bool started() const { return started_; }
  double now() const;
  ClockMode mode() const { return mode_; }

 private:
  ClockMode mode_;
  bool started_ = false;
  double newest_ = 0.0;
  std::chrono::steady_clock::time_point seen_at_{};
};

/// Writes one output line; the adapters supply stdout or a UDP socket.
using LineSink = std::function<void(const std::string&)>;

/// Turns a TickOutput into NDJSON lines (goal, hold, state) and log lines. `t` is the tick's time.
void emitOutput(const TickOutput& out, double t, const LineSink& sink, std::ostream& log);

/// Feeds one input line to the core, ticking first when the line moves the clock past a due tick
/// (Stamps mode). Malformed and refused lines produce an error line. Shared by both adapters.
class LineProcessor {
 public:
  LineProcessor(BridgeCore& core, PlanFunction plan, ClockMode mode, LineSink sink, std::ostream& log,
                PutMapFunction put_map = {});
  void processLine(const std::string& line);
  /// Runs the tick when one is due at the clock's current time.
  void tickIfDue();
  /// Seconds of real time until the next tick in Live mode (for poll timeouts); negative = none scheduled.
  double secondsToNextTick() const;
  long lineNumber() const { return line_no_; }
  std::uint64_t errors() const { return errors_; }

 private:
  void runTick(double now);

  BridgeCore& core_;
  PlanFunction plan_;
  PutMapFunction put_map_;
  StampClock clock_;
  LineSink sink_;
  std::ostream& log_;
  long line_no_ = 0;
  std::uint64_t errors_ = 0;
  double next_tick_ = 0.0;
  bool ticked_ = false;
};

/// NDJSON over a file descriptor (stdin), outputs to `out` (stdout), logs to `log` (stderr). Returns at end
/// of input or when `stop` becomes true. Lines longer than 16 MiB are reported and skipped. `put_map` uploads
/// the map lines' maps (BridgeConfig::upload_map).
int runNdjson(BridgeCore& core, const PlanFunction& plan, ClockMode mode, int in_fd, std::ostream& out,
              std::ostream& log, const std::atomic<bool>& stop, const PutMapFunction& put_map = {});

struct UdpOptions {
  std::string listen_host = "127.0.0.1";
  int listen_port = 47800;
  std::string send_host;  ///< empty: answer the address the last datagram came from
  int send_port = 0;
};

/// The same messages as UDP datagrams (one JSON object, or several newline-separated, per datagram). Always
/// ClockMode::Live. Returns 0 when `stop` becomes true, 1 when the socket cannot be set up.
int runUdp(BridgeCore& core, const PlanFunction& plan, const UdpOptions& options, std::ostream& log,
           const std::atomic<bool>& stop, const PutMapFunction& put_map = {});

}  // namespace followahead::bridge
