#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace followahead::client {

enum class ErrorKind {
  Connection,       ///< could not connect, or the connection broke (after every retry)
  Timeout,          ///< the call's deadline or the read timeout passed
  Overloaded,       ///< 503 after every retry (or a Retry-After beyond the call's deadline)
  Problem,          ///< the server answered 4xx/5xx; `status`, `title`, `detail`, `errors` from problem+json
  Protocol,         ///< the answer is not what the API promises (not JSON, missing fields)
  InvalidArgument,  ///< the caller's request cannot be sent (non-finite numbers, bad map id)
};

const char* toString(ErrorKind kind);

/// One entry of a problem+json `errors` list: where in the request (RFC 6901 JSON pointer) and what is wrong.
struct FieldError {
  std::string pointer;
  std::string message;
};

struct Error {
  ErrorKind kind = ErrorKind::Connection;
  int status = 0;  ///< HTTP status; 0 when no answer came
  std::string type;
  std::string title;
  std::string detail;
  std::vector<FieldError> errors;
  std::optional<double> retry_after;  ///< s, from the last 503's Retry-After
  int attempts = 0;                   ///< how many times the request was sent
  std::string request_id;

  /// One line for logs: "problem 422 (Unprocessable): history not increasing [/human/history/1/t: ...]".
  std::string message() const;
};

/// A value or an Error; converts to bool (true = value). Network failures never throw.
template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT: implicit on purpose
  Result(Error error) : v_(std::move(error)) {}  // NOLINT

  explicit operator bool() const { return v_.index() == 0; }
  T& value() { return std::get<0>(v_); }
  const T& value() const { return std::get<0>(v_); }
  T* operator->() { return &std::get<0>(v_); }
  const T* operator->() const { return &std::get<0>(v_); }
  T& operator*() { return value(); }
  const T& operator*() const { return value(); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

/// For calls that answer nothing but success.
struct Done {};

}  // namespace followahead::client
