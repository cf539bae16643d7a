#pragma once
// A small thread-safe logger. Messages go to a sink (stderr by default); tests install their own
// sink to check what a module reported. Level from WARPVIS_LOG (trace|debug|info|warn|error|off).

#include <functional>
#include <string>
#include <string_view>

namespace warpvis::log {

enum class Level { Trace = 0, Debug, Info, Warn, Error, Off };

using Sink = std::function<void(Level, std::string_view message)>;

const char* toString(Level level);
// Parses "trace", "debug", "info", "warn", "error", "off"; false for anything else.
bool parseLevel(std::string_view text, Level& out);

void setLevel(Level level);
Level level();
inline bool enabled(Level l) {
  return l >= level() && l != Level::Off;
}

// Replaces the sink and returns the previous one; an empty sink restores stderr.
Sink setSink(Sink sink);

void write(Level level, std::string_view message);

inline void trace(std::string_view m) {
  write(Level::Trace, m);
}
inline void debug(std::string_view m) {
  write(Level::Debug, m);
}
inline void info(std::string_view m) {
  write(Level::Info, m);
}
inline void warn(std::string_view m) {
  write(Level::Warn, m);
}
inline void error(std::string_view m) {
  write(Level::Error, m);
}

}  // namespace warpvis::log
