#pragma once
// Evaluation results: one record per (planner, map) episode, their summary, the JSON file format of
// `surveyor eval --json`, and the paper-style comparison of several such files.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/planning/episode.hpp"

namespace surveyor::tools {

struct EvalRun {
  std::string planner;         // stable name: frontier, nearest, ppo, frontier+pred, ppo+pred
  std::string planner_detail;  // e.g. the cost-utility form and lambda, or the checkpoint
  std::string map_set;         // the map-set file the maps came from
  double target = 0.98;
  int max_steps = 400;
  std::vector<planning::EpisodeRecord> episodes;
};

struct EvalSummary {
  int maps = 0;
  int successes = 0;
  double success_rate = 0.0;
  double mean_steps = 0.0;              // over successful episodes
  double std_steps = 0.0;               // population std over successful episodes
  double mean_final_exposure = 0.0;     // over all episodes
  double mean_decision_ms = 0.0;        // planner time per step
  double fallback_share = 0.0;          // fraction of all moves decided by the planner's fallback
  std::vector<double> decision_shares;  // per action, its share of all decisions (goal-action policies; else empty)
  long collisions = 0;                  // refused moves over all episodes
  // The final map against the truth (episode.hpp MapScore), means over all episodes; a run read from a
  // file written before these were recorded has has_map_score = false.
  bool has_map_score = false;
  double mean_map_accuracy = 0.0;       // correct / decided building cells
  double mean_free_accuracy = 0.0;      // correct / decided free cells
  double mean_obstacle_accuracy = 0.0;  // correct / decided obstacle cells
  double mean_map_decided = 0.0;        // decided / building cells of the final map
  // +pred runs: the exposure is with prediction; these say what the observation alone gave and what the
  // predictor cost.
  bool prediction = false;
  double mean_final_observed_exposure = 0.0;
  double predictions_per_episode = 0.0;
  double mean_prediction_ms = 0.0;  // per predictor run
};

[[nodiscard]] EvalSummary summarize(const EvalRun& run);

[[nodiscard]] nlohmann::json to_json(const EvalRun& run);
// Throws std::runtime_error naming `source` and the missing or mistyped field.
[[nodiscard]] EvalRun eval_run_from_json(const nlohmann::json& j, std::string_view source);
[[nodiscard]] EvalRun read_eval_run(const std::string& path);

// One row of the paper's "Relative Mapping Duration Reductions" table.
struct CompareRow {
  std::string planner;
  std::string map_set;
  double target = 0.0;
  int common_maps = 0;          // maps on which every run of the group succeeded
  double mean_reduction = 0.0;  // mean over those maps of 1 - steps / baseline_steps
  double std_reduction = 0.0;
  double success_rate = 0.0;  // over all maps of the run
  bool baseline = false;
  bool has_map_score = false;
  double map_accuracy = 0.0;  // mean final map accuracy over all maps of the run (EvalSummary)
};

// Groups runs by (map set, target). In each group the baseline is the first run (in the order given) whose
// planner is "frontier", so another frontier run (other settings) is compared against it;
// reductions are computed over the maps on which every run of the group succeeded, as in the paper.
// Throws std::runtime_error when a group has no frontier run or runs disagree on the map list.
[[nodiscard]] std::vector<CompareRow> compare_runs(const std::vector<EvalRun>& runs);
[[nodiscard]] std::string format_compare_table(const std::vector<CompareRow>& rows);
[[nodiscard]] std::string format_summary_line(const EvalRun& run, const EvalSummary& s);

}  // namespace surveyor::tools
