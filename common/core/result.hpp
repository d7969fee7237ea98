#pragma once

#include <string>
#include <utility>
#include <variant>

namespace shipauto {

// An error for run-time paths where exceptions are not used (MODELS and nodes).
struct Error {
  std::string message;
};

// Either a value or an Error. Small on purpose: ok(), value(), error(). [[nodiscard]]: the one
// error style of shipauto's fallible functions, whose result a caller cannot drop unread.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : data_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<T>(data_); }
  T& value() & { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  const std::string& error() const { return std::get<Error>(data_).message; }

 private:
  std::variant<T, Error> data_;
};

}  // namespace shipauto
