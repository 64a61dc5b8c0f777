// Cloning the rollout-improved planner: goal labels (rl::goal_labels) are every rank's outcome at the
// planner's own decision states, the label file round-trips and names what is wrong with a bad one, and
// the imitation warm start fits a policy to the labels (PpoConfig::bc_labels).
#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/planning/frontier_planner.hpp"
#include "common/rl/goal_headroom.hpp"
#include "common/rl/goal_label_file.hpp"
#include "common/util/atomic_file.hpp"
#include "learner/checkpoint.hpp"
#include "learner/imitation.hpp"
#include "learner/policy_start.hpp"
#include "tests/learner/ppo_test_support.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::rl {
namespace {

using surveyor::testing::error_of;

// Three rooms off a corridor: the planner has real choices of where to go first.
Map three_rooms(const std::string& name = "three-rooms") {
  return surveyor::testing::map_from_ascii(
      {"                        ", " ...#.....#.........#.. ", " ...#.....#.........#.. ", " ...................... ",
       " ...#.....#.........#.. ", " ####.#####.....#####.. ", " .........#.....#...... ", " S........#.....#...... ",
       "                        "},
      name);
}

GoalLabelConfig label_config(int stride) {
  GoalLabelConfig c;
  c.env.target_exposure = 0.95;
  c.env.max_steps = 300;
  c.decision_stride = stride;
  c.goals = goal_action_config(8);
  return c;
}

TEST(GoalLabels, RankZeroIsThePlannerCarryingOnFromEachDecisionState) {
  const Map map = three_rooms();
  const GoalLabelConfig config = label_config(1);
  const std::vector<GoalLabel> labels = goal_labels(map, map.start, config, 0);
  ASSERT_GE(labels.size(), 3U);
  EXPECT_TRUE(labels.front().moves.empty());  // decision 0 is the episode's first state
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const GoalLabel& l = labels[i];
    if (i > 0) {  // the states are one episode's, in order
      ASSERT_GT(l.moves.size(), labels[i - 1].moves.size());
      EXPECT_TRUE(std::equal(labels[i - 1].moves.begin(), labels[i - 1].moves.end(), l.moves.begin()));
    }
    sim::MappingEnv env(config.env);
    env.reset(map, map.start);
    for (const std::uint8_t m : l.moves) (void)env.step(m);
    planning::FrontierPlanner planner(planning::FrontierConfig{});
    while (!env.done()) {
      const std::optional<int> a = planner.act({env.knowledge(), env.agent(), env.rays()});
      if (!a) break;
      (void)env.step(*a);
    }
    EXPECT_EQ(l.outcomes[0].steps, env.steps()) << "label " << i;
    EXPECT_EQ(l.outcomes[0].success, env.exposure() >= 0.95) << "label " << i;
    EXPECT_FLOAT_EQ(l.outcomes[0].final_exposure, static_cast<float>(env.exposure())) << "label " << i;
    for (const GoalOutcome& o : l.outcomes) EXPECT_GE(o.steps, static_cast<int>(l.moves.size()));
  }
  // Every other decision, from phase 1: the odd-numbered states of the same episode.
  const std::vector<GoalLabel> odd = goal_labels(map, map.start, label_config(2), 1);
  ASSERT_EQ(odd.size(), labels.size() / 2);
  for (std::size_t i = 0; i < odd.size(); ++i) {
    EXPECT_EQ(odd[i].moves, labels[2 * i + 1].moves);
    for (std::size_t k = 0; k < kGoalActions; ++k)
      EXPECT_EQ(odd[i].outcomes[k].steps, labels[2 * i + 1].outcomes[k].steps);
  }
}

TEST(GoalLabels, BadSettingsAreRefusedWithTheirNames) {
  const Map map = three_rooms();
  EXPECT_EQ(error_of<std::invalid_argument>([&] { (void)goal_labels(map, map.start, label_config(0), 0); }),
            "goal labels: decision_stride 0 must be >= 1");
  GoalLabelConfig no_moves = label_config(2);
  no_moves.goals.max_moves = 0;
  EXPECT_EQ(error_of<std::invalid_argument>([&] { (void)goal_labels(map, map.start, no_moves, 0); }),
            "goal labels: goal max_moves 0 must be >= 1");
  EXPECT_EQ(error_of<std::invalid_argument>([&] { (void)goal_labels(map, map.start, label_config(2), 2); }),
            "goal labels: phase 2 is outside 0..1");
}

GoalLabelRecord sample_record() {
  GoalLabelRecord r;
  r.map_index = 1;
  r.map_id = "m1";
  r.episode = 2;
  r.label.start_cell = 26;
  r.label.moves = {0, 7, 3};
  r.settings = GoalLabelSettings{0.85, 250, 12};
  for (int k = 0; k < kGoalActions; ++k)
    r.label.outcomes[static_cast<std::size_t>(k)] =
        GoalOutcome{10 + k, k % 2 == 0, 0.5F + 0.0625F * static_cast<float>(k)};
  return r;
}

TEST(GoalLabelFile, RoundTripsAndNamesTheFileLineAndFieldOfABadRecord) {
  surveyor::testing::TempDir dir;
  const std::string path = dir.file("labels.jsonl").string();
  const GoalLabelRecord r = sample_record();
  write_file_atomically(path, goal_label_line(r) + "\n\n" + goal_label_line(r) + "\n");
  const std::vector<GoalLabelRecord> back = read_goal_labels(path);
  ASSERT_EQ(back.size(), 2U);  // the empty line is skipped
  EXPECT_EQ(back[1].map_index, 1);
  EXPECT_EQ(back[1].map_id, "m1");
  EXPECT_EQ(back[1].episode, 2);
  EXPECT_EQ(back[1].label.start_cell, 26);
  EXPECT_EQ(back[1].label.moves, r.label.moves);
  EXPECT_EQ(back[1].settings, r.settings);
  for (std::size_t k = 0; k < kGoalActions; ++k) {
    EXPECT_EQ(back[1].label.outcomes[k].steps, r.label.outcomes[k].steps);
    EXPECT_EQ(back[1].label.outcomes[k].success, r.label.outcomes[k].success);
    EXPECT_FLOAT_EQ(back[1].label.outcomes[k].final_exposure, r.label.outcomes[k].final_exposure);
  }

  const std::string missing = dir.file("missing.jsonl").string();
  EXPECT_EQ(error_of([&] { (void)read_goal_labels(missing); }), missing + ": cannot open the goal-label file");
  auto bad = [&](const std::string& second_line) {
    write_file_atomically(path, goal_label_line(r) + "\n" + second_line + "\n");
    return error_of([&] { (void)read_goal_labels(path); });
  };
  EXPECT_NE(bad("{not json").find(path + ":2: not a goal label"), std::string::npos);
  std::string line = goal_label_line(r);
  EXPECT_EQ(bad(line.replace(line.find("\"073\""), 5, "\"079\"")),
            path + ":2: not a goal label: moves holds '9', not a move 0-7");
  line = goal_label_line(r);
  EXPECT_EQ(bad(line.replace(line.find("[10,"), 4, "[")),
            path + ":2: not a goal label: steps, success and exposure must hold 8 values each");
  line = goal_label_line(r);
  EXPECT_EQ(bad(line.replace(line.find("[10,"), 4, "[1,")),
            path + ":2: not a goal label: steps[0] 1 is fewer than the 3 moves");
  line = goal_label_line(r);
  EXPECT_EQ(bad(line.replace(line.find("\"start\":26"), 10, "\"start\":-4")),
            path + ":2: not a goal label: start -4 is < 0");
  line = goal_label_line(r);
  EXPECT_EQ(bad(line.replace(line.find("0.5,"), 4, "1.5,")),
            path + ":2: not a goal label: exposure[0] 1.5 is outside [0, 1]");

  // A writer stopped mid-line: an error, unless the reader was asked to drop the torn tail.
  write_file_atomically(path, goal_label_line(r) + "\n" + goal_label_line(r).substr(0, 40));
  EXPECT_NE(error_of([&] { (void)read_goal_labels(path); }).find(path + ":2: not a goal label"), std::string::npos);
  bool torn = false;
  EXPECT_EQ(read_goal_labels(path, true, &torn).size(), 1U);
  EXPECT_TRUE(torn);
}

TEST(GoalLabelFile, LabelsOfAnotherMapSetAreRefused) {
  const std::vector<Map> maps{three_rooms("m0"), three_rooms("m1")};
  GoalLabelRecord r = sample_record();
  check_goal_label_maps({r}, maps, "labels.jsonl");  // fits
  r.map_index = 2;
  EXPECT_EQ(error_of([&] { check_goal_label_maps({r}, maps, "labels.jsonl"); }),
            "labels.jsonl: label 1 is on map 2, but the map set has 2 maps");
  r.map_index = 0;
  EXPECT_EQ(error_of([&] { check_goal_label_maps({r}, maps, "labels.jsonl"); }),
            "labels.jsonl: label 1 is on map 'm1', but map 0 of the map set is 'm0'");
  check_goal_label_settings({r}, GoalLabelSettings{0.85, 250, 12}, "labels.jsonl");  // fits
  EXPECT_EQ(error_of([&] {
              check_goal_label_settings({r, r}, GoalLabelSettings{0.85, 250, 16}, "labels.jsonl");
            }),
            "labels.jsonl: label 1 was measured with target 0.85, max_steps 250, goal_max_moves 12, not target 0.85, "
            "max_steps 250, goal_max_moves 16");
}

}  // namespace
}  // namespace surveyor::rl

namespace surveyor::learner {
namespace {

using surveyor::testing::error_of;

PpoConfig label_ppo_config(const std::string& labels) {
  PpoConfig c = surveyor::testing::small_ppo_config(2, 16, 3);
  c.num_minibatches = 1;
  c.goal_max_moves = 8;
  c.frontier_prior = 2.0F;
  c.target_exposure = 0.95;
  c.max_steps = 300;
  c.bc_labels = labels;
  c.bc_epochs = 30;
  c.bc_learning_rate = 3e-3;
  return c;
}

// Labels of the real episode on maps 0 and 9 of ten copies of one map, with costs rewritten so that
// rank 3 is the cheapest everywhere: the clone must come to prefer it, on the held-out map 9 too.
TEST(GoalLabelImitation, TheCloneComesToPreferTheCheapestRankAndReportsItsHeldOutGain) {
  surveyor::testing::TempDir dir;
  std::vector<Map> maps;
  maps.reserve(10);
  for (int i = 0; i < 10; ++i) maps.push_back(rl::three_rooms("m" + std::to_string(i)));
  const std::string path = dir.file("labels.jsonl").string();
  std::string text;
  for (const int m : {0, 9}) {
    for (rl::GoalLabel l : rl::goal_labels(maps[static_cast<std::size_t>(m)], maps[0].start, rl::label_config(1), 0)) {
      for (std::size_t k = 0; k < rl::kGoalActions; ++k) {
        const int base = static_cast<int>(l.moves.size()) + 100;
        l.outcomes[k] = rl::GoalOutcome{k == 3 ? base : base + 20, true, 0.96F};
      }
      text += rl::goal_label_line(rl::GoalLabelRecord{m, maps[static_cast<std::size_t>(m)].name, 0, l,
                                                      rl::goal_label_settings(rl::label_config(1))}) +
              "\n";
    }
  }
  write_file_atomically(path, text);
  const PpoConfig c = label_ppo_config(path);
  validate(c);
  const Demonstrations demos = label_demonstrations(c, maps);
  ASSERT_GT(demos.size(), 4U);
  EXPECT_EQ(demos.costs.size(), demos.size() * rl::kGoalActions);
  EXPECT_TRUE(demos.returns.empty());
  EXPECT_TRUE(std::all_of(demos.actions.begin(), demos.actions.end(), [](int a) { return a == 3; }));
  EXPECT_NE(std::find(demos.validation.begin(), demos.validation.end(), true), demos.validation.end());
  Demonstrations planner_demos;
  planner_demos.observation_size = demos.observation_size;
  planner_demos.actions = {0};
  planner_demos.observations.assign(static_cast<std::size_t>(demos.observation_size), 0);
  Demonstrations mixed = demos;
  EXPECT_EQ(error_of<std::invalid_argument>([&] { append(mixed, planner_demos); }),
            "append: goal-labelled and planner demonstrations do not mix");
  Demonstrations twice = demos;
  append(twice, demos);
  EXPECT_EQ(twice.costs.size(), 2 * demos.costs.size());
  EXPECT_EQ(twice.validation.size(), 2 * demos.size());
  for (const bool symmetries : {false, true}) {  // the rank does not turn with the image
    PpoConfig cs = c;
    cs.bc_label_symmetries = symmetries;
    auto policy = make_policy(cs, 1);
    const ImitationMetrics m = train_imitation(cs, demos, *policy, 1);
    EXPECT_GT(m.accuracy, 0.9) << "symmetries " << symmetries;
    EXPECT_NEAR(m.training_gain, -20.0, 2.0) << "symmetries " << symmetries;  // rank 3: 20 steps cheaper than 0
    EXPECT_NEAR(m.validation_gain, -20.0, 2.0) << "symmetries " << symmetries;
  }
}

TEST(GoalLabelImitation, BadLabelFilesAndSettingsAreRefusedWithTheirNames) {
  surveyor::testing::TempDir dir;
  const std::vector<Map> maps{rl::three_rooms("m0")};
  const std::string path = dir.file("labels.jsonl").string();
  write_file_atomically(path, "");
  EXPECT_EQ(error_of([&] { (void)label_demonstrations(label_ppo_config(path), maps); }),
            path + ": no goal labels in the file");
  rl::GoalLabelRecord r{0, "m0", 0, {}, rl::goal_label_settings(rl::label_config(1))};
  r.label.start_cell = maps[0].start.y * maps[0].width + maps[0].start.x;
  r.label.moves = std::vector<std::uint8_t>(300, 6);  // max_steps moves: the episode is over at this state
  for (rl::GoalOutcome& o : r.label.outcomes) o = rl::GoalOutcome{300, false, 0.5F};
  write_file_atomically(path, rl::goal_label_line(r) + "\n");
  const std::string replay = error_of([&] { (void)label_demonstrations(label_ppo_config(path), maps); });
  EXPECT_NE(replay.find(path + ": labels 1-1 do not replay on their maps"), std::string::npos) << replay;
  PpoConfig at_85 = label_ppo_config(path);  // labels measured for another task are not this one's
  at_85.target_exposure = 0.85;
  EXPECT_EQ(error_of([&] { (void)label_demonstrations(at_85, maps); }),
            path +
                ": label 1 was measured with target 0.95, max_steps 300, goal_max_moves 8, not target 0.85, "
                "max_steps 300, goal_max_moves 8");

  // Without the maps (surveyor-learner started without --maps) neither warm start can run.
  const std::string no_maps =
      ": the imitation warm start needs the training maps (surveyor-learner needs --maps FILE, or turn it off)";
  EXPECT_EQ(error_of<std::invalid_argument>(
                [&] { (void)start_policy(label_ppo_config(path), {}, {}, dir.file("run"), "no maps"); }),
            "bc_labels " + path + no_maps);
  PpoConfig demos = surveyor::testing::small_ppo_config(2, 16, 3);
  demos.bc_steps = 64;
  EXPECT_EQ(error_of<std::invalid_argument>([&] { (void)start_policy(demos, {}, {}, dir.file("run"), "no maps"); }),
            "bc_steps 64" + no_maps);

  using surveyor::testing::validation_message;
  PpoConfig c = label_ppo_config(path);
  c.goal_max_moves = 0;
  EXPECT_EQ(validation_message(c), "config field 'bc_labels' = " + path + " needs goal actions (goal_max_moves > 0)");
  c = label_ppo_config(path);
  c.bc_steps = 100;
  EXPECT_EQ(validation_message(c),
            "config field 'bc_labels' = " + path + " and bc_steps > 0 are two warm starts; set one");
  c = label_ppo_config(path);
  c.bc_label_temperature = 0.0;
  EXPECT_EQ(validation_message(c), "config field 'bc_label_temperature' = 0 must be > 0");
  c = label_ppo_config(path);
  c.bc_label_margin = -1.0;
  EXPECT_EQ(validation_message(c), "config field 'bc_label_margin' = -1 must be >= 0");
}

}  // namespace
}  // namespace surveyor::learner
