// SPDX-License-Identifier: GPL-2.0-only
// Read-ahead of one item (a dump frame and what is loaded from it) in a second thread,
// while the caller works on the previous one.
//
//   Prefetch<T> ahead(read);   // read(T&) -> false at the end; may throw
//   ahead.start();             // begins reading the next item into a spare slot
//   ahead.take(item);          // waits; true: the item read is now in `item` (whose old
//                              // contents become the spare slot), false: no more items
//
// Slots are recycled (their vectors keep their capacity). An exception of read() comes
// out of take(). A read still running when the Prefetch is destroyed is waited for.
#pragma once
#include <functional>
#include <future>
#include <memory>
#include <utility>

namespace bga {

template <class T> class Prefetch {
 public:
  using Reader = std::function<bool(T &)>;
  explicit Prefetch(Reader read) : read_(std::move(read)), slot_(std::make_unique<T>()) {}
  Prefetch(const Prefetch &) = delete;
  Prefetch &operator=(const Prefetch &) = delete;
  ~Prefetch() { wait(); }

  // Starts reading the next item into the spare slot (no read may be running).
  void start()
  {
    T *s = slot_.get();
    pending_ = std::async(std::launch::async, [this, s] {
      return read_(*s);
    });
  }
  // Result of the read started last: true and the item in `item`, or false at the end.
  bool take(std::unique_ptr<T> &item)
  {
    bool got = pending_.get();
    if (got) std::swap(item, slot_);
    return got;
  }
  // Waits for a running read, ignoring its result (before an error is passed on).
  void wait()
  {
    if (pending_.valid()) pending_.wait();
  }

 private:
  Reader read_;
  std::unique_ptr<T> slot_;
  std::future<bool> pending_;    // (after slot_: destroyed, i.e. waited for, first)
};

}    // namespace bga
