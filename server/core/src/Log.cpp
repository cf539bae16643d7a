#include <warpvis/core/Log.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <mutex>

namespace warpvis::log {
namespace {

Level initialLevel() {
  Level l = Level::Info;
  if (const char* v = std::getenv("WARPVIS_LOG")) parseLevel(v, l);
  return l;
}

std::atomic<Level>& levelStorage() {
  static std::atomic<Level> s{initialLevel()};
  return s;
}

struct SinkState {
  std::mutex mutex;
  Sink sink;
};

SinkState& sinkState() {
  static SinkState s;
  return s;
}

void writeStderr(Level l, std::string_view message) {
  using clock = std::chrono::system_clock;
  const auto now = clock::now();
  const std::time_t t = clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%H:%M:%S", &tm);
  std::fprintf(stderr, "[%s.%03lld %s] %.*s\n", stamp, static_cast<long long>(ms), toString(l),
               static_cast<int>(message.size()), message.data());
}

}  // namespace

const char* toString(Level l) {
  switch (l) {
    case Level::Trace: return "trace";
    case Level::Debug: return "debug";
    case Level::Info: return "info";
    case Level::Warn: return "warn";
    case Level::Error: return "error";
    case Level::Off: return "off";
  }
  return "?";
}

bool parseLevel(std::string_view text, Level& out) {
  for (Level l : {Level::Trace, Level::Debug, Level::Info, Level::Warn, Level::Error, Level::Off}) {
    if (text == toString(l)) {
      out = l;
      return true;
    }
  }
  return false;
}

void setLevel(Level l) {
  levelStorage().store(l);
}
Level level() {
  return levelStorage().load();
}

Sink setSink(Sink sink) {
  SinkState& s = sinkState();
  std::lock_guard lock(s.mutex);
  std::swap(s.sink, sink);
  return sink;
}

void write(Level l, std::string_view message) {
  if (!enabled(l)) return;
  SinkState& s = sinkState();
  // The lock also keeps lines from different threads from interleaving on stderr.
  std::lock_guard lock(s.mutex);
  if (s.sink) {
    s.sink(l, message);
  } else {
    writeStderr(l, message);
  }
}

}  // namespace warpvis::log
