// Reliable keep-all trajectories with resource limits: a reader that does not take makes the writer block
// (then time out), and once the reader takes again every chunk arrives exactly once, in order.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/writer.hpp"
#include "common/wire/topics.hpp"
#include "tests/common/dds/dds_test_support.hpp"
#include "tests/common/dds/subprocess.hpp"
#include "tests/common/wire/sample_messages.hpp"

namespace surveyor::dds {
namespace {

using namespace std::chrono_literals;
using testing::kWait;
using testing::private_run_name;
using Chunk = wire::TrajectoryChunk;

constexpr TrajectoryLimits kSmallLimits{.max_samples = 4, .max_samples_per_actor = 4, .max_blocking_time = 200ms};

Chunk chunk(std::uint64_t seq) { return wire::testing::sample_chunk("a0", seq, 16, 8, 32); }  // ~32 KB

// Appends newly taken sequence numbers to `seqs`.
void take_seqs(Reader<wire::TrajectoryTopic>& reader, std::vector<std::uint64_t>& seqs) {
  for (const Chunk& c : reader.take_all()) seqs.push_back(c.chunk_seq);
}

std::vector<std::uint64_t> iota(std::uint64_t n) {
  std::vector<std::uint64_t> v(n);
  for (std::uint64_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

TEST(BackPressure, WriterTimesOutWhileTheReaderIsFullAndNothingIsLostOnceItTakes) {
  const Participant learner_side;
  const Participant actor_side;
  const RunScope learner_run(learner_side, private_run_name());
  const RunScope actor_run(actor_side, private_run_name());
  Reader<wire::TrajectoryTopic> reader(learner_run, trajectory_qos(kSmallLimits));
  Writer<wire::TrajectoryTopic> writer(actor_run, trajectory_qos(kSmallLimits));
  ASSERT_TRUE(writer.wait_for_readers(1, kWait));

  // Phase 1: nobody takes. The writer must block within a bounded number of chunks.
  std::uint64_t next = 0;
  std::chrono::steady_clock::duration blocked_for{};
  for (; next < 2000; ++next) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!writer.try_publish(chunk(next))) {
      blocked_for = std::chrono::steady_clock::now() - t0;
      break;
    }
  }
  ASSERT_LT(next, 2000U) << "writer never blocked: the reader's resource limits are not applied";
  EXPECT_GE(next, static_cast<std::uint64_t>(kSmallLimits.max_samples));
  EXPECT_GE(blocked_for, 150ms) << "try_publish returned false without waiting max_blocking_time";

  // Phase 2: take while publishing the rest (retrying the timed-out chunk).
  const std::uint64_t total = next + 20;
  std::vector<std::uint64_t> seqs;
  while (next < total) {
    take_seqs(reader, seqs);
    if (writer.try_publish(chunk(next))) ++next;
  }
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  while (seqs.size() < total && std::chrono::steady_clock::now() < deadline) {
    if (reader.wait_for_data(100ms)) take_seqs(reader, seqs);
  }
  EXPECT_EQ(seqs, iota(total));
}

TEST(BackPressure, AcrossProcessesTheActorBlocksAndEveryChunkArrivesOnce) {
  const std::string run = private_run_name();
  const Participant learner_side;
  const RunScope learner_run(learner_side, run);
  Reader<wire::TrajectoryTopic> reader(learner_run, trajectory_qos(kSmallLimits));
  constexpr std::uint64_t kCount = 400;  // ~13 MB: more than Cyclone's WhcHigh (8 MB) plus the reader's 4
  testing::Subprocess actor(
      {SURVEYOR_DDS_TEST_PEER, "chunks", run, "a0", std::to_string(kCount), std::to_string(kSmallLimits.max_samples)});
  // The actor reports its first timeout while this reader holds everything and takes nothing.
  const auto blocked = actor.wait_for_line("blocked", 20s);
  ASSERT_TRUE(blocked) << "the actor never blocked";
  RecordProperty("actor_first_block", *blocked);
  std::vector<std::uint64_t> seqs;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (seqs.size() < kCount && std::chrono::steady_clock::now() < deadline) {
    if (reader.wait_for_data(100ms)) take_seqs(reader, seqs);
  }
  EXPECT_EQ(seqs, iota(kCount));
  const auto done = actor.wait_for_line("done", kWait);
  ASSERT_TRUE(done);
  RecordProperty("actor_report", *done);
  EXPECT_EQ(actor.wait(), 0);
}

// A full reader whose writer is still retrying into it: a plain dds_delete of the reader waits for Cyclone's
// receive thread for ever (the learner's shutdown hang under a flood). close() drains it first, so once the
// writer has nothing more to send the delete goes through.
TEST(BackPressure, ClosingAFullReaderDrainsItAndDeletesIt) {
  const std::string run = private_run_name();
  const Participant learner_side;
  const RunScope learner_run(learner_side, run);
  Reader<wire::TrajectoryTopic> reader(learner_run, trajectory_qos(kSmallLimits));
  testing::Subprocess actor(
      {SURVEYOR_DDS_TEST_PEER, "chunks", run, "a0", "200", std::to_string(kSmallLimits.max_samples)});
  ASSERT_TRUE(actor.wait_for_line("blocked", 20s)) << "the actor never blocked";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(reader.close({.quiet = 500ms, .drain_max = 20s, .delete_timeout = 10s}));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 20s);
  ASSERT_TRUE(actor.wait_for_line("done", kWait)) << "the actor's chunks were not all taken";
}

// A writer that never stops can refill the reader between the drain and the delete: then the delete is stuck,
// and close() must say so after its timeout instead of hanging (exit 3). Whether the writer wins that race is
// Cyclone's timing, not ours (a CI run saw the delete go through: exit 0), so either answer passes; a hang
// (a close() without its timeout) fails at ctest's timeout. (In a child process: a stuck delete
// leaves that process unable to delete any other entity, so it ends with _Exit, as the learner does.)
TEST(BackPressureDeathTest, ClosingAReaderAnEndlessWriterKeepsFullTimesOut) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::string run = private_run_name();
  EXPECT_EXIT(
      {
        Participant learner_side;
        const RunScope learner_run(learner_side, run);
        Reader<wire::TrajectoryTopic> reader(learner_run, trajectory_qos(kSmallLimits));
        testing::Subprocess actor(
            {SURVEYOR_DDS_TEST_PEER, "chunks", run, "a0", "100000000", std::to_string(kSmallLimits.max_samples)});
        if (!actor.wait_for_line("blocked", 20s)) std::_Exit(2);
        const bool closed = reader.close({.quiet = 200ms, .drain_max = 300ms, .delete_timeout = 3s});
        std::fprintf(stderr, "close returned %s\n", closed ? "true" : "false");
        actor.kill(SIGKILL);
        std::_Exit(closed ? 0 : 3);
      },
      [](int status) { return WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 3); },
      "close returned (true|false)");
}

}  // namespace
}  // namespace surveyor::dds
