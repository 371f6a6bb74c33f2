// Counts heap allocations made while a CountAllocations object is alive, for the tests that prove
// a real-time path allocates nothing (docs/design.md §10). Linking allocation_counter.cc replaces the
// global operator new/delete of the whole executable, so each *_alloc_test.cc builds into an
// executable of its own (tests/CMakeLists.txt).
#pragma once

namespace hapnav::test {

// Counting starts at construction (from zero) and stops at destruction. Not reentrant: one
// counter at a time.
class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;

  // Allocations (operator new in all its forms) seen so far.
  long count() const;
};

}  // namespace hapnav::test
