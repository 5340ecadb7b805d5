#pragma once
// Errors as values across the public API (the app-facing lucent/lucent.hpp
// and the library inside). The error kind maps 1:1 onto the
// exit codes (docs/architecture.md, "Errors and exit codes"), so the command
// line never has to guess.
#include <string>
#include <utility>
#include <variant>

namespace lucent {

enum class ErrorKind { usage = 2, input = 3, platform = 4 };

struct Error {
  ErrorKind kind = ErrorKind::platform;
  std::string message;
  int exitCode() const { return static_cast<int>(kind); }
};

inline Error usageError(std::string m) { return {ErrorKind::usage, std::move(m)}; }
inline Error inputError(std::string m) { return {ErrorKind::input, std::move(m)}; }
inline Error platformError(std::string m) { return {ErrorKind::platform, std::move(m)}; }

template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  const T& value() const& { return std::get<0>(v_); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Result for operations with no value.
class Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), ok_(false) {}
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const { return error_; }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace lucent
