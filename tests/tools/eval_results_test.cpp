#include "tools/eval_results.hpp"

#include <gtest/gtest.h>

namespace surveyor::tools {
namespace {

EvalRun make_run(std::string planner, std::vector<std::pair<int, bool>> episodes) {
  EvalRun run;
  run.planner = std::move(planner);
  run.map_set = "set.mapset";
  run.target = 0.98;
  int k = 0;
  for (const auto& [steps, success] : episodes) {
    planning::EpisodeRecord e;
    // Not "m" + std::to_string(...): gcc 12 -O3 reports a false -Wrestrict in the inlined string insert
    // (GCC bug 105329), an error under CI's -Werror.
    e.map_id = "m";
    e.map_id += std::to_string(k++);
    e.steps = steps;
    e.success = success;
    e.final_exposure = success ? 0.99 : 0.9;
    run.episodes.push_back(e);
  }
  return run;
}

TEST(EvalResults, SummaryAveragesStepsOverSuccessfulEpisodes) {
  const EvalSummary s = summarize(make_run("frontier", {{100, true}, {200, true}, {400, false}}));
  EXPECT_EQ(s.maps, 3);
  EXPECT_EQ(s.successes, 2);
  EXPECT_DOUBLE_EQ(s.mean_steps, 150.0);
  EXPECT_DOUBLE_EQ(s.std_steps, 50.0);
  EXPECT_NEAR(s.mean_final_exposure, (0.99 * 2 + 0.9) / 3, 1e-12);
  EXPECT_EQ(s.fallback_share, 0.0);
  EXPECT_EQ(format_summary_line(make_run("frontier", {{100, true}}), s).find("fallback"), std::string::npos);
}

TEST(EvalResults, FallbackShareIsOverAllMovesAndRoundTrips) {
  EvalRun run = make_run("ppo", {{100, true}, {300, false}});
  run.episodes[0].fallback_moves = 20;
  run.episodes[1].fallback_moves = 180;
  const EvalSummary s = summarize(run);
  EXPECT_DOUBLE_EQ(s.fallback_share, 200.0 / 400.0);
  EXPECT_NE(format_summary_line(run, s).find("fallback 50.0% of moves"), std::string::npos)
      << format_summary_line(run, s);
  const EvalRun back = eval_run_from_json(to_json(run), "x.json");
  EXPECT_EQ(back.episodes[1].fallback_moves, 180);
}

TEST(EvalResults, CompareUsesMapsWhereEveryPlannerSucceeded) {
  const EvalRun base = make_run("frontier", {{100, true}, {200, true}, {300, true}, {50, false}});
  const EvalRun other = make_run("nearest", {{50, true}, {150, true}, {400, false}, {40, true}});
  const auto rows = compare_runs({base, other});
  ASSERT_EQ(rows.size(), 2U);
  const CompareRow& r = rows[0].planner == "nearest" ? rows[0] : rows[1];
  // Common successes: m0 (1 - 50/100 = 0.5) and m1 (1 - 150/200 = 0.25): mean 0.375, std 0.125.
  EXPECT_EQ(r.common_maps, 2);
  EXPECT_DOUBLE_EQ(r.mean_reduction, 0.375);
  EXPECT_DOUBLE_EQ(r.std_reduction, 0.125);
  EXPECT_DOUBLE_EQ(r.success_rate, 0.75);
  EXPECT_NE(format_compare_table(rows).find("37.50% (12.50%)"), std::string::npos);
}

TEST(EvalResults, CompareRefusesGroupsWithoutFrontierOrWithOtherMaps) {
  EXPECT_THROW((void)compare_runs({make_run("nearest", {{1, true}})}), std::runtime_error);
  EXPECT_THROW((void)compare_runs({make_run("frontier", {{1, true}}), make_run("nearest", {{1, true}, {2, true}})}),
               std::runtime_error);
}

TEST(EvalResults, JsonRoundTripAndErrorsNameTheField) {
  const EvalRun run = make_run("frontier", {{100, true}});
  const EvalRun back = eval_run_from_json(to_json(run), "x.json");
  EXPECT_EQ(back.planner, "frontier");
  ASSERT_EQ(back.episodes.size(), 1U);
  EXPECT_EQ(back.episodes[0].steps, 100);
  nlohmann::json j = to_json(run);
  j["episodes"][0].erase("steps");
  try {
    (void)eval_run_from_json(j, "x.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "x.json: episodes[0]: missing field 'steps'");
  }
}

}  // namespace
}  // namespace surveyor::tools
