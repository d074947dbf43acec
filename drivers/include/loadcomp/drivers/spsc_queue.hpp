#pragma once
/// @file A bounded lock-free queue between one producer thread and one consumer thread.

#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <stdexcept>

namespace loadcomp::drivers {

/// A ring of `capacity` slots allocated at construction. push() and pop() are wait-free and
/// real-time safe (no allocation, no lock, no system call): push() copies into a free slot or
/// returns false when the ring is full, pop() copies out the oldest element or returns false
/// when it is empty. Exactly one thread may push and exactly one may pop.
template <typename T>
class SpscQueue {
 public:
  /// Throws std::invalid_argument for a capacity of 0.
  explicit SpscQueue(std::size_t capacity) : capacity_(capacity + 1), slots_(new T[capacity + 1]) {
    if (capacity == 0) throw std::invalid_argument("SpscQueue: capacity must be positive");
  }

  bool push(const T& value) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t next = tail + 1 == capacity_ ? 0 : tail + 1;
    if (next == head_.load(std::memory_order_acquire)) return false;
    slots_[tail] = value;
    tail_.store(next, std::memory_order_release);
    return true;
  }

  bool pop(T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    value = slots_[head];
    head_.store(head + 1 == capacity_ ? 0 : head + 1, std::memory_order_release);
    return true;
  }

  std::size_t capacity() const noexcept { return capacity_ - 1; }

 private:
  static constexpr std::size_t kLine = 64;  ///< keeps producer and consumer indices apart
  const std::size_t capacity_;              ///< slots, one always free
  std::unique_ptr<T[]> slots_;
  alignas(kLine) std::atomic<std::size_t> head_{0};  ///< next to pop, written by the consumer
  alignas(kLine) std::atomic<std::size_t> tail_{0};  ///< next to fill, written by the producer
};

}  // namespace loadcomp::drivers
