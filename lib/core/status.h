#pragma once
// Error handling at I/O and encode boundaries (after Draco's Status): a code that maps
// one-to-one onto the CLI's documented exit codes (../docs/cli.md) plus a message that
// names the file, the line or element, what is wrong and what to do.
// Kernels do not use this: they assert their preconditions.

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace st {

enum class Code : int {
  kOk = 0,
  kUsage = 1,         // bad command line
  kInvalidInput = 2,  // input could not be read or is invalid
  kProcessing = 3,    // processing failed
  kOutput = 4,        // output could not be written
  kVerifyFailed = 5,  // `verify` found the output outside its bounds
};

class Status {
 public:
  Status() = default;
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return {}; }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  int exit_code() const { return static_cast<int>(code_); }
  const std::string& message() const { return message_; }

 private:
  Code code_ = Code::kOk;
  std::string message_;
};

inline Status InvalidInput(std::string m) { return {Code::kInvalidInput, std::move(m)}; }
inline Status ProcessingError(std::string m) { return {Code::kProcessing, std::move(m)}; }
inline Status OutputError(std::string m) { return {Code::kOutput, std::move(m)}; }

// A value or the Status that explains why there is none.
template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}         // NOLINT: implicit by design
  Result(Status status) : v_(std::move(status)) {}  // NOLINT: must not be ok()

  bool ok() const { return std::holds_alternative<T>(v_); }
  const Status& status() const {
    static const Status kOk;
    return ok() ? kOk : std::get<Status>(v_);
  }
  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace st
