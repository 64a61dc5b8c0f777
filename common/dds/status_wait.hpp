#pragma once
// Waiting, without polling, until a condition on an entity's communication status holds, e.g. "this
// writer has matched 2 readers". Used by Writer::wait_for_readers and Reader::wait_for_writers.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <functional>

namespace surveyor::dds {

// Enables `status_mask` on `entity`, then re-evaluates `holds` each time that status changes, until it
// returns true (-> true) or `timeout` passes (-> false). `holds` may read any status of `entity`.
bool wait_for_status(dds_entity_t entity, std::uint32_t status_mask, const std::function<bool()>& holds,
                     std::chrono::nanoseconds timeout);

}  // namespace surveyor::dds
