// The C API over insitu::Publisher.

#include <warpvis/insitu/Publisher.h>
#include <warpvis/insitu/insitu.h>

#include <string>

struct warpvis_publisher {
  std::unique_ptr<warpvis::insitu::Publisher> publisher;
  std::string lastError;
};

extern "C" {

warpvis_publisher* warpvis_publisher_create(const char* url, const char* dataset, int queue_steps, int policy,
                                            int block_timeout_ms) {
  return warpvis_publisher_create_rank(url, dataset, 0, 1, queue_steps, policy, block_timeout_ms);
}

warpvis_publisher* warpvis_publisher_create_rank(const char* url, const char* dataset, int rank, int ranks,
                                                 int queue_steps, int policy, int block_timeout_ms) {
  if (!url || !dataset || queue_steps < 1 || (policy != WARPVIS_DROP_OLDEST && policy != WARPVIS_BLOCK)) return nullptr;
  if (ranks < 1 || rank < 0 || rank >= ranks) return nullptr;
  warpvis::insitu::PublisherOptions o;
  o.rank = rank;
  o.ranks = ranks;
  o.url = url;
  o.dataset = dataset;
  o.queueSteps = static_cast<std::size_t>(queue_steps);
  o.policy =
      policy == WARPVIS_BLOCK ? warpvis::insitu::OverflowPolicy::Block : warpvis::insitu::OverflowPolicy::DropOldest;
  o.blockTimeout = std::chrono::milliseconds(block_timeout_ms > 0 ? block_timeout_ms : 0);
  auto p = warpvis::insitu::Publisher::create(std::move(o));
  if (!p) return nullptr;
  return new warpvis_publisher{std::move(*p), {}};
}

int warpvis_publish_grid(warpvis_publisher* p, const char* zone, int ni, int nj, int nk, const double* x,
                         const double* y, const double* z) {
  if (!p) return WARPVIS_ERROR;
  auto ok = p->publisher->publishGrid(zone ? zone : "zone1", {ni, nj, nk}, x, y, z);
  if (!ok) {
    p->lastError = ok.error().message;
    return WARPVIS_ERROR;
  }
  return 0;
}

int warpvis_publish_step(warpvis_publisher* p, double time, const char* field, const float* values, long long count) {
  if (!p || !field || !values || count < 0) return WARPVIS_ERROR;
  auto r = p->publisher->publishStep(time, field, {values, static_cast<std::size_t>(count)});
  if (!r) {
    p->lastError = r.error().message;
    return WARPVIS_ERROR;
  }
  switch (*r) {
    case warpvis::insitu::PublishStatus::Queued: return WARPVIS_QUEUED;
    case warpvis::insitu::PublishStatus::QueuedDroppedOldest: return WARPVIS_QUEUED_DROPPED_OLDEST;
    case warpvis::insitu::PublishStatus::DroppedTimeout: return WARPVIS_DROPPED_TIMEOUT;
  }
  return WARPVIS_ERROR;
}

int warpvis_publisher_flush(warpvis_publisher* p, int timeout_ms) {
  return p && p->publisher->flush(std::chrono::milliseconds(timeout_ms)) ? 1 : 0;
}

void warpvis_publisher_get_stats(const warpvis_publisher* p, warpvis_publisher_stats* out) {
  if (!p || !out) return;
  const auto s = p->publisher->stats();
  *out = {s.published, s.sent, s.droppedOldest, s.droppedTimeout, s.refused, s.connects, s.queued, s.connected ? 1 : 0};
}

const char* warpvis_publisher_last_error(warpvis_publisher* p) {
  if (!p) return "";
  if (p->lastError.empty()) p->lastError = p->publisher->stats().lastError;
  return p->lastError.c_str();
}

void warpvis_publisher_destroy(warpvis_publisher* p) {
  delete p;
}

}  // extern "C"
