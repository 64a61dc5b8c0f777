// Every config in deploy/configs loads and validates, and the predictor it names is shipped: a config that
// drifted from the code (a renamed field, a value out of range) fails here, not an hour into a run.
#include <gtest/gtest.h>
#include <filesystem>
#include <string>
#include "learner/ppo_config.hpp"
#include "learner/predictor_trainer.hpp"

namespace surveyor::learner {
namespace {

TEST(ShippedConfigs, EveryConfigLoadsValidatesAndNamesAShippedPredictor) {
  const std::filesystem::path root = SURVEYOR_TEST_SOURCE_DIR;
  int ppo_configs = 0;
  int predictor_configs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(root / "deploy/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    if (entry.path().filename().string().starts_with("predictor_")) {
      PredictorTrainConfig config;
      ASSERT_NO_THROW(predictor_train_config_table(config).load_file(entry.path()));
      EXPECT_NO_THROW(validate(config));
      ++predictor_configs;
      continue;
    }
    PpoConfig config;
    ASSERT_NO_THROW(ppo_config_table(config).load_file(entry.path()));
    EXPECT_NO_THROW(validate(config));
    EXPECT_NO_THROW((void)goal_lambdas(config));
    if (!config.predictor.empty()) {
      EXPECT_TRUE(std::filesystem::is_regular_file(root / config.predictor)) << config.predictor;
    }
    ++ppo_configs;
  }
  EXPECT_GE(ppo_configs, 12);
  EXPECT_GE(predictor_configs, 2);
}

}  // namespace
}  // namespace surveyor::learner
