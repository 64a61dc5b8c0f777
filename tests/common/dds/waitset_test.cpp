// WaitSet + GuardCondition: the learner's main loop shape. Wakes on data, on shutdown, or on timeout.
#include "common/dds/waitset.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/writer.hpp"
#include "common/wire/topics.hpp"
#include "tests/common/dds/dds_test_support.hpp"
#include "tests/common/wire/sample_messages.hpp"

namespace surveyor::dds {
namespace {

using namespace std::chrono_literals;
constexpr dds_attach_t kStop = 1;
constexpr dds_attach_t kChunks = 2;

bool contains(const std::vector<dds_attach_t>& v, dds_attach_t token) {
  return std::find(v.begin(), v.end(), token) != v.end();
}

class WaitSetTest : public ::testing::Test {
 protected:
  Participant participant_;
  RunScope run_{participant_, testing::private_run_name()};
  Reader<wire::TrajectoryTopic> chunks_{run_, trajectory_qos()};
  GuardCondition stop_{participant_};
  WaitSet waitset_{participant_};

  void SetUp() override {
    waitset_.attach(stop_.get(), kStop);
    waitset_.attach(chunks_.data_condition(), kChunks);
  }
};

TEST_F(WaitSetTest, TimesOutWithNothingTriggered) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(waitset_.wait(50ms).empty());
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 40ms);
}

TEST_F(WaitSetTest, GuardConditionFromAnotherThreadWakesTheWaiter) {
  std::thread stopper([&] { stop_.trigger(); });
  const auto fired = waitset_.wait(testing::kWait);
  stopper.join();
  EXPECT_TRUE(contains(fired, kStop));
  EXPECT_FALSE(contains(fired, kChunks));
  EXPECT_TRUE(stop_.triggered());
  stop_.clear();
  EXPECT_FALSE(stop_.triggered());
  EXPECT_TRUE(waitset_.wait(10ms).empty());
}

TEST_F(WaitSetTest, DataConditionFiresWhileSamplesAreAvailable) {
  Writer<wire::TrajectoryTopic> writer(run_, trajectory_qos());
  ASSERT_TRUE(writer.wait_for_readers(1, testing::kWait));
  writer.publish(wire::testing::sample_chunk("a0", 0));
  EXPECT_TRUE(contains(waitset_.wait(testing::kWait), kChunks));
  EXPECT_TRUE(contains(waitset_.wait(10ms), kChunks)) << "level-triggered until taken";
  EXPECT_EQ(chunks_.take_all().size(), 1U);
  EXPECT_TRUE(waitset_.wait(10ms).empty());
}

}  // namespace
}  // namespace surveyor::dds
