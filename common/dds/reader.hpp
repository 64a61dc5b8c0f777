#pragma once
// Reader<Binding>: takes wire messages from one topic of one run.
//
//   dds::Reader<wire::TrajectoryTopic> chunks(run_scope, dds::trajectory_qos());
//   if (chunks.wait_for_data(200ms)) for (auto& chunk : chunks.take_all()) { ...validate, use... }
//
// Takes are destructive and decode through the binding (one copy out of DDS memory). Samples that carry
// no data (an instance whose writer vanished or was disposed) are consumed and skipped. TakeMode::kLoan
// borrows Cyclone's sample memory and returns the loan after decoding; kPreallocated takes into samples
// the reader owns, whose buffers Cyclone reuses. A Reader is used from one thread at a time.
#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/entity.hpp"
#include "common/dds/error.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/samples.hpp"
#include "common/dds/status_wait.hpp"
#include "common/dds/topic.hpp"

namespace surveyor::dds {

enum class TakeMode { kLoan, kPreallocated };

template <class Message>
struct Received {
  Message message;
  dds_time_t source_timestamp = 0;               // writer's clock at dds_write, ns since the epoch
  dds_instance_handle_t publication_handle = 0;  // which writer sent it
};

inline constexpr std::size_t kTakeAll = std::numeric_limits<std::size_t>::max();

template <class Binding>
class Reader {
 public:
  using Message = typename Binding::Message;

  Reader(const RunScope& scope, const Qos& qos, TakeMode mode = TakeMode::kLoan)
      : topic_(scope.participant()),
        reader_(dds_create_reader(scope.subscriber(), topic_.get(), qos.get(), nullptr),
                std::string("reader on ") + Binding::kName + " in run " + scope.run()),
        data_condition_(dds_create_readcondition(reader_.get(), DDS_ANY_STATE),
                        std::string("read condition on ") + Binding::kName),
        waitset_(dds_create_waitset(scope.participant()), std::string("waitset on ") + Binding::kName) {
    check(dds_waitset_attach(waitset_.get(), data_condition_.get(), 0), "attach read condition");
    if (mode == TakeMode::kPreallocated) samples_ = SampleBuffer(Binding::descriptor(), kBatch);
  }

  // Everything available now (up to `max` messages), oldest first per writer.
  [[nodiscard]] std::vector<Message> take_all(std::size_t max = kTakeAll) {
    std::vector<Message> out;
    take_batches(max,
                 [&](const void* sample, const dds_sample_info_t&) { Binding::decode(sample, out.emplace_back()); });
    return out;
  }

  // Like take_all, with each sample's source timestamp and writer.
  [[nodiscard]] std::vector<Received<Message>> take_received(std::size_t max = kTakeAll) {
    std::vector<Received<Message>> out;
    take_batches(max, [&](const void* sample, const dds_sample_info_t& info) {
      Received<Message>& r = out.emplace_back();
      Binding::decode(sample, r.message);
      r.source_timestamp = info.source_timestamp;
      r.publication_handle = info.publication_handle;
    });
    return out;
  }

  // Decodes into pool[0..n), reusing those messages' buffers (no allocation once warm); grows the pool
  // when it is too small, never shrinks it. Returns n.
  std::size_t take_into(std::vector<Message>& pool, std::size_t max = kTakeAll) {
    std::size_t n = 0;
    take_batches(max, [&](const void* sample, const dds_sample_info_t&) {
      if (n == pool.size()) pool.emplace_back();
      Binding::decode(sample, pool[n++]);
    });
    return n;
  }

  // Blocks until a sample is available (-> true) or `timeout` passes (-> false).
  [[nodiscard]] bool wait_for_data(std::chrono::nanoseconds timeout) const {
    return check(dds_waitset_wait(waitset_.get(), nullptr, 0, to_dds(timeout)), "wait for data") > 0;
  }

  // Writers currently matched: drops when a writer is deleted or its process's lease expires.
  [[nodiscard]] std::uint32_t matched_writers() const {
    dds_subscription_matched_status_t status{};
    check(dds_get_subscription_matched_status(reader_.get(), &status), "subscription matched status");
    return status.current_count;
  }

  // Matched writers whose liveliness is currently asserted (see kLivelinessLease).
  [[nodiscard]] std::uint32_t alive_writers() const {
    dds_liveliness_changed_status_t status{};
    check(dds_get_liveliness_changed_status(reader_.get(), &status), "liveliness changed status");
    return status.alive_count;
  }

  // Blocks until `holds(*this)` is true, re-checking whenever the matched or liveliness status changes.
  template <class Predicate>
  [[nodiscard]] bool wait_for_writers(Predicate holds, std::chrono::nanoseconds timeout) const {
    return wait_for_status(
        reader_.get(), DDS_SUBSCRIPTION_MATCHED_STATUS | DDS_LIVELINESS_CHANGED_STATUS, [&] { return holds(*this); },
        timeout);
  }

  // How close() empties the reader before it deletes it.
  struct ClosePolicy {
    std::chrono::milliseconds quiet{200};            // drained once nothing arrived for this long...
    std::chrono::milliseconds drain_max{3000};       // ...or after this long in all
    std::chrono::milliseconds delete_timeout{5000};  // how long the delete may take
  };

  // Deletes the reader (with its condition and waitset) after taking and discarding what is queued or still
  // arriving. For a reader whose history can be full (keep-all with resource limits): while it is full,
  // Cyclone 0.10's receive thread retries the delivery of the next sample and dds_delete of this reader
  // waits for that thread for ever (seen with gdb: a flooded learner under SIGTERM, main thread in
  // dds_delete). Draining first lets pending deliveries finish, so with writers that stop (actors send a
  // bounded share per weights version) the delete goes through. A writer that never stops can refill it
  // between the drain and the delete: then the delete, run on a second thread, is still stuck after
  // `delete_timeout`, the thread is left behind (detached), this returns false, and the caller should end
  // the process once its state is saved (deleting any other entity would wait for the same thread).
  // Afterwards the Reader owns nothing: only destruction is valid.
  [[nodiscard]] bool close(const ClosePolicy& policy) noexcept {
    if (!reader_) return true;
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    auto last_sample = start;
    try {
      while (Clock::now() - start < policy.drain_max) {
        std::size_t got = 0;
        take_batches(kTakeAll, [&](const void*, const dds_sample_info_t&) { ++got; });
        const auto now = Clock::now();
        if (got > 0) last_sample = now;
        else if (now - last_sample >= policy.quiet) break;
        else (void)wait_for_data(policy.quiet - (now - last_sample));
      }
    } catch (const std::exception&) {
      // A failed take: delete anyway.
    }
    struct Done {
      std::mutex mutex;
      std::condition_variable cv;
      bool done = false;
    };
    auto done = std::make_shared<Done>();
    const std::array<dds_entity_t, 3> handles{waitset_.release(), data_condition_.release(), reader_.release()};
    try {
      std::thread deleter([handles, done] {
        for (const dds_entity_t h : handles) (void)dds_delete(h);
        const std::lock_guard lock(done->mutex);
        done->done = true;
        done->cv.notify_all();
      });
      std::unique_lock lock(done->mutex);
      if (done->cv.wait_for(lock, policy.delete_timeout, [&] { return done->done; })) {
        lock.unlock();
        deleter.join();
        return true;
      }
      lock.unlock();
      deleter.detach();
      return false;
    } catch (const std::exception&) {  // no thread: delete here (this may wait)
      for (const dds_entity_t h : handles) (void)dds_delete(h);
      return true;
    }
  }

  // For a caller's own WaitSet: triggered while samples are available.
  [[nodiscard]] dds_entity_t data_condition() const { return data_condition_.get(); }
  [[nodiscard]] dds_entity_t get() const { return reader_.get(); }

 private:
  static constexpr std::uint32_t kBatch = 32;

  // Calls sink(sample, info) for each valid sample, up to `max`, in batches of kBatch.
  template <class Sink>
  void take_batches(std::size_t max, Sink&& sink) {
    std::size_t taken = 0;
    while (taken < max) {
      const auto want = static_cast<std::uint32_t>(std::min<std::size_t>(kBatch, max - taken));
      std::array<void*, kBatch> ptrs{};  // null: Cyclone lends its own sample memory
      if (samples_.size() == kBatch) std::copy_n(samples_.data(), kBatch, ptrs.begin());
      std::array<dds_sample_info_t, kBatch> infos{};
      const dds_return_t n = check(dds_take(reader_.get(), ptrs.data(), infos.data(), kBatch, want),
                                   std::string("take ") + Binding::kName);
      LoanGuard loan{reader_.get(), ptrs.data(), samples_.size() == kBatch ? 0 : n};
      for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {  // n >= 0: check() threw otherwise
        if (!infos[i].valid_data) continue;
        sink(ptrs[i], infos[i]);
        ++taken;
      }
      if (static_cast<std::uint32_t>(n) < want) break;
    }
  }

  struct LoanGuard {
    dds_entity_t reader;
    void** samples;
    std::int32_t count;
    ~LoanGuard() { return_loan_noexcept(reader, samples, count); }
  };

  Topic<Binding> topic_;  // members are deleted in reverse: waitset, condition, reader, topic
  Entity reader_;
  Entity data_condition_;
  Entity waitset_;
  SampleBuffer samples_;  // kBatch samples in kPreallocated mode, empty in kLoan mode
};

}  // namespace surveyor::dds
