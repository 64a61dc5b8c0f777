// Dead peers are noticed: a heartbeating actor process killed with SIGKILL drops out of the reader's alive
// count within the liveliness lease (plus slack), without any message from it. (Its matched count follows
// only when the participant lease, Cyclone's Discovery/LeaseDuration, 10 s by default, expires.)
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>

#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/wire/topics.hpp"
#include "tests/common/dds/dds_test_support.hpp"
#include "tests/common/dds/subprocess.hpp"

namespace surveyor::dds {
namespace {

using namespace std::chrono_literals;
using testing::kWait;
using testing::take_at_least;

// Returns how long after `signal` the reader saw no alive heartbeat writer.
std::chrono::milliseconds time_to_notice_death(int signal) {
  const std::string run = testing::private_run_name();
  const Participant learner_side;
  const RunScope scope(learner_side, run);
  Reader<wire::ActorStatusTopic> heartbeats(scope, status_qos());
  testing::Subprocess actor({SURVEYOR_DDS_TEST_PEER, "heartbeat", run, "a0"});
  EXPECT_TRUE(actor.wait_for_line("ready", kWait));
  const auto beats = take_at_least(heartbeats, 2, kWait);
  EXPECT_GE(beats.size(), 2U);
  EXPECT_EQ(heartbeats.alive_writers(), 1U);

  const auto t0 = std::chrono::steady_clock::now();
  actor.kill(signal);
  const bool noticed =
      heartbeats.wait_for_writers([](const auto& r) { return r.alive_writers() == 0; }, kLivelinessLease + 8s);
  const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
  EXPECT_TRUE(noticed) << "still " << heartbeats.matched_writers() << " matched after " << took.count() << " ms";
  actor.wait();
  return took;
}

TEST(Liveliness, ActorKilledWithSigkillIsNoticedWithinTheLease) {
  const auto took = time_to_notice_death(SIGKILL);
  RecordProperty("sigkill_detect_ms", static_cast<int>(took.count()));
  EXPECT_LT(took, kLivelinessLease + 2s);
}

}  // namespace
}  // namespace surveyor::dds
