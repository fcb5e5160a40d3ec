#pragma once
// A waitset over readers (data available, liveliness changes) with a guard condition to wake it,
// e.g. for shutdown. Prefer this to listeners: listeners run on Cyclone's threads, where
// creating or deleting entities is not allowed.

#include <chrono>
#include <cstdint>
#include <vector>

#include "idl/dds/entity.h"
#include "idl/dds/error.h"
#include "idl/dds/participant.h"

namespace kvp::dds {

/// Thread safety: wait() from one thread; wake() from any thread.
class WaitSet {
 public:
  static Result<WaitSet> create(const Participant& participant);

  /// Wakes wait() on data available or on a liveliness or match change of `reader`; `token`
  /// comes back. A status change wakes one wait() only: wait() read-resets the change flags (the
  /// current counts stay readable through Reader::liveliness() and matched_writers()), so an
  /// unread status cannot keep the waitset triggered and spin its caller.
  Result<void> attach_reader(dds_entity_t reader, intptr_t token);

  /// Blocks until something attached triggers, wake() is called, or the timeout passes.
  /// Returns the tokens of what triggered (empty on timeout; kWakeToken after wake()).
  Result<std::vector<intptr_t>> wait(std::chrono::nanoseconds timeout);

  /// Makes a current or the next wait() return kWakeToken.
  void wake();
  /// Clears the wake flag.
  void reset_wake();

  static constexpr intptr_t kWakeToken = -1;

 private:
  WaitSet() = default;
  Entity waitset_;
  Entity guard_;
  std::vector<dds_entity_t> readers_;
};

}  // namespace kvp::dds
