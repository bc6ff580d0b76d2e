#include "followahead/bridge/stream_adapters.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <optional>

#include "followahead/bridge/messages.hpp"

namespace followahead::bridge {
namespace {

// A robot's map travels as one line (the PUT body's JSON, about 2-4 bytes a cell): 16 MiB is a map of 4-8
// million cells, more than fa-server takes by default (--max-body-kb 4096).
constexpr std::size_t kMaxLine = 16u << 20;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

int pollTimeoutMs(const LineProcessor& p, ClockMode mode) {
  constexpr int kStopCheckMs = 200;
  if (mode == ClockMode::Stamps) return kStopCheckMs;
  const double s = p.secondsToNextTick();
  if (s < 0) return kStopCheckMs;
  return std::clamp(static_cast<int>(std::ceil(s * 1000.0)), 0, kStopCheckMs);
}

// Splits a byte stream into lines; over-long lines are reported once and skipped.
class LineSplitter {
 public:
  template <class OnLine, class OnTooLong>
  void feed(const char* data, std::size_t n, OnLine on_line, OnTooLong on_too_long) {
    for (std::size_t i = 0; i < n; ++i) {
      const char c = data[i];
      if (c == '\n') {
        if (skipping_) {
          skipping_ = false;
        } else {
          on_line(buf_);
        }
        buf_.clear();
        continue;
      }
      if (skipping_) continue;
      buf_.push_back(c);
      if (buf_.size() > kMaxLine) {
        buf_.clear();
        skipping_ = true;
        on_too_long();
      }
    }
  }
  template <class OnLine>
  void finish(OnLine on_line) {
    if (!skipping_ && !buf_.empty()) on_line(buf_);
    buf_.clear();
  }

 private:
  std::string buf_;
  bool skipping_ = false;
};

}  // namespace

void StampClock::observe(double stamp) {
  if (!started_ || stamp > newest_) {
    newest_ = stamp;
    seen_at_ = std::chrono::steady_clock::now();
    started_ = true;
  }
}

double StampClock::now() const {
  if (mode_ == ClockMode::Stamps || !started_) return newest_;
  return newest_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - seen_at_).count();
}

void emitOutput(const TickOutput& out, double t, const LineSink& sink, std::ostream& log) {
  if (out.state) {
    sink(stateJson(t, *out.state));
    log << "fa-bridge: t=" << std::fixed << std::setprecision(2) << t << " state: " << out.state->text();
    if (!out.detail.empty()) log << " (" << out.detail << ')';
    log << std::endl;
  }
  if (out.map_event)
    log << "fa-bridge: t=" << std::fixed << std::setprecision(2) << t << " " << *out.map_event << std::endl;
  if (out.hold) sink(holdJson(t, *out.hold));
  if (out.goal) sink(goalJson(*out.goal));
}

LineProcessor::LineProcessor(BridgeCore& core, PlanFunction plan, ClockMode mode, LineSink sink,
                             std::ostream& log, PutMapFunction put_map)
    : core_(core),
      plan_(std::move(plan)),
      put_map_(std::move(put_map)),
      clock_(mode),
      sink_(std::move(sink)),
      log_(log) {}

void LineProcessor::processLine(const std::string& raw) {
  ++line_no_;
  const std::string line = trim(raw);
  if (line.empty()) return;
  Input in = parseInput(line);
  auto report = [&](const std::string& why) {
    ++errors_;
    sink_(errorJson(line_no_, why));
    log_ << "fa-bridge: input line " << line_no_ << " skipped: " << why << std::endl;
  };
  if (auto* e = std::get_if<ParseError>(&in)) {
    report(e->message);
    return;
  }
  if (auto* s = std::get_if<SyncInput>(&in)) {
    if (clock_.mode() == ClockMode::Stamps) tickIfDue();
    sink_(syncJson(*s));
    return;
  }
  // Maps and target picks carry no time of their own that matters: they take effect at the clock's now.
  if (auto* m = std::get_if<MapInput>(&in)) {
    const InputResult r = core_.addMap(std::move(*m), clock_.now());
    if (r.status == InputStatus::Refused) report(r.why);
    if (r.status == InputStatus::Ignored)
      log_ << "fa-bridge: map line " << line_no_ << ": " << r.why << std::endl;
    return;
  }
  if (auto* t = std::get_if<TargetInput>(&in)) {
    const InputResult r =
        t->x ? core_.selectTargetNear(*t->x, *t->y, clock_.now()) : core_.selectTarget(t->id, clock_.now());
    if (r.status == InputStatus::Refused) report(r.why);
    log_ << "fa-bridge: " << r.why << std::endl;
    return;
  }
  const double stamp = std::visit(
      [](const auto& v) -> double {
        if constexpr (requires { v.stamp; }) {
          return v.stamp;
        } else {
          return 0.0;
        }
      },
      in);
  if (clock_.mode() == ClockMode::Stamps && clock_.started() && stamp > clock_.now()) tickIfDue();
  clock_.observe(stamp);
  const double now = clock_.now();
  InputResult r;
  if (auto* o = std::get_if<OdomInput>(&in)) {
    r = core_.addOdom(*o, now);
  } else if (auto* p = std::get_if<PersonInput>(&in)) {
    r = core_.addPerson(*p, now);
  } else if (auto* ps = std::get_if<PeopleInput>(&in)) {
    r = core_.addPeople(*ps, now).result;
  }
  if (r.status == InputStatus::Refused) report(r.why);
}

void LineProcessor::tickIfDue() {
  if (!clock_.started()) return;
  const double now = clock_.now();
  if (ticked_ && now < next_tick_) return;
  runTick(now);
  const double period = core_.config().period;
  next_tick_ = ticked_ ? next_tick_ + period : now + period;
  while (next_tick_ <= now) next_tick_ += period;
  ticked_ = true;
}

double LineProcessor::secondsToNextTick() const {
  if (!clock_.started()) return -1.0;
  return ticked_ ? std::max(0.0, next_tick_ - clock_.now()) : 0.0;
}

void LineProcessor::runTick(double now) {
  std::function<double()> after;
  if (clock_.mode() == ClockMode::Live) after = [this] { return clock_.now(); };
  emitOutput(core_.tick(now, plan_, after, put_map_), now, sink_, log_);
}

int runNdjson(BridgeCore& core, const PlanFunction& plan, ClockMode mode, int in_fd, std::ostream& out,
              std::ostream& log, const std::atomic<bool>& stop, const PutMapFunction& put_map) {
  LineSink sink = [&out](const std::string& line) { out << line << '\n' << std::flush; };
  LineProcessor proc(core, plan, mode, sink, log, put_map);
  LineSplitter splitter;
  auto on_line = [&](const std::string& l) { proc.processLine(l); };
  auto on_too_long = [&] {
    sink(errorJson(proc.lineNumber() + 1, "line longer than 16 MiB"));
    log << "fa-bridge: an input line longer than 16 MiB was skipped" << std::endl;
  };
  char buf[65536];
  while (!stop.load()) {
    pollfd p{in_fd, POLLIN, 0};
    const int n = ::poll(&p, 1, pollTimeoutMs(proc, mode));
    if (n < 0 && errno != EINTR) {
      log << "fa-bridge: poll: " << std::strerror(errno) << std::endl;
      return 1;
    }
    if (n > 0) {
      const ssize_t got = ::read(in_fd, buf, sizeof buf);
      if (got < 0 && errno != EINTR && errno != EAGAIN) {
        log << "fa-bridge: read: " << std::strerror(errno) << std::endl;
        return 1;
      }
      if (got == 0) {
        splitter.finish(on_line);
        return 0;
      }
      if (got > 0) splitter.feed(buf, static_cast<std::size_t>(got), on_line, on_too_long);
    }
    if (mode == ClockMode::Live) proc.tickIfDue();
  }
  return 0;
}

int runUdp(BridgeCore& core, const PlanFunction& plan, const UdpOptions& options, std::ostream& log,
           const std::atomic<bool>& stop, const PutMapFunction& put_map) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) {
    log << "fa-bridge: socket: " << std::strerror(errno) << std::endl;
    return 1;
  }
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(static_cast<std::uint16_t>(options.listen_port));
  if (::inet_pton(AF_INET, options.listen_host.c_str(), &local.sin_addr) != 1 ||
      ::bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
    log << "fa-bridge: cannot listen on udp " << options.listen_host << ':' << options.listen_port << ": "
        << std::strerror(errno) << std::endl;
    ::close(fd);
    return 1;
  }
  std::optional<sockaddr_in> peer;
  if (!options.send_host.empty()) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(options.send_port));
    if (::inet_pton(AF_INET, options.send_host.c_str(), &to.sin_addr) != 1) {
      log << "fa-bridge: bad --udp-send address " << options.send_host << std::endl;
      ::close(fd);
      return 1;
    }
    peer = to;
  }
  const bool fixed_peer = peer.has_value();
  LineSink sink = [&](const std::string& line) {
    if (!peer) return;  // nobody to tell yet
    ::sendto(fd, line.data(), line.size(), 0, reinterpret_cast<const sockaddr*>(&*peer), sizeof *peer);
  };
  LineProcessor proc(core, plan, ClockMode::Live, sink, log, put_map);
  log << "fa-bridge: listening on udp " << options.listen_host << ':' << options.listen_port << std::endl;
  std::string buf(65536, '\0');
  while (!stop.load()) {
    pollfd p{fd, POLLIN, 0};
    const int n = ::poll(&p, 1, pollTimeoutMs(proc, ClockMode::Live));
    if (n > 0) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t got = ::recvfrom(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (got > 0) {
        if (!fixed_peer) peer = from;
        std::string_view d(buf.data(), static_cast<std::size_t>(got));
        std::size_t start = 0;
        while (start <= d.size()) {
          const std::size_t end = std::min(d.find('\n', start), d.size());
          proc.processLine(std::string(d.substr(start, end - start)));
          start = end + 1;
        }
      }
    }
    proc.tickIfDue();
  }
  ::close(fd);
  return 0;
}

}  // namespace followahead::bridge
