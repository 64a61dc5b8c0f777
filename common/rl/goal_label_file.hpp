#pragma once
// The goal-label file (`surveyor goal-labels --out FILE`, read by the imitation warm start's bc_labels):
// JSON lines, one labelled state each, so a run that is stopped keeps every line it wrote and resumes by
// skipping the episodes already in the file.
//
//   {"map_index":3,"map_id":"d1-s1-00003","episode":1,"start":1234,"moves":"0123...",
//    "steps":[8 ints],"success":[8 bools],"exposure":[8 floats],"target":0.98,"max_steps":400,"goal_max_moves":16}
//
// map_index / map_id: the map in the label run's map set (checked against the maps a reader trains on);
// episode: 0 from the map's start, k >= 1 the k-th seeded random start; moves: digits 0-7 from the start to
// the decision state; steps / success / exposure: rl::GoalOutcome per rank 0..7; target / max_steps /
// goal_max_moves: the task and decisions the outcomes were measured with (a reader checks they are its own).
#include <filesystem>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "common/rl/goal_headroom.hpp"

namespace surveyor::rl {

// What a label's outcomes depend on besides the state.
struct GoalLabelSettings {
  double target = 0.98;
  int max_steps = 400;
  int goal_max_moves = 16;
  bool operator==(const GoalLabelSettings&) const = default;
};
[[nodiscard]] GoalLabelSettings goal_label_settings(const GoalLabelConfig& config);
// "target 0.98, max_steps 400, goal_max_moves 16"
[[nodiscard]] std::string describe(const GoalLabelSettings& settings);

struct GoalLabelRecord {
  int map_index = 0;
  std::string map_id;
  int episode = 0;
  GoalLabel label;
  GoalLabelSettings settings;
};

// One line (no newline).
[[nodiscard]] std::string goal_label_line(const GoalLabelRecord& record);
// Every record of the file. Throws std::runtime_error naming the file, the line and the field for a missing
// file, a line that is not a record, or a value out of range. With `drop_torn_tail`, a last line without
// its newline (a writer stopped mid-line) is left out instead of being an error; *torn_tail says so.
[[nodiscard]] std::vector<GoalLabelRecord> read_goal_labels(const std::filesystem::path& path,
                                                            bool drop_torn_tail = false, bool* torn_tail = nullptr);
// Throws std::runtime_error naming `source` and the first record whose map index or map name does not fit
// `maps` (labels made on another map set); replaying the moves (rl::VecEnv::restore) checks the rest.
void check_goal_label_maps(const std::vector<GoalLabelRecord>& records, const std::vector<Map>& maps,
                           const std::string& source);
// Throws std::runtime_error naming `source` and the first record measured with other settings than `expected`.
void check_goal_label_settings(const std::vector<GoalLabelRecord>& records, const GoalLabelSettings& expected,
                               const std::string& source);

}  // namespace surveyor::rl
