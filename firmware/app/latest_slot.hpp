#pragma once
// The hand-off between two of mimicd's threads: latest value wins. The producer fills back() and
// publishes it; the consumer takes the newest published value, if it has not taken it yet. Three
// buffers (one being written, one published, one being read) so neither side waits for the other
// to finish with its buffer: no backlog (an unread value is replaced by a newer one and counted
// as dropped), nothing taken twice, nothing allocated after construction.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <utility>

namespace mimic::app {

template <typename T>
class LatestSlot {
 public:
  // The three buffers start as copies of `initial` (sized once: a vector's copy keeps its size,
  // not its capacity, so size what must not allocate later).
  explicit LatestSlot(const T& initial) : buffers_{initial, initial, initial} {}
  LatestSlot(const LatestSlot&) = delete;
  LatestSlot& operator=(const LatestSlot&) = delete;

  // Producer: the buffer to fill, then publish() it.
  T& back() { return buffers_[back_]; }
  void publish() {
    {
      std::lock_guard lock(mutex_);
      std::swap(back_, middle_);
      if (fresh_) ++dropped_;
      fresh_ = true;
      ++published_;
    }
    ready_.notify_one();
  }

  // Consumer: waits at most `timeout` for a value published since the last take; true when one
  // is in front().
  template <typename Rep, typename Period>
  bool take(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock lock(mutex_);
    if (!ready_.wait_for(lock, timeout, [&] { return fresh_ || stop_; }) || !fresh_) return false;
    std::swap(front_, middle_);
    fresh_ = false;
    return true;
  }
  const T& front() const { return buffers_[front_]; }
  T& front() { return buffers_[front_]; }

  // Wakes a consumer waiting in take() (which then returns false unless a value is there).
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    ready_.notify_all();
  }

  // Published values replaced before the consumer took them, and all published.
  std::uint64_t dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
  }
  std::uint64_t published() const {
    std::lock_guard lock(mutex_);
    return published_;
  }

 private:
  T buffers_[3];
  int back_ = 0, middle_ = 1, front_ = 2;
  bool fresh_ = false;
  bool stop_ = false;
  std::uint64_t dropped_ = 0, published_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
};

}  // namespace mimic::app
