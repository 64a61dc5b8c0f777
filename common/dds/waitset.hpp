#pragma once
// WaitSet and GuardCondition: block on "data arrived on any of these readers, or shutdown was requested,
// or the timeout passed" without polling or sleeping.
//
//   dds::GuardCondition stop(participant);
//   dds::WaitSet waitset(participant);
//   waitset.attach(stop.get(), kStop);
//   waitset.attach(chunks.data_condition(), kChunks);
//   for (;;) {
//     const auto fired = waitset.wait(std::chrono::milliseconds{200});  // empty on timeout
//     if (contains(fired, kStop)) break;                                  // another thread: stop.trigger()
//     ...take...
//   }
//
// Both are children of the participant (deleted with it). trigger() is thread-safe but not
// async-signal-safe: from a signal handler, set a flag or write to a pipe and trigger from a thread.
#include <dds/dds.h>

#include <chrono>
#include <vector>

#include "common/dds/entity.hpp"
#include "common/dds/participant.hpp"

namespace surveyor::dds {

class GuardCondition {
 public:
  explicit GuardCondition(const Participant& participant);
  void trigger();
  void clear();
  [[nodiscard]] bool triggered() const;
  [[nodiscard]] dds_entity_t get() const { return guard_.get(); }

 private:
  Entity guard_;
};

class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  // `condition`: a GuardCondition, a reader's data_condition(), or any entity (its status condition).
  void attach(dds_entity_t condition, dds_attach_t token);
  void detach(dds_entity_t condition);
  // Tokens of the triggered conditions; empty when `timeout` passed first.
  [[nodiscard]] std::vector<dds_attach_t> wait(std::chrono::nanoseconds timeout);
  [[nodiscard]] dds_entity_t get() const { return waitset_.get(); }

 private:
  Entity waitset_;
  std::size_t attached_ = 0;
};

}  // namespace surveyor::dds
