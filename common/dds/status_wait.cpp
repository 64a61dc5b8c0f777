#include "common/dds/status_wait.hpp"

#include "common/dds/entity.hpp"
#include "common/dds/error.hpp"
#include "common/dds/qos.hpp"

namespace surveyor::dds {

bool wait_for_status(dds_entity_t entity, std::uint32_t status_mask, const std::function<bool()>& holds,
                     std::chrono::nanoseconds timeout) {
  const dds_time_t deadline = dds_time() + to_dds(timeout);
  const dds_entity_t participant = check(dds_get_participant(entity), "get participant");
  uint32_t mask = 0;
  check(dds_get_status_mask(entity, &mask), "get status mask");
  check(dds_set_status_mask(entity, mask | status_mask), "set status mask");
  const Entity waitset(dds_create_waitset(participant), "status waitset");
  check(dds_waitset_attach(waitset.get(), entity, 0), "attach to status waitset");
  for (;;) {
    uint32_t changed = 0;  // clear the trigger first, so a change after holds() wakes the wait below
    check(dds_take_status(entity, &changed, status_mask), "take status");
    if (holds()) return true;
    const dds_return_t n = check(dds_waitset_wait_until(waitset.get(), nullptr, 0, deadline), "status wait");
    // n == 0: the deadline passed. Also stop at the deadline when the waitset keeps firing for a status
    // outside status_mask that nobody takes (seen: a client's wait for a predictor service spun past its
    // timeout with parallel tests loading the host).
    if (n == 0 || dds_time() >= deadline) return holds();
  }
}

}  // namespace surveyor::dds
