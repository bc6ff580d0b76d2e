// The only translation unit that includes Boost.Beast/Asio (they cost about 20 s to compile).
#include "transport.hpp"

#include <algorithm>
#include <atomic>
#include <list>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>

namespace followahead::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
namespace ssl = net::ssl;
using tcp = net::ip::tcp;
using error_code = beast::error_code;

namespace {

// After an answer that closes the connection, the client may still be sending (a body we did not read): the
// kernel would then reset the connection, and a reset can destroy the answer before the client reads it. So
// the write side is shut first and what still arrives is read and dropped, for this long at most.
constexpr std::chrono::milliseconds kLinger{2000};
constexpr std::size_t kLingerBytes = 64 * 1024 * 1024;
// Connections over the cap get their 503 through a session of their own; beyond this many more, they are
// closed without an answer (each costs a file descriptor while it is answered).
constexpr std::size_t kRejectingMax = 256;

std::string lower(beast::string_view s) {
  std::string out(s.data(), s.size());
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string peerOf(const tcp::socket& socket) {
  error_code ec;
  const auto ep = socket.remote_endpoint(ec);
  if (ec) return "?";
  return ep.address().to_string() + ":" + std::to_string(ep.port());
}

}  // namespace

class SessionBase;

struct HttpTransport::Impl {
  TransportLimits limits;
  HttpHandler& handler;
  net::io_context ioc;
  std::optional<ssl::context> tls;
  net::strand<net::io_context::executor_type> control{ioc.get_executor()};  // acceptor and drain timer
  tcp::acceptor acceptor{control};
  net::steady_timer drain_timer{control};
  std::atomic<bool> stopping{false};

  std::mutex sessions_mutex;
  std::list<std::weak_ptr<SessionBase>> sessions;  ///< accept order, for idle eviction and the drain
  std::atomic<std::size_t> open{0};                ///< sessions counted against max_connections
  std::atomic<std::size_t> rejecting{0};           ///< sessions answering 503 for the cap

  Impl(TransportLimits l, HttpHandler& h) : limits(std::move(l)), handler(h) {}

  void accept();
  void onAccepted(tcp::socket socket);
  bool evictIdle();
  void sessionEnded(bool counted);
  void beginDrain();
  void forEachSession(const std::function<void(SessionBase&)>& fn);
};

/// The part of a session the transport drives from outside its strand (all of it posts to the strand).
class SessionBase : public std::enable_shared_from_this<SessionBase> {
 public:
  virtual ~SessionBase() = default;
  virtual void start() = 0;
  /// Closes the connection if it is waiting for a next request; true when it was.
  virtual bool closeIfIdle() = 0;
  /// Ends the connection now, whatever it does.
  virtual void closeNow() = 0;
  bool idle() const { return idle_.load(); }

  std::list<std::weak_ptr<SessionBase>>::iterator registration;
  bool registered = false;

 protected:
  std::atomic<bool> idle_{false};
};

namespace {

// One connection. Stream: tcp::socket, or ssl::stream<tcp::socket>. Every step runs on the socket's strand.
// One timer serves every deadline of the connection (handshake, idle wait, request, answer, linger): arm()
// moves the deadline; a later one only records it (the timer, when it fires early, re-arms itself), so a
// request costs one timer change, not one per read.
template <class Stream>
class Session final : public SessionBase {
 public:
  Session(HttpTransport::Impl& t, Stream stream, bool rejecting)
      : t_(t),
        stream_(std::move(stream)),
        timer_(stream_.get_executor()),
        rejecting_(rejecting),
        accepted_(Clock::now()) {
    peer_ = peerOf(socket());
  }
  ~Session() override {
    if (registered) {
      std::lock_guard lock(t_.sessions_mutex);
      t_.sessions.erase(registration);
    }
    t_.sessionEnded(!rejecting_);
  }

  void start() override {
    net::dispatch(stream_.get_executor(), [self = shared()] { self->handshake(); });
  }

  bool closeIfIdle() override {
    if (!idle_.load()) return false;
    net::post(stream_.get_executor(), [self = shared()] {
      if (self->idle_.load()) self->hardClose();
    });
    return true;
  }

  void closeNow() override {
    net::post(stream_.get_executor(), [self = shared()] { self->hardClose(); });
  }

 private:
  // What the timer does when the deadline passes.
  enum class Phase { Close, CancelRead };

  std::shared_ptr<Session> shared() { return std::static_pointer_cast<Session>(shared_from_this()); }
  tcp::socket& socket() { return beast::get_lowest_layer(stream_); }
  static constexpr bool kTls = !std::is_same_v<Stream, tcp::socket>;

  void arm(Clock::time_point deadline, Phase phase) {
    deadline_ = deadline;
    phase_ = phase;
    timed_out_ = false;
    if (timer_running_ && timer_.expiry() <= deadline) return;  // fires early, sees the new deadline, re-arms
    timer_.expires_at(deadline);
    timer_running_ = true;
    timer_.async_wait(
        [self = shared(), generation = ++generation_](error_code ec) { self->onTimer(ec, generation); });
  }

  void onTimer(error_code ec, unsigned generation) {
    if (generation != generation_) return;  // a newer wait replaced this one
    timer_running_ = false;
    if (ec || closed_) return;
    if (Clock::now() < deadline_) {  // the deadline moved later meanwhile
      timer_.expires_at(deadline_);
      timer_running_ = true;
      timer_.async_wait(
          [self = shared(), generation = ++generation_](error_code e) { self->onTimer(e, generation); });
      return;
    }
    timed_out_ = true;
    if (phase_ == Phase::CancelRead) {
      error_code ignored;
      socket().cancel(ignored);  // the read ends with operation_aborted: readFailed answers 408
    } else {
      hardClose();
    }
  }

  void handshake() {
    if constexpr (kTls) {
      arm(accepted_ + t_.limits.read_deadline, Phase::Close);
      stream_.async_handshake(ssl::stream_base::server, [self = shared()](error_code ec) {
        if (ec) return self->hardClose();
        self->afterHandshake();
      });
    } else {
      afterHandshake();
    }
  }

  void afterHandshake() {
    if (rejecting_) return answerProblem(TransportProblem::TooManyConnections);
    first_byte_ = accepted_;  // the first request's deadline runs from accept
    readHeader();
  }

  // Between requests: wait for the next one's first bytes with the keep-alive timeout, holding no thread.
  void waitForRequest() {
    if (t_.stopping.load()) return gracefulClose();
    if (buffer_.size() > 0) {  // the next request is already here (pipelined)
      first_byte_ = Clock::now();
      return readHeader();
    }
    idle_.store(true);
    arm(Clock::now() + t_.limits.keep_alive, Phase::Close);
    stream_.async_read_some(buffer_.prepare(4096), [self = shared()](error_code ec, std::size_t n) {
      self->idle_.store(false);
      if (ec) return self->hardClose();  // closed by the client, timed out, evicted or drained
      self->buffer_.commit(n);
      self->first_byte_ = Clock::now();
      self->readHeader();
    });
  }

  // The deadline of the request being read: the base deadline plus one second per min_rate bytes so far.
  Clock::time_point readDeadline() const {
    return first_byte_ + t_.limits.read_deadline +
           std::chrono::milliseconds(received_ * 1000 / std::max<std::size_t>(1, t_.limits.min_rate));
  }

  void readHeader() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(t_.limits.max_header_bytes));
    parser_->body_limit(t_.limits.max_body_bytes);
    received_ = buffer_.size();
    version_ = 11;
    request_ = Request{};
    request_.remote = peer_;
    arm(readDeadline(), Phase::CancelRead);
    http::async_read_header(stream_, buffer_, *parser_, [self = shared()](error_code ec, std::size_t n) {
      self->received_ += n;
      self->onHeader(ec);
    });
  }

  void onHeader(error_code ec) {
    if (ec) return readFailed(ec);
    auto& msg = parser_->get();
    version_ = msg.version();
    request_.method = std::string(msg.method_string());
    request_.target = std::string(msg.target());
    request_.headers.reserve(16);
    for (const auto& field : msg)
      request_.headers.emplace_back(lower(field.name_string()), std::string(field.value()));
    if (!parseTarget(request_.target, request_.path, request_.query))
      return answerProblem(TransportProblem::Malformed);
    keep_alive_ = msg.keep_alive();
    if (const auto length = parser_->content_length(); length && *length > t_.limits.max_body_bytes)
      return answerProblem(TransportProblem::BodyTooLarge);
    if (auto early = t_.handler.onHeaders(request_)) {
      request_.received = Clock::now();
      if (!parser_->is_done()) early->close = true;  // the body is not read: no next request can follow it
      return write(std::move(*early));
    }
    if (parser_->is_done()) return onRequest();
    if (beast::iequals(msg[http::field::expect], "100-continue")) {
      continue_.emplace(http::status::continue_, msg.version());
      arm(Clock::now() + t_.limits.write_deadline, Phase::Close);
      return http::async_write(stream_, *continue_, [self = shared()](error_code wec, std::size_t) {
        self->continue_.reset();
        if (wec) return self->hardClose();
        self->readBody();
      });
    }
    readBody();
  }

  void readBody() {
    arm(readDeadline(), Phase::CancelRead);
    http::async_read_some(stream_, buffer_, *parser_, [self = shared()](error_code ec, std::size_t n) {
      self->received_ += n;
      if (ec) return self->readFailed(ec);
      if (self->parser_->is_done()) return self->onRequest();
      self->readBody();
    });
  }

  void readFailed(error_code ec) {
    if (timed_out_) {
      // Nothing of a request arrived: a quiet close, as for an idle keep-alive connection.
      if (received_ == 0 && buffer_.size() == 0 && !(parser_ && parser_->got_some())) return hardClose();
      return answerProblem(TransportProblem::Timeout);
    }
    if (ec == http::error::header_limit) return answerProblem(TransportProblem::HeadersTooLarge);
    if (ec == http::error::body_limit) return answerProblem(TransportProblem::BodyTooLarge);
    if (ec == http::error::end_of_stream || ec == net::error::eof || ec == net::error::connection_reset ||
        ec == net::error::operation_aborted || ec == http::error::partial_message ||
        ec == ssl::error::stream_truncated)
      return hardClose();
    // The bytes are not HTTP/1.x (bad method, version, header syntax, chunk encoding...).
    answerProblem(TransportProblem::Malformed);
  }

  void onRequest() {
    request_.received = Clock::now();
    request_.body = std::move(parser_->get().body());
    parser_.reset();
    // While the handler works no read is pending: the deadline is the answer's, far enough for any plan
    // (bounded by its own deadline_ms) to be written; the drain's timeout cuts it at SIGTERM.
    arm(Clock::time_point::max(), Phase::Close);
    // The request goes to the handler; what onAnswered needs of it stays here.
    Request handed = std::move(request_);
    request_ = Request{};
    request_.method = handed.method;
    request_.target = handed.target;
    request_.path = handed.path;
    request_.remote = handed.remote;
    request_.received = handed.received;
    request_.request_id = handed.request_id;
    request_.route = handed.route;
    // The handler answers through this, from any thread; the guard keeps run() going until it does.
    // dispatch: an answer made on this connection's own strand is written at once; one made elsewhere (a plan
    // on a planner thread) is posted to it.
    auto guard = net::make_work_guard(t_.ioc);
    t_.handler.onRequest(
        std::move(handed), [self = shared(), guard = std::move(guard)](Response response) mutable {
          net::dispatch(self->stream_.get_executor(), [self, response = std::move(response)]() mutable {
            self->write(std::move(response));
          });
          guard.reset();
        });
  }

  void answerProblem(TransportProblem problem) {
    request_.received = Clock::now();
    Response response = t_.handler.transportProblem(problem, request_);
    response.close = true;
    write(std::move(response));
  }

  void write(Response response) {
    if (closed_) return;  // closed meanwhile (drain timeout): nothing to write to
    const bool head = request_.method == "HEAD";
    out_.emplace(static_cast<http::status>(response.status), version_);
    auto& res = *out_;
    for (auto& [name, value] : response.headers) res.insert(name, value);
    if (!response.content_type.empty()) res.set(http::field::content_type, response.content_type);
    res.body() = std::move(response.body);
    res.keep_alive(keep_alive_ && !response.close && !t_.stopping.load());
    res.prepare_payload();
    if (head) res.body().clear();  // HEAD: the headers of the GET answer, Content-Length included
    answered_bytes_ = res.body().size();
    arm(Clock::now() + t_.limits.write_deadline +
            std::chrono::milliseconds(answered_bytes_ * 1000 / std::max<std::size_t>(1, t_.limits.min_rate)),
        Phase::Close);
    http::async_write(stream_, res, [self = shared()](error_code ec, std::size_t) { self->onWritten(ec); });
  }

  void onWritten(error_code ec) {
    const bool keep = !ec && out_->keep_alive();
    t_.handler.onAnswered(request_, static_cast<int>(out_->result_int()), answered_bytes_,
                          Clock::now() - request_.received);
    out_.reset();
    if (ec) return hardClose();
    if (!keep) return gracefulClose();
    waitForRequest();
  }

  // After the last answer: TLS close_notify, or shut the write side and drop what still arrives (kLinger).
  void gracefulClose() {
    idle_.store(false);
    arm(Clock::now() + kLinger, Phase::Close);
    if constexpr (kTls) {
      stream_.async_shutdown([self = shared()](error_code) { self->hardClose(); });
    } else {
      error_code ignored;
      socket().shutdown(tcp::socket::shutdown_send, ignored);
      linger();
    }
  }

  void linger() {
    if (lingered_ > kLingerBytes) return hardClose();
    socket().async_read_some(net::buffer(drop_), [self = shared()](error_code ec, std::size_t n) {
      self->lingered_ += n;
      if (ec) return self->hardClose();
      self->linger();
    });
  }

  void hardClose() {
    idle_.store(false);
    if (closed_) return;
    closed_ = true;
    timer_.cancel();
    error_code ignored;
    socket().shutdown(tcp::socket::shutdown_both, ignored);
    socket().close(ignored);
  }

  HttpTransport::Impl& t_;
  Stream stream_;
  net::steady_timer timer_;
  Clock::time_point deadline_{};
  Phase phase_ = Phase::Close;
  bool timer_running_ = false;
  unsigned generation_ = 0;
  bool timed_out_ = false;
  bool closed_ = false;
  bool rejecting_;
  std::string peer_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::response<http::empty_body>> continue_;
  std::optional<http::response<http::string_body>> out_;
  Request request_;
  std::size_t answered_bytes_ = 0;
  Clock::time_point accepted_, first_byte_;
  std::size_t received_ = 0;
  std::size_t lingered_ = 0;
  bool keep_alive_ = false;
  unsigned version_ = 11;  ///< HTTP version of the request being answered (10 or 11)
  std::array<char, 4096> drop_{};
};

}  // namespace

void HttpTransport::Impl::accept() {
  acceptor.async_accept(net::make_strand(ioc), [this](error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
      // EMFILE and the like: the connection stays in the backlog; try again shortly rather than spin.
      auto timer = std::make_shared<net::steady_timer>(control, std::chrono::milliseconds(50));
      timer->async_wait([this, timer](error_code) {
        if (acceptor.is_open()) accept();
      });
      return;
    }
    onAccepted(std::move(socket));
    accept();
  });
}

bool HttpTransport::Impl::evictIdle() {
  // The oldest idle connection; the shared_ptr outlives the lock (a session's destructor takes it).
  std::shared_ptr<SessionBase> victim;
  {
    std::lock_guard lock(sessions_mutex);
    for (auto& weak : sessions) {
      if (auto s = weak.lock(); s && s->idle()) {
        victim = std::move(s);
        break;
      }
    }
  }
  return victim && victim->closeIfIdle();
}

void HttpTransport::Impl::onAccepted(tcp::socket socket) {
  error_code ignored;
  socket.set_option(tcp::no_delay(true), ignored);  // else Nagle + delayed ACK hold keep-alive answers ~40 ms
  bool reject = false;
  if (open.load() >= limits.max_connections && !evictIdle()) {
    if (rejecting.load() >= kRejectingMax) {
      socket.close(ignored);
      return;
    }
    reject = true;
  }
  std::shared_ptr<SessionBase> session;
  if (tls) {
    session = std::make_shared<Session<ssl::stream<tcp::socket>>>(
        *this, ssl::stream<tcp::socket>(std::move(socket), *tls), reject);
  } else {
    session = std::make_shared<Session<tcp::socket>>(*this, std::move(socket), reject);
  }
  if (reject) {
    ++rejecting;
  } else {
    handler.onConnections(++open);
    std::lock_guard lock(sessions_mutex);
    sessions.push_back(session);
    session->registration = std::prev(sessions.end());
    session->registered = true;
  }
  session->start();
}

void HttpTransport::Impl::sessionEnded(bool counted) {
  if (!counted) {
    --rejecting;
    return;
  }
  const std::size_t now = --open;
  handler.onConnections(now);
  if (now == 0 && stopping.load()) net::post(control, [this] { drain_timer.cancel(); });
}

void HttpTransport::Impl::forEachSession(const std::function<void(SessionBase&)>& fn) {
  std::vector<std::shared_ptr<SessionBase>> all;
  {
    std::lock_guard lock(sessions_mutex);
    for (auto& weak : sessions)
      if (auto s = weak.lock()) all.push_back(std::move(s));
  }
  for (auto& s : all) fn(*s);
}

void HttpTransport::Impl::beginDrain() {
  error_code ignored;
  acceptor.close(ignored);
  forEachSession([](SessionBase& s) { s.closeIfIdle(); });
  if (open.load() == 0) return;
  drain_timer.expires_after(limits.drain_timeout);
  drain_timer.async_wait([this](error_code ec) {
    if (ec) return;  // everything drained in time
    forEachSession([](SessionBase& s) { s.closeNow(); });
  });
}

HttpTransport::HttpTransport(TransportLimits limits, HttpHandler& handler, std::optional<TlsFiles> tls)
    : impl_(std::make_unique<Impl>(std::move(limits), handler)) {
  if (tls) {
    auto& ctx = impl_->tls.emplace(ssl::context::tls_server);
    ctx.set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 | ssl::context::no_sslv3 |
                    ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 | ssl::context::single_dh_use);
    try {
      ctx.use_certificate_chain_file(tls->certificate_chain.string());
      ctx.use_private_key_file(tls->private_key.string(), ssl::context::pem);
    } catch (const boost::system::system_error& e) {
      throw std::runtime_error("TLS certificate " + tls->certificate_chain.string() + " / key " +
                               tls->private_key.string() + ": " + e.code().message());
    }
  }
}

HttpTransport::~HttpTransport() = default;

bool HttpTransport::tls() const { return impl_->tls.has_value(); }

int HttpTransport::bind(const std::string& host, int port) {
  error_code ec;
  const auto address = net::ip::make_address(host == "localhost" ? "127.0.0.1" : host, ec);
  if (ec) throw std::runtime_error("'" + host + "' is not an IP address");
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(port));
  auto& a = impl_->acceptor;
  a.open(endpoint.protocol(), ec);
  if (!ec) a.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) a.bind(endpoint, ec);
  if (!ec) a.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + ": " + ec.message());
  return a.local_endpoint().port();
}

void HttpTransport::run() {
  Impl& t = *impl_;
  net::dispatch(t.control, [&t] { t.accept(); });
  std::vector<std::thread> threads;
  for (int i = 1; i < t.limits.io_threads; ++i) threads.emplace_back([&t] { t.ioc.run(); });
  t.ioc.run();
  for (auto& th : threads) th.join();
}

void HttpTransport::stop() {
  Impl& t = *impl_;
  if (t.stopping.exchange(true)) return;
  net::post(t.control, [&t] { t.beginDrain(); });
}

}  // namespace followahead::server
