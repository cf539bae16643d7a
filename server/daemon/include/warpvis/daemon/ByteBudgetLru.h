#pragma once
// Objects kept by key under a byte budget, least recently used evicted first: the render
// thread's GPU volumes (one per opened dataset). The newest entry always stays, even alone over
// the budget (a frame needs its volume). Not thread-safe: one owner thread.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>

namespace warpvis::daemon {

template <class Value>
class ByteBudgetLru {
 public:
  explicit ByteBudgetLru(std::size_t budgetBytes) : mBudget(budgetBytes) {}

  // The entry for `key`, now the most recently used; nullptr when absent.
  Value* find(std::uint64_t key) {
    auto it = std::find_if(mEntries.begin(), mEntries.end(), [&](const Entry& e) { return e.key == key; });
    if (it == mEntries.end()) return nullptr;
    mEntries.splice(mEntries.begin(), mEntries, it);
    return mEntries.front().value.get();
  }

  // Adds `value` as the most recently used (replacing an entry of the same key), then evicts
  // from the least recently used end while over budget. Returns the number evicted.
  std::size_t insert(std::uint64_t key, std::unique_ptr<Value> value, std::size_t bytes) {
    erase(key);
    mEntries.push_front({key, std::move(value), bytes});
    mBytes += bytes;
    std::size_t evicted = 0;
    while (mBytes > mBudget && mEntries.size() > 1) {
      mBytes -= mEntries.back().bytes;
      mEntries.pop_back();
      ++evicted;
    }
    return evicted;
  }

  void erase(std::uint64_t key) {
    auto it = std::find_if(mEntries.begin(), mEntries.end(), [&](const Entry& e) { return e.key == key; });
    if (it == mEntries.end()) return;
    mBytes -= it->bytes;
    mEntries.erase(it);
  }

  std::size_t size() const { return mEntries.size(); }
  std::size_t bytes() const { return mBytes; }
  bool contains(std::uint64_t key) const {
    return std::any_of(mEntries.begin(), mEntries.end(), [&](const Entry& e) { return e.key == key; });
  }

 private:
  struct Entry {
    std::uint64_t key;
    std::unique_ptr<Value> value;
    std::size_t bytes;
  };
  std::size_t mBudget;
  std::list<Entry> mEntries;  // most recent first
  std::size_t mBytes = 0;
};

}  // namespace warpvis::daemon
