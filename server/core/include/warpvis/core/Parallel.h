#pragma once
// parallelFor: runs fn(task) for task in [0, count) on `threads` threads, tasks handed out by
// an atomic counter (dynamic balance). fn must only write state owned by its task. Shared by the
// warp builder, the error measurement and the CPU reference renderer.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace warpvis {

inline int threadCount(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

template <class Fn>
void parallelFor(std::int64_t count, int threads, Fn&& fn) {
  std::atomic<std::int64_t> next{0};
  auto worker = [&] {
    for (std::int64_t t = next++; t < count; t = next++) fn(t);
  };
  const int n = static_cast<int>(std::min<std::int64_t>(threadCount(threads), count));
  std::vector<std::thread> pool;
  for (int i = 1; i < n; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

}  // namespace warpvis
