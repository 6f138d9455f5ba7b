#pragma once
// RingLog<Record, kCapacity>: lock-free single-producer / single-consumer ring of fixed-size
// records. The producer (the control loop) calls try_push(), which never blocks or allocates:
// when the ring is full the record is dropped and counted. The consumer (a non-real-time thread)
// calls try_pop() / drain(). Exactly one producer thread and one consumer thread.
//
// CsvDrainer<Ring>: a std::thread that drains a ring into a CSV file (header + one row per
// record) and reports records written and dropped. Records used with it provide
//   static const char* csv_header();                 // e.g. "cycle,t_ns,tau0"
//   void write_csv(std::FILE* out) const;            // one row, without the newline

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <new>
#include <string>
#include <thread>
#include <type_traits>

namespace runtime::core {

inline constexpr std::size_t kCacheLine = 64;

template <class Record, std::size_t kCapacity>
class RingLog {
  static_assert(kCapacity >= 2 && (kCapacity & (kCapacity - 1)) == 0,
                "RingLog capacity must be a power of two");
  static_assert(std::is_trivially_copyable_v<Record>, "RingLog records must be trivially copyable");
  static_assert(std::atomic<std::size_t>::is_always_lock_free);
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

 public:
  using RecordType = Record;
  static constexpr std::size_t kSize = kCapacity;

  // Producer side. Returns false (and counts a drop) when full.
  bool try_push(const Record& record) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ >= kCapacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ >= kCapacity) {
        dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & kMask] = record;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side.
  bool try_pop(Record& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = slots_[tail & kMask];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer side: pops up to max_records, calling sink(const Record&) for each. Returns count.
  template <class Sink>
  std::size_t drain(Sink&& sink, std::size_t max_records = std::numeric_limits<std::size_t>::max()) {
    std::size_t n = 0;
    Record record{};
    while (n < max_records && try_pop(record)) {
      sink(static_cast<const Record&>(record));
      ++n;
    }
    return n;
  }

  [[nodiscard]] std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_acquire); }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::size_t size_approx() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return kCapacity; }

 private:
  static constexpr std::size_t kMask = kCapacity - 1;

  // Producer-owned line: write index (+ its cached copy of the read index) and the drop count.
  alignas(kCacheLine) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;
  std::atomic<std::uint64_t> dropped_{0};
  // Consumer-owned line.
  alignas(kCacheLine) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;
  alignas(kCacheLine) Record slots_[kCapacity]{};
};

template <class Ring>
class CsvDrainer {
  using Record = typename Ring::RecordType;

 public:
  explicit CsvDrainer(Ring& ring, std::chrono::microseconds poll = std::chrono::microseconds(1000))
      : ring_(ring), poll_(poll) {}
  CsvDrainer(const CsvDrainer&) = delete;
  CsvDrainer& operator=(const CsvDrainer&) = delete;
  ~CsvDrainer() { stop(); }

  // Opens `path`, writes the header and starts draining. False (see error()) if not openable or
  // already running.
  bool start(const std::string& path) {
    if (thread_.joinable()) {
      error_ = "already running";
      return false;
    }
    file_ = std::fopen(path.c_str(), "w");
    if (file_ == nullptr) {
      error_ = "cannot open " + path + " for writing";
      return false;
    }
    std::fputs(Record::csv_header(), file_);
    std::fputc('\n', file_);
    stop_.store(false, std::memory_order_relaxed);
    thread_ = std::thread([this] { run(); });
    return true;
  }

  // Drains whatever the producer pushed before this call, closes the file and joins.
  // Returns false if a write failed.
  bool stop() {
    if (!thread_.joinable()) return !write_failed_;
    stop_.store(true, std::memory_order_release);
    thread_.join();
    if (std::fclose(file_) != 0) write_failed_ = true;
    file_ = nullptr;
    if (write_failed_ && error_.empty()) error_ = "write failed";
    return !write_failed_;
  }

  [[nodiscard]] std::uint64_t records_written() const noexcept {
    return written_.load(std::memory_order_acquire);
  }
  [[nodiscard]] std::uint64_t records_dropped() const noexcept { return ring_.dropped(); }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }  // after start/stop

 private:
  void run() {
    const auto write = [this](const Record& record) {
      record.write_csv(file_);
      if (std::fputc('\n', file_) == EOF) write_failed_ = true;
      written_.store(written_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
    };
    for (;;) {
      const bool stopping = stop_.load(std::memory_order_acquire);
      const std::size_t n = ring_.drain(write);
      if (stopping) {
        ring_.drain(write);  // anything pushed before stop() that the first pass raced with
        break;
      }
      if (n == 0) std::this_thread::sleep_for(poll_);
    }
    if (std::fflush(file_) != 0) write_failed_ = true;
  }

  Ring& ring_;
  std::chrono::microseconds poll_;
  std::FILE* file_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0};
  bool write_failed_ = false;  // written by the drain thread, read after join
  std::string error_;
};

}  // namespace runtime::core
