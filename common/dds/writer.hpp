#pragma once
// Writer<Binding>: publishes wire messages on one topic of one run.
//
//   dds::Writer<wire::TrajectoryTopic> chunks(run_scope, dds::trajectory_qos());
//   if (!chunks.try_publish(chunk)) { /* the learner is behind: retry, or stop producing */ }
//
// publish()/try_publish() encode through the binding (no copy of the payload: the C sample borrows the
// message's buffers) and call dds_write. On a reliable keep-all topic whose readers are full, dds_write
// blocks for up to the QoS max_blocking_time: try_publish() then returns false, publish() throws.
// A Writer is used from one thread at a time.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "common/dds/entity.hpp"
#include "common/dds/error.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/status_wait.hpp"
#include "common/dds/topic.hpp"

namespace surveyor::dds {

template <class Binding>
class Writer {
 public:
  using Message = typename Binding::Message;

  Writer(const RunScope& scope, const Qos& qos)
      : topic_(scope.participant()),
        writer_(dds_create_writer(scope.publisher(), topic_.get(), qos.get(), nullptr),
                std::string("writer on ") + Binding::kName + " in run " + scope.run()) {}

  // true: written (and, for reliable topics, queued for every matched reader). false: timed out waiting
  // for room (back-pressure). Throws DdsError on any other failure.
  [[nodiscard]] bool try_publish(const Message& message) {
    dds_entity_t handle = writer_.get();
    const dds_return_t rc = Binding::encode(message, &write_sample, &handle);
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    check(rc, std::string("write ") + Binding::kName);
    return true;
  }

  void publish(const Message& message) {
    if (!try_publish(message)) {
      throw DdsError(std::string("write ") + Binding::kName + " (readers full for max_blocking_time)",
                     DDS_RETCODE_TIMEOUT);
    }
  }

  // Readers currently matched (same topic, run and compatible QoS).
  [[nodiscard]] std::uint32_t matched_readers() const {
    dds_publication_matched_status_t status{};
    check(dds_get_publication_matched_status(writer_.get(), &status), "publication matched status");
    return status.current_count;
  }

  // Blocks until at least `count` readers match, or `timeout` passes (-> false).
  [[nodiscard]] bool wait_for_readers(std::uint32_t count, std::chrono::nanoseconds timeout) const {
    return wait_for_status(
        writer_.get(), DDS_PUBLICATION_MATCHED_STATUS, [&] { return matched_readers() >= count; }, timeout);
  }

  // Blocks until every matched reader acknowledged everything written so far (-> true) or timeout.
  [[nodiscard]] bool wait_for_acks(std::chrono::nanoseconds timeout) const {
    const dds_return_t rc = dds_wait_for_acks(writer_.get(), to_dds(timeout));
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    check(rc, std::string("wait for acks on ") + Binding::kName);
    return true;
  }

  [[nodiscard]] dds_entity_t get() const { return writer_.get(); }

 private:
  static dds_return_t write_sample(const void* sample, void* context) {
    return dds_write(*static_cast<const dds_entity_t*>(context), sample);
  }

  Topic<Binding> topic_;  // declared first: deleted after the writer that uses it
  Entity writer_;
};

}  // namespace surveyor::dds
