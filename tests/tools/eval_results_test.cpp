#include "tools/eval_results.hpp"

#include <gtest/gtest.h>

namespace surveyor::tools {
namespace {

EvalRun make_run(std::string planner, const std::vector<std::pair<int, bool>>& episodes) {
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

// A second frontier run (another lambda, say) is a row measured against the first, which is the baseline.
TEST(EvalResults, TheFirstFrontierRunIsTheBaseline) {
  const EvalRun first = make_run("frontier", {{100, true}, {200, true}});
  const EvalRun second = make_run("frontier-lambda0.1", {{50, true}, {100, true}});
  const EvalRun prior = make_run("frontier+prior", {{40, true}, {80, true}});
  EXPECT_FALSE(compare_runs({prior, second})[0].baseline);  // frontier+prior is not the cost-utility planner
  for (const auto& order : {std::vector<EvalRun>{first, second}, std::vector<EvalRun>{second, first}}) {
    const auto rows = compare_runs(order);
    ASSERT_EQ(rows.size(), 2U);
    EXPECT_TRUE(rows[0].baseline);
    EXPECT_FALSE(rows[1].baseline);
    const double expected = order[0].episodes[0].steps == 100 ? 0.5 : -1.0;  // 1 - 50/100, 1 - 100/50 (and 200)
    EXPECT_DOUBLE_EQ(rows[1].mean_reduction, expected);
  }
}

TEST(EvalResults, CompareSaysWhenNoMapIsCompletedByEveryRun) {
  const EvalRun base = make_run("frontier", {{100, true}, {200, true}});
  const EvalRun failing = make_run("ppo", {{400, false}, {400, false}});
  const auto rows = compare_runs({base, failing});
  const std::string table = format_compare_table(rows);
  EXPECT_NE(table.find("n/a (no common map)"), std::string::npos) << table;
  EXPECT_EQ(table.find("0.00% (0.00%)"), std::string::npos) << table;
}

TEST(EvalResults, CompareRefusesGroupsWithoutFrontierOrWithOtherMaps) {
  EXPECT_THROW((void)compare_runs({make_run("nearest", {{1, true}})}), std::runtime_error);
  EXPECT_THROW((void)compare_runs({make_run("frontier", {{1, true}}), make_run("nearest", {{1, true}, {2, true}})}),
               std::runtime_error);
}

// A goal-action policy's decisions per action: shares over all decisions of the run, in the summary line and
// the JSON, read back; a file whose decisions are not a list of numbers is refused naming the episode.
TEST(EvalResults, DecisionSharesAreOverAllDecisionsAndRoundTrip) {
  EvalRun run = make_run("ppo+prior", {{100, true}, {300, false}});
  EXPECT_TRUE(summarize(run).decision_shares.empty());
  EXPECT_EQ(format_summary_line(run, summarize(run)).find("decisions"), std::string::npos);
  run.episodes[0].decisions = {6, 2, 0, 0, 0, 0, 0, 0};
  run.episodes[1].decisions = {10, 0, 0, 2, 0, 0, 0, 0};
  const EvalSummary s = summarize(run);
  ASSERT_EQ(s.decision_shares.size(), 8U);
  EXPECT_DOUBLE_EQ(s.decision_shares[0], 16.0 / 20.0);
  EXPECT_DOUBLE_EQ(s.decision_shares[3], 2.0 / 20.0);
  EXPECT_NE(format_summary_line(run, s).find("decisions per action 80.0 / 10.0 / 0.0 / 10.0 / 0.0 / 0.0 / 0.0 / 0.0%"),
            std::string::npos)
      << format_summary_line(run, s);
  nlohmann::json j = to_json(run);
  EXPECT_EQ(j["summary"]["decision_shares"].size(), 8U);
  const EvalRun back = eval_run_from_json(j, "x.json");
  EXPECT_EQ(back.episodes[1].decisions, run.episodes[1].decisions);
  j["episodes"][1]["decisions"] = "many";
  try {
    (void)eval_run_from_json(j, "x.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "x.json: episodes[1]: field 'decisions' has the wrong type");
  }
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

planning::MapScore map_score(int building, int free_decided, int free_correct, int obstacle_decided,
                             int obstacle_correct) {
  return planning::MapScore{building,
                            free_decided + obstacle_decided,
                            free_correct + obstacle_correct,
                            free_decided,
                            free_correct,
                            obstacle_decided,
                            obstacle_correct};
}

TEST(EvalResults, PredictionRunsReportTheFinalMapAccuracyInSummaryJsonAndCompare) {
  EvalRun base = make_run("frontier", {{100, true}, {200, true}});
  for (auto& e : base.episodes) e.map_score = map_score(100, 80, 80, 18, 18);  // observed only: all right
  EvalRun pred = make_run("frontier+pred", {{30, true}, {50, true}});
  // Map 0: 99 decided, 90 right (free 80 of 85, obstacle 10 of 14); map 1: 100 decided, 95 right
  // (free 85 of 88, obstacle 10 of 12). Means: accuracy (90/99 + 95/100) / 2 = 92.95%, free (80/85 + 85/88) / 2.
  pred.episodes[0].map_score = map_score(100, 85, 80, 14, 10);
  pred.episodes[1].map_score = map_score(100, 88, 85, 12, 10);
  for (auto& e : pred.episodes) {
    e.prediction = true;
    e.final_observed_exposure = 0.6;
    e.predictions = 10;
    e.prediction_seconds = 0.05;
  }
  const EvalSummary s = summarize(pred);
  EXPECT_TRUE(s.prediction);
  EXPECT_TRUE(s.has_map_score);
  EXPECT_DOUBLE_EQ(s.mean_map_accuracy, (90.0 / 99 + 95.0 / 100) / 2);
  EXPECT_DOUBLE_EQ(s.mean_free_accuracy, (80.0 / 85 + 85.0 / 88) / 2);
  EXPECT_DOUBLE_EQ(s.mean_obstacle_accuracy, (10.0 / 14 + 10.0 / 12) / 2);
  EXPECT_DOUBLE_EQ(s.mean_map_decided, 0.995);
  EXPECT_DOUBLE_EQ(s.mean_final_observed_exposure, 0.6);
  EXPECT_DOUBLE_EQ(s.predictions_per_episode, 10.0);
  EXPECT_DOUBLE_EQ(s.mean_prediction_ms, 5.0);
  const std::string line = format_summary_line(pred, s);
  EXPECT_NE(line.find("final map accuracy 92.95%"), std::string::npos) << line;
  EXPECT_NE(line.find("observed only 60.00%"), std::string::npos) << line;
  EXPECT_NE(line.find("collisions 0"), std::string::npos) << line;
  // JSON: per episode and in the summary, read back the same.
  const nlohmann::json j = to_json(pred);
  EXPECT_DOUBLE_EQ(j.at("summary").at("mean_map_accuracy").get<double>(), s.mean_map_accuracy);
  EXPECT_EQ(j.at("episodes")[0].at("map").at("correct").get<int>(), 90);
  const EvalRun back = eval_run_from_json(j, "pred.json");
  EXPECT_TRUE(back.episodes[1].prediction);
  EXPECT_EQ(back.episodes[1].map_score.obstacle_correct, 10);
  EXPECT_DOUBLE_EQ(summarize(back).mean_map_accuracy, s.mean_map_accuracy);
  // The compare table's extra column; a run without map scores (an older file) shows '-'.
  const auto rows = compare_runs({base, pred, make_run("nearest", {{90, true}, {150, true}})});
  const std::string table = format_compare_table(rows);
  EXPECT_NE(table.find("map acc"), std::string::npos) << table;
  EXPECT_NE(table.find("100.00%"), std::string::npos) << table;
  EXPECT_NE(table.find("92.95%"), std::string::npos) << table;
  const CompareRow& p = rows[0].planner == "frontier+pred" ? rows[0] : rows[1];
  EXPECT_DOUBLE_EQ(p.map_accuracy, s.mean_map_accuracy);
  EXPECT_DOUBLE_EQ(p.mean_reduction, (0.7 + 0.75) / 2);
  for (const auto& r : rows) EXPECT_EQ(r.has_map_score, r.planner != "nearest") << r.planner;
}

TEST(EvalResults, InconsistentMapCountsInAFileNameTheEpisode) {
  EvalRun run = make_run("frontier+pred", {{30, true}});
  run.episodes[0].map_score = map_score(100, 85, 80, 14, 10);
  nlohmann::json j = to_json(run);
  j["episodes"][0]["map"]["correct"] = 120;
  try {
    (void)eval_run_from_json(j, "x.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.json: episodes[0].map"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace surveyor::tools
