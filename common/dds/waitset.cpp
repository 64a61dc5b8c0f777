#include "common/dds/waitset.hpp"

#include <algorithm>

#include "common/dds/error.hpp"
#include "common/dds/qos.hpp"

namespace surveyor::dds {

GuardCondition::GuardCondition(const Participant& participant)
    : guard_(dds_create_guardcondition(participant.get()), "guard condition") {}

void GuardCondition::trigger() { check(dds_set_guardcondition(guard_.get(), true), "set guard condition"); }
void GuardCondition::clear() { check(dds_set_guardcondition(guard_.get(), false), "clear guard condition"); }

bool GuardCondition::triggered() const {
  bool value = false;
  check(dds_read_guardcondition(guard_.get(), &value), "read guard condition");
  return value;
}

WaitSet::WaitSet(const Participant& participant) : waitset_(dds_create_waitset(participant.get()), "waitset") {}

void WaitSet::attach(dds_entity_t condition, dds_attach_t token) {
  check(dds_waitset_attach(waitset_.get(), condition, token), "waitset attach");
  ++attached_;
}

void WaitSet::detach(dds_entity_t condition) {
  check(dds_waitset_detach(waitset_.get(), condition), "waitset detach");
  if (attached_ > 0) --attached_;
}

std::vector<dds_attach_t> WaitSet::wait(std::chrono::nanoseconds timeout) {
  const std::size_t capacity = std::max<std::size_t>(attached_, 1);
  std::vector<dds_attach_t> fired(capacity);
  const dds_return_t n =
      check(dds_waitset_wait(waitset_.get(), fired.data(), fired.size(), to_dds(timeout)), "waitset wait");
  fired.resize(std::min<std::size_t>(static_cast<std::size_t>(n), capacity));
  return fired;
}

}  // namespace surveyor::dds
