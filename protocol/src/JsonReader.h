#pragma once
// Strict reading of one JSON object: typed getters that name the key in their errors, and a
// final check that no key was left unread (an unknown key is an error, not ignored).

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

namespace warpvis::protocol::detail {

// Thrown inside the parsers only; parseRequest and the *FromJson functions turn it into an error.
struct FieldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& j, std::string where) : mJson(j), mWhere(std::move(where)) {
    if (!j.is_object()) fail(mWhere, "expected a JSON object");
  }

  [[noreturn]] static void fail(const std::string& key, const std::string& what) {
    throw FieldError(key + ": " + what);
  }

  bool has(const char* key) const { return mJson.contains(key) && !mJson.at(key).is_null(); }

  const nlohmann::json* raw(const char* key) {
    mSeen.insert(key);
    if (!has(key)) return nullptr;
    return &mJson.at(key);
  }

  std::string path(const char* key) const { return mWhere + "." + key; }

  std::optional<std::string> string(const char* key) {
    const nlohmann::json* v = raw(key);
    if (!v) return std::nullopt;
    if (!v->is_string()) fail(path(key), "expected a string");
    return v->get<std::string>();
  }

  std::optional<std::int64_t> integer(const char* key, std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                                      std::int64_t hi = std::numeric_limits<std::int64_t>::max()) {
    const nlohmann::json* v = raw(key);
    if (!v) return std::nullopt;
    return integerValue(*v, path(key), lo, hi);
  }

  std::optional<double> number(const char* key) {
    const nlohmann::json* v = raw(key);
    if (!v) return std::nullopt;
    return numberValue(*v, path(key));
  }

  std::optional<bool> boolean(const char* key) {
    const nlohmann::json* v = raw(key);
    if (!v) return std::nullopt;
    if (!v->is_boolean()) fail(path(key), "expected true or false");
    return v->get<bool>();
  }

  std::optional<nlohmann::json> object(const char* key) {
    const nlohmann::json* v = raw(key);
    if (!v) return std::nullopt;
    if (!v->is_object()) fail(path(key), "expected a JSON object");
    return *v;
  }

  template <std::size_t N>
  std::optional<std::array<double, N>> numbers(const char* key) {
    const nlohmann::json* v = raw(key);
    if (!v) return std::nullopt;
    if (!v->is_array() || v->size() != N) fail(path(key), "expected " + std::to_string(N) + " numbers");
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = numberValue((*v)[i], path(key));
    return out;
  }

  template <std::size_t N>
  std::optional<std::array<std::int64_t, N>> integers(const char* key, std::int64_t lo, std::int64_t hi) {
    const nlohmann::json* v = raw(key);
    if (!v) return std::nullopt;
    if (!v->is_array() || v->size() != N) fail(path(key), "expected " + std::to_string(N) + " integers");
    std::array<std::int64_t, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = integerValue((*v)[i], path(key), lo, hi);
    return out;
  }

  // Every key of the object must have been asked for.
  void finish(std::initializer_list<const char*> alsoAllowed = {}) const {
    for (const char* k : alsoAllowed) mSeenExtra.insert(k);
    for (auto it = mJson.begin(); it != mJson.end(); ++it) {
      if (!mSeen.count(it.key()) && !mSeenExtra.count(it.key())) fail(mWhere + "." + it.key(), "unknown key");
    }
  }

  static std::int64_t integerValue(const nlohmann::json& v, const std::string& where, std::int64_t lo,
                                   std::int64_t hi) {
    std::int64_t x = 0;
    if (v.is_number_integer()) {
      if (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
        fail(where, "out of range");
      x = v.get<std::int64_t>();
    } else if (v.is_number_float()) {
      // JavaScript sends 3.0 as 3; a true fraction is an error.
      const double d = v.get<double>();
      if (!(std::abs(d) < 9.0e15) || d != std::floor(d)) fail(where, "expected an integer");
      x = static_cast<std::int64_t>(d);
    } else {
      fail(where, "expected an integer");
    }
    if (x < lo || x > hi) {
      fail(where, std::to_string(x) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
    }
    return x;
  }

  static double numberValue(const nlohmann::json& v, const std::string& where) {
    if (!v.is_number()) fail(where, "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(where, "expected a finite number");
    return d;
  }

 private:
  const nlohmann::json& mJson;
  std::string mWhere;
  std::set<std::string, std::less<>> mSeen;
  mutable std::set<std::string, std::less<>> mSeenExtra;
};

}  // namespace warpvis::protocol::detail
