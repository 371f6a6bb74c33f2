#pragma once
// The newest value from one thread to another without locks, waits or allocation: a triple
// buffer. The producer fills its own slot in place and publishes it as the newest; the consumer
// takes the newest published slot, in place. Unlike a ring (sim/live/spsc_ring.h), nothing queues:
// a value the consumer never took is replaced by the next, so what it takes is never older than
// the last publication before the take. For what the window shows at its rate of the loop's 1 kHz
// (the support model's satellites, sim/live/live_session.h).

#include <array>
#include <atomic>

namespace hapnav::sim {

template <class T>
class LatestSlot {
 public:
  /// Three slots, each a copy of `prototype` (so slots holding vectors keep their sizes and
  /// copies into them do not allocate).
  explicit LatestSlot(const T& prototype) : slots_{prototype, prototype, prototype} {}

  /// Producer: fill(slot) on its own slot, then publish it as the newest. Never waits or fails.
  template <class Fill>
  void Publish(Fill&& fill) noexcept {
    fill(slots_[back_]);
    back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex;
  }

  /// Consumer: consume(slot) on the newest slot published since the last take; false (consume not
  /// called) when none was.
  template <class Consume>
  bool Take(Consume&& consume) {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    consume(static_cast<const T&>(slots_[front_]));
    return true;
  }

 private:
  static constexpr unsigned kIndex = 3, kFresh = 4;
  std::array<T, 3> slots_;
  unsigned back_ = 0;                // the producer's slot
  unsigned front_ = 1;               // the consumer's slot
  std::atomic<unsigned> middle_{2};  // the slot between them, with kFresh once published
};

}  // namespace hapnav::sim
