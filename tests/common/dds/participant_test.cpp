// The participant factory's network rule: no CYCLONEDDS_URI and no explicit config -> refuse to start.
#include "common/dds/participant.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/dds/qos.hpp"
#include "common/dds/run_scope.hpp"

namespace surveyor::dds {
namespace {

// Unsets CYCLONEDDS_URI for one scope and restores it after.
class WithoutCycloneUri {
 public:
  WithoutCycloneUri() {
    if (const char* v = std::getenv("CYCLONEDDS_URI")) saved_ = v;
    ::unsetenv("CYCLONEDDS_URI");
  }
  ~WithoutCycloneUri() {
    if (saved_) ::setenv("CYCLONEDDS_URI", saved_->c_str(), 1);
  }
  WithoutCycloneUri(const WithoutCycloneUri&) = delete;
  WithoutCycloneUri& operator=(const WithoutCycloneUri&) = delete;
  [[nodiscard]] const std::optional<std::string>& saved() const { return saved_; }

 private:
  std::optional<std::string> saved_;
};

TEST(Participant, RefusesToStartWithoutCycloneUri) {
  const WithoutCycloneUri unset;
  try {
    Participant participant;
    FAIL() << "a participant started with Cyclone's default (multicast) configuration";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CYCLONEDDS_URI is not set"), std::string::npos) << e.what();
  }
  ::setenv("CYCLONEDDS_URI", "", 1);  // empty is as bad as unset
  EXPECT_THROW(Participant{}, std::runtime_error);
}

TEST(Participant, StartsWithAnExplicitConfigEvenWithoutCycloneUri) {
  const WithoutCycloneUri unset;
  ASSERT_TRUE(unset.saved().has_value()) << "ctest sets CYCLONEDDS_URI to the loopback config";
  ParticipantOptions options;
  options.domain = 42;  // its own domain: dds_create_domain may create a domain only once per process
  options.config = *unset.saved();
  const Participant participant(options);
  EXPECT_GT(participant.get(), 0);
  EXPECT_EQ(participant.domain(), 42U);
}

TEST(Participant, RejectsAnEmptyExplicitConfig) {
  ParticipantOptions options;
  options.domain = 43;
  options.config = "";
  EXPECT_THROW(Participant{options}, std::invalid_argument);
}

TEST(RunScope, RejectsRunNamesThatWouldBeWildcardsOrEmpty) {
  EXPECT_THROW(check_run_name(""), std::invalid_argument);
  EXPECT_THROW(check_run_name("*"), std::invalid_argument);
  EXPECT_THROW(check_run_name("run?"), std::invalid_argument);
  EXPECT_THROW(check_run_name("a b"), std::invalid_argument);
  EXPECT_THROW(check_run_name(std::string(129, 'a')), std::invalid_argument);
  EXPECT_NO_THROW(check_run_name("ppo-d1_2026.01"));
  EXPECT_EQ(run_partition("ppo"), "surveyor.ppo");
}

TEST(Qos, PresetsRejectInconsistentLimits) {
  EXPECT_THROW(trajectory_qos({.max_samples = 4, .max_samples_per_actor = 8}), std::invalid_argument);
  EXPECT_THROW(trajectory_qos({.max_samples = 0, .max_samples_per_actor = 0}), std::invalid_argument);
  EXPECT_THROW(request_reply_qos(0), std::invalid_argument);
  EXPECT_THROW(partition_qos("surveyor.*"), std::invalid_argument);
}

}  // namespace
}  // namespace surveyor::dds
