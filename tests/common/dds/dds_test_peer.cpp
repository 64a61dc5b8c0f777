// The other process in test_dds's two-process tests. Prints one line per event on stdout (the test waits
// for them); never sleeps as a means of synchronisation except to pace heartbeats.
//
//   surveyor_dds_test_peer heartbeat <run> <actor_id>
//       publishes an ActorStatus every 100 ms until killed; prints "ready" once a reader matched.
//   surveyor_dds_test_peer chunks <run> <actor_id> <count> <max_samples>
//       publishes chunks 0..count-1 with trajectory_qos({max_samples, max_samples, 200 ms}), retrying each
//       on back-pressure; prints "blocked <seq>" at the first timeout and "done <count> <timeouts>" at the end.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>

#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/writer.hpp"
#include "common/wire/topics.hpp"
#include "tests/common/wire/sample_messages.hpp"

namespace {

using namespace surveyor;
using namespace std::chrono_literals;

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

int heartbeat(const std::string& run, const std::string& actor) {
  const dds::Participant participant;
  const dds::RunScope scope(participant, run);
  dds::Writer<wire::ActorStatusTopic> writer(scope, dds::status_qos());
  if (!writer.wait_for_readers(1, 10s)) return 2;
  say("ready");
  wire::ActorStatus status = wire::testing::sample_actor_status(actor);
  status.pid = static_cast<std::int32_t>(::getpid());
  for (;;) {
    ++status.env_steps;
    writer.publish(status);
    std::this_thread::sleep_for(100ms);  // heartbeat period
  }
}

int chunks(const std::string& run, const std::string& actor, std::uint64_t count, std::int32_t max_samples) {
  const dds::Participant participant;
  const dds::RunScope scope(participant, run);
  dds::Writer<wire::TrajectoryTopic> writer(
      scope, dds::trajectory_qos(
                 {.max_samples = max_samples, .max_samples_per_actor = max_samples, .max_blocking_time = 200ms}));
  if (!writer.wait_for_readers(1, 10s)) return 2;
  std::uint64_t timeouts = 0;
  for (std::uint64_t seq = 0; seq < count; ++seq) {
    const wire::TrajectoryChunk chunk = wire::testing::sample_chunk(actor, seq, 16, 8, 32);
    while (!writer.try_publish(chunk)) {
      if (timeouts++ == 0) say("blocked " + std::to_string(seq));
    }
  }
  if (!writer.wait_for_acks(10s)) return 3;
  say("done " + std::to_string(count) + " " + std::to_string(timeouts));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "heartbeat" && argc == 4) return heartbeat(argv[2], argv[3]);
    if (mode == "chunks" && argc == 6) {
      return chunks(argv[2], argv[3], std::stoull(argv[4]), static_cast<std::int32_t>(std::stol(argv[5])));
    }
    std::fprintf(stderr, "usage: %s heartbeat RUN ACTOR | chunks RUN ACTOR COUNT MAX_SAMPLES\n", argv[0]);
    return 64;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surveyor_dds_test_peer: %s\n", e.what());
    return 1;
  }
}
