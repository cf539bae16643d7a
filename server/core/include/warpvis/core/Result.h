#pragma once
// Result<T>: a value or an Error, shaped like std::expected (C++23, which clang 14 and g++ 12
// in C++20 mode lack). Used at module boundaries: decoding, EGL/shader set-up, encoding.

#include <cassert>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

namespace warpvis {

// Stable error categories; service code maps them to protocol error codes.
enum class ErrorCode {
  InvalidArgument,  // a parameter or option has a bad value
  NotFound,         // a file, device or name does not exist
  BadData,          // a file or message is malformed
  LimitExceeded,    // a size or memory limit would be exceeded
  Unavailable,      // a system facility (EGL device, GL version) is missing
  Internal,         // a bug or an unexpected failure of a library call
  Cancelled,        // stopped on request: nobody waits for the result any more
};

const char* toString(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::Internal;
  std::string message;  // names what is wrong: the file, field, offset or option, and what was expected
};

inline Error makeError(ErrorCode code, std::string message) {
  return Error{code, std::move(message)};
}

template <class T>
class [[nodiscard]] Result {
 public:
  using value_type = T;

  Result(T value) : mStorage(std::in_place_index<0>, std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : mStorage(std::in_place_index<1>, std::move(error)) {}  // NOLINT

  bool hasValue() const { return mStorage.index() == 0; }
  explicit operator bool() const { return hasValue(); }

  T& value() & {
    assert(hasValue());
    return std::get<0>(mStorage);
  }
  const T& value() const& {
    assert(hasValue());
    return std::get<0>(mStorage);
  }
  T&& value() && {
    assert(hasValue());
    return std::get<0>(std::move(mStorage));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const {
    assert(!hasValue());
    return std::get<1>(mStorage);
  }

 private:
  std::variant<T, Error> mStorage;
};

// Result<void>: success or an Error.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : mError(std::move(error)), mFailed(true) {}  // NOLINT: implicit by design
  bool hasValue() const { return !mFailed; }
  explicit operator bool() const { return hasValue(); }
  const Error& error() const {
    assert(mFailed);
    return mError;
  }

 private:
  Error mError;
  bool mFailed = false;
};

}  // namespace warpvis
