// Lock-free hand-offs between a real-time thread and the rest: the newest value (TripleBuffer)
// and a queue of values (SpscRing). One writer and one reader each; no call blocks, allocates or
// makes a system call.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace pronk {

// Single-producer single-consumer hand-off of the newest T. The writer fills writeSlot() and
// publish()es it; the reader calls update() and then reads read(). Slots are never shared
// between a writing and a reading thread; no call blocks or allocates.
template <typename T>
class TripleBuffer {
 public:
  T& writeSlot() { return slots_[w_]; }
  // The slot last published (the writer may read it; the reader never writes).
  const T& lastPublished() const { return slots_[last_]; }
  bool hasPublished() const { return published_; }
  void publish() {
    last_ = w_;
    published_ = true;
    w_ = state_.exchange(static_cast<std::uint8_t>(w_ | kFresh), std::memory_order_acq_rel) & kIndex;
  }
  // True if a newer slot was taken.
  bool update() {
    if ((state_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    r_ = state_.exchange(r_, std::memory_order_acq_rel) & kIndex;
    return true;
  }
  const T& read() const { return slots_[r_]; }

 private:
  static constexpr std::uint8_t kFresh = 4, kIndex = 3;
  std::array<T, 3> slots_{};
  std::atomic<std::uint8_t> state_{1};  // the middle slot, and whether it is fresh
  std::uint8_t w_ = 0, r_ = 2, last_ = 0;
  bool published_ = false;  // writer side only
};

// Single-producer single-consumer queue of N − 1 values of T (N a power of two). push() fails,
// and counts, when the reader has fallen behind: the real-time side never waits for it.
template <typename T, std::size_t N>
class SpscRing {
  static_assert((N & (N - 1)) == 0, "N must be a power of two");

 public:
  bool push(const T& v) {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_.load(std::memory_order_acquire) >= N - 1) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[h & (N - 1)] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }
  bool pop(T& out) {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
    out = slots_[t & (N - 1)];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::array<T, N> slots_{};
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace pronk
