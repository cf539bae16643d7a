#include <warpvis/client/Client.h>
#include <warpvis/insitu/Publisher.h>

#include <condition_variable>
#include <cstring>
#include <deque>
#include <iostream>
#include <mutex>
#include <thread>

namespace warpvis::insitu {

using Clock = std::chrono::steady_clock;

struct Publisher::Impl {
  PublisherOptions options;
  client::Endpoint endpoint;

  mutable std::mutex mutex;
  std::condition_variable wake;   // the sender: a step, a grid or stop
  std::condition_variable space;  // publishers waiting for room (Block)
  struct Step {
    double time;
    std::string field;
    std::vector<float> values;
  };
  std::deque<Step> queue;
  bool sending = false;  // the sender holds a step taken from the queue
  // The grid: request and payload, and a version bumped per publishGrid.
  protocol::PublishGrid grid;
  std::shared_ptr<const std::vector<std::uint8_t>> gridPayload;
  std::uint64_t gridVersion = 0;
  std::int64_t nodes = 0;
  bool stopping = false;
  PublisherStats stats;
  std::thread thread;

  void say(const std::string& message) {
    if (options.report) {
      options.report(message);
    } else {
      std::cerr << "warpvis-insitu: " << message << '\n';
    }
  }

  void run();
};

namespace {

std::uint64_t nodesOf(const std::vector<ZoneGrid>& zones) {
  std::uint64_t n = 0;
  for (const auto& z : zones) n += static_cast<std::uint64_t>(z.dims.nodes());
  return n;
}

}  // namespace

Result<std::unique_ptr<Publisher>> Publisher::create(PublisherOptions options) {
  auto endpoint = client::parseUrl(options.url);
  if (!endpoint) return endpoint.error();
  if (!options.token.empty()) endpoint->token = options.token;
  if (options.queueSteps < 1) return makeError(ErrorCode::InvalidArgument, "insitu: the queue needs room for a step");
  if (options.ranks < 1 || options.rank < 0 || options.rank >= options.ranks) {
    return makeError(ErrorCode::InvalidArgument, "insitu: rank " + std::to_string(options.rank) + " of " +
                                                     std::to_string(options.ranks) + " ranks is not a rank");
  }
  // Routed like a viewer of the dataset: behind a fleet's proxy every rank, and every session
  // that watches, reach the one daemon that assembles it.
  endpoint->dataset = std::string("live/") + options.dataset;
  auto impl = std::make_unique<Impl>();
  impl->options = std::move(options);
  impl->endpoint = *endpoint;
  Impl* raw = impl.get();
  impl->thread = std::thread([raw] { raw->run(); });
  return std::unique_ptr<Publisher>(new Publisher(std::move(impl)));
}

Publisher::Publisher(std::unique_ptr<Impl> impl) : mImpl(std::move(impl)) {}

Publisher::~Publisher() {
  flush(mImpl->options.closeTimeout);
  {
    std::lock_guard lock(mImpl->mutex);
    mImpl->stopping = true;
  }
  mImpl->wake.notify_all();
  mImpl->space.notify_all();
  mImpl->thread.join();
}

Result<void> Publisher::publishGrid(std::vector<ZoneGrid> zones) {
  if (zones.empty()) return makeError(ErrorCode::InvalidArgument, "publishGrid: no zone");
  protocol::PublishGrid request;
  request.dataset = mImpl->options.dataset;
  request.coords = mImpl->options.coordsFloat32 ? "float32" : "float64";
  if (mImpl->options.ranks > 1) {
    request.rank = mImpl->options.rank;
    request.ranks = mImpl->options.ranks;
  }
  const std::size_t bytesPer = mImpl->options.coordsFloat32 ? 4 : 8;
  auto payload = std::make_shared<std::vector<std::uint8_t>>(nodesOf(zones) * 3 * bytesPer);
  std::uint8_t* out = payload->data();
  for (const ZoneGrid& z : zones) {
    if (auto ok = grid::validateDims(z.dims, 24, std::int64_t{1} << 40, "publishGrid zone '" + z.name + "'"); !ok)
      return ok.error();
    if (z.xyz.size() != static_cast<std::size_t>(z.dims.nodes()) * 3) {
      return makeError(ErrorCode::InvalidArgument, "publishGrid zone '" + z.name +
                                                       "': " + std::to_string(z.xyz.size()) +
                                                       " coordinates, expected 3 × " + std::to_string(z.dims.nodes()));
    }
    request.zones.push_back({z.name, {z.dims.ni, z.dims.nj, z.dims.nk}});
    if (bytesPer == 8) {
      std::memcpy(out, z.xyz.data(), z.xyz.size() * 8);
    } else {
      for (std::size_t n = 0; n < z.xyz.size(); ++n) {
        const float f = static_cast<float>(z.xyz[n]);
        std::memcpy(out + n * 4, &f, 4);
      }
    }
    out += z.xyz.size() * bytesPer;
  }
  {
    std::lock_guard lock(mImpl->mutex);
    if (mImpl->gridVersion > 0) {
      bool same = mImpl->grid.zones.size() == request.zones.size();
      for (std::size_t i = 0; same && i < request.zones.size(); ++i)
        same = mImpl->grid.zones[i].dims == request.zones[i].dims;
      if (!same) {
        return makeError(ErrorCode::InvalidArgument,
                         "publishGrid: a moved grid keeps its zones and dims (use another dataset name)");
      }
    }
    mImpl->grid = std::move(request);
    mImpl->gridPayload = std::move(payload);
    mImpl->nodes = static_cast<std::int64_t>(nodesOf(zones));
    ++mImpl->gridVersion;
  }
  mImpl->wake.notify_all();
  return {};
}

Result<void> Publisher::publishGrid(const std::vector<grid::Zone>& zones) {
  std::vector<ZoneGrid> grids;
  for (const grid::Zone& z : zones) {
    ZoneGrid g{z.name(), z.dims(), {}};
    g.xyz.resize(z.coords().size() * 3);
    std::memcpy(g.xyz.data(), z.coords().data(), g.xyz.size() * sizeof(double));
    grids.push_back(std::move(g));
  }
  return publishGrid(std::move(grids));
}

Result<void> Publisher::publishGrid(const std::string& zone, grid::Dims dims, const double* x, const double* y,
                                    const double* z) {
  if (!x || !y || !z) return makeError(ErrorCode::InvalidArgument, "publishGrid: null coordinates");
  ZoneGrid g{zone, dims, {}};
  const auto n = static_cast<std::size_t>(std::max<std::int64_t>(dims.nodes(), 0));
  g.xyz.resize(n * 3);
  for (std::size_t i = 0; i < n; ++i) {
    g.xyz[3 * i] = x[i];
    g.xyz[3 * i + 1] = y[i];
    g.xyz[3 * i + 2] = z[i];
  }
  std::vector<ZoneGrid> zones;
  zones.push_back(std::move(g));
  return publishGrid(std::move(zones));
}

Result<PublishStatus> Publisher::publishStep(double time, const std::string& field, std::span<const float> values) {
  const auto t0 = Clock::now();
  Impl& m = *mImpl;
  std::unique_lock lock(m.mutex);
  if (m.gridVersion == 0) return makeError(ErrorCode::InvalidArgument, "publishStep: publish the grid first");
  if (static_cast<std::int64_t>(values.size()) != m.nodes) {
    return makeError(ErrorCode::InvalidArgument, "publishStep: " + std::to_string(values.size()) +
                                                     " values, the grid has " + std::to_string(m.nodes) + " nodes");
  }
  ++m.stats.published;
  PublishStatus status = PublishStatus::Queued;
  if (m.queue.size() >= m.options.queueSteps) {
    if (m.options.policy == OverflowPolicy::DropOldest) {
      m.queue.pop_front();
      ++m.stats.droppedOldest;
      status = PublishStatus::QueuedDroppedOldest;
      if (m.stats.droppedOldest == 1 || m.stats.droppedOldest % 100 == 0) {
        lock.unlock();
        m.say("queue full (daemon slow or gone): dropping the oldest steps (" + std::to_string(m.stats.droppedOldest) +
              " so far)");
        lock.lock();
      }
    } else {
      const bool room = m.space.wait_for(lock, m.options.blockTimeout,
                                         [&] { return m.stopping || m.queue.size() < m.options.queueSteps; });
      if (!room || m.stopping) {
        ++m.stats.droppedTimeout;
        const auto n = m.stats.droppedTimeout;
        m.stats.copySecondsTotal += std::chrono::duration<double>(Clock::now() - t0).count();
        lock.unlock();
        if (n == 1 || n % 100 == 0) {
          m.say("queue full for " + std::to_string(m.options.blockTimeout.count()) + " ms: step dropped (" +
                std::to_string(n) + " so far)");
        }
        return PublishStatus::DroppedTimeout;
      }
    }
  }
  lock.unlock();
  // The bounded copy, outside the lock (the sender keeps going meanwhile).
  Impl::Step step{time, field, std::vector<float>(values.begin(), values.end())};
  lock.lock();
  m.queue.push_back(std::move(step));
  m.stats.copySecondsTotal += std::chrono::duration<double>(Clock::now() - t0).count();
  lock.unlock();
  m.wake.notify_all();
  return status;
}

bool Publisher::flush(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mImpl->mutex);
  return mImpl->space.wait_for(lock, timeout, [&] { return mImpl->queue.empty() && !mImpl->sending; });
}

PublisherStats Publisher::stats() const {
  std::lock_guard lock(mImpl->mutex);
  PublisherStats s = mImpl->stats;
  s.queued = mImpl->queue.size();
  return s;
}

void Publisher::Impl::run() {
  std::unique_ptr<client::Client> client;
  std::uint64_t sentGrid = 0;
  std::unique_lock lock(mutex);
  auto lost = [&](const std::string& why) {
    const bool was = stats.connected;
    stats.connected = false;
    stats.lastError = why;
    client.reset();
    if (was) {
      lock.unlock();
      say("connection lost: " + why + "; reconnecting every " + std::to_string(options.reconnectInterval.count()) +
          " ms");
      lock.lock();
    }
  };
  while (!stopping) {
    if (gridVersion == 0) {
      wake.wait(lock, [&] { return stopping || gridVersion > 0; });
      continue;
    }
    if (!client) {
      lock.unlock();
      auto c = client::Client::connect(endpoint, std::chrono::seconds(5));
      Result<protocol::HelloReply> hello = makeError(ErrorCode::Unavailable, "");
      if (c) {
        (*c)->setTimeout(options.answerTimeout);
        hello = (*c)->hello("warpvis-insitu");
      }
      lock.lock();
      if (!c || !hello) {
        stats.lastError = c ? hello.error().message : c.error().message;
        wake.wait_for(lock, options.reconnectInterval, [&] { return stopping; });
        continue;
      }
      client = std::move(*c);
      sentGrid = 0;
      ++stats.connects;
      stats.connected = true;
      const auto n = stats.connects;
      lock.unlock();
      say((n == 1 ? "connected to " : "reconnected to ") + options.url + " as live/" + options.dataset);
      lock.lock();
    }
    if (sentGrid != gridVersion) {
      const auto version = gridVersion;
      const auto request = grid;
      const auto payload = gridPayload;
      lock.unlock();
      auto r = client->publishGrid(request, *payload);
      lock.lock();
      if (!r) {
        if (!client->connection().isOpen()) {
          lost(r.error().message);
          continue;
        }
        stats.lastError = r.error().message;
        lock.unlock();
        say("the daemon refused the grid: " + r.error().message);
        lock.lock();
        wake.wait_for(lock, options.reconnectInterval, [&] { return stopping; });
        lost(r.error().message);  // try again on a fresh connection
        continue;
      }
      sentGrid = version;
      continue;
    }
    if (queue.empty()) {
      wake.wait(lock, [&] { return stopping || !queue.empty() || sentGrid != gridVersion; });
      continue;
    }
    Step step = std::move(queue.front());
    queue.pop_front();
    sending = true;
    lock.unlock();
    space.notify_all();
    protocol::PublishStep part{options.dataset, step.time, step.field, std::nullopt};
    if (options.ranks > 1) part.rank = options.rank;
    auto r = client->publishStep(part, step.values);
    lock.lock();
    sending = false;
    if (r) {
      ++stats.sent;
    } else if (!client->connection().isOpen()) {
      // Not sent: back to the front (unless newer steps already fill the queue and drop it).
      if (queue.size() < options.queueSteps) {
        queue.push_front(std::move(step));
      } else {
        ++stats.droppedOldest;
      }
      lost(r.error().message);
    } else {
      ++stats.refused;
      stats.lastError = r.error().message;
      lock.unlock();
      say("the daemon refused the step at t=" + std::to_string(step.time) + ": " + r.error().message);
      lock.lock();
    }
    space.notify_all();
  }
  lock.unlock();
  if (client) client->connection().close();
}

}  // namespace warpvis::insitu
