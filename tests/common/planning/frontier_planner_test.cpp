#include "common/planning/frontier_planner.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/maps/generate.hpp"
#include "common/sim/mapping_env.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::planning {
namespace {

// A fresh episode at a 98% target on the first d1 map of a generator seed (100, 101: tuning seeds).
struct D1Episode {
  explicit D1Episode(std::uint64_t seed)
      : map(maps::generate_map_set(maps::MapKind::kD1, 1, seed).maps.front()), env(config()) {
    env.reset(map);
  }
  static sim::EnvConfig config() {
    sim::EnvConfig c;
    c.target_exposure = 0.98;
    return c;
  }
  Map map;
  sim::MappingEnv env;
};

// A building of 3 x 3 rooms separated by 1-cell walls with a 2-cell door in each internal wall, with
// door positions drawn from `seed`.
Map rooms_map(unsigned seed) {
  std::mt19937 rng(seed);
  const int room = 9;
  const int side = 3 * room + 2;  // inner walls at room, 2*room+1
  std::vector<std::string> rows(static_cast<std::size_t>(side + 2),
                                std::string(static_cast<std::size_t>(side + 2), ' '));
  for (int y = 1; y <= side; ++y) {
    for (int x = 1; x <= side; ++x) {
      const bool wall_x = (x - 1) % (room + 1) == room;
      const bool wall_y = (y - 1) % (room + 1) == room;
      rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = (wall_x || wall_y) ? '#' : '.';
    }
  }
  auto door = [&](int x, int y, bool vertical_wall) {
    const int o = static_cast<int>(rng() % static_cast<unsigned>(room - 2));
    for (int k = 0; k < 2; ++k) {
      if (vertical_wall) rows[static_cast<std::size_t>(y + o + k)][static_cast<std::size_t>(x)] = '.';
      else rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x + o + k)] = '.';
    }
  };
  for (int ry = 0; ry < 3; ++ry) {
    for (int rx = 0; rx < 3; ++rx) {
      const int x0 = 1 + rx * (room + 1);
      const int y0 = 1 + ry * (room + 1);
      if (rx < 2) door(x0 + room, y0, true);
      if (ry < 2) door(x0, y0 + room, false);
    }
  }
  rows[2][2] = 'S';
  return testing::map_from_ascii(rows, "rooms");
}

struct Episode {
  int steps = 0;
  bool success = false;
  int collisions = 0;
};

Episode run(FrontierPlanner& planner, const Map& map, double target) {
  sim::EnvConfig c;
  c.target_exposure = target;
  sim::MappingEnv env(c);
  sim::StepResult r = env.reset(map);
  planner.reset();
  Episode e;
  while (!r.done) {
    const auto action = planner.act(PlannerInput{env.knowledge(), env.agent(), env.rays()});
    if (!action) break;
    r = env.step(*action);
    e.collisions += r.collided ? 1 : 0;
  }
  e.steps = env.steps();
  e.success = r.success;
  return e;
}

FrontierConfig tour_config(int cluster_size, int min_gain) {
  FrontierConfig c;
  c.tour_cluster_size = cluster_size;
  c.tour_min_gain = min_gain;
  return c;
}

// A knowledge state drawn by hand: '#' wall and '.' free (known), '?' unknown free, '!' unknown wall,
// ' ' outside the building, 'A' the agent (known free).
struct DrawnState {
  Map map;
  sim::KnowledgeMap knowledge;
  Cell agent;
};

DrawnState drawn_state(std::vector<std::string> rows) {
  std::vector<std::string> truth = rows;
  Cell agent{-1, -1};
  for (std::size_t y = 0; y < truth.size(); ++y) {
    for (std::size_t x = 0; x < truth[y].size(); ++x) {
      char& c = truth[y][x];
      if (c == 'A') agent = Cell{static_cast<int>(x), static_cast<int>(y)};
      c = c == '?' || c == 'A' ? '.' : c == '!' ? '#' : c;
    }
  }
  DrawnState s{testing::map_from_ascii(truth, "drawn"), {}, agent};
  s.map.start = agent;
  s.knowledge = sim::KnowledgeMap(s.map);
  for (std::size_t y = 0; y < rows.size(); ++y) {
    for (std::size_t x = 0; x < rows[y].size(); ++x) {
      const char c = rows[y][x];
      const int i = s.map.index(static_cast<int>(x), static_cast<int>(y));
      if (c == '#' || c == '.' || c == 'A') s.knowledge.reveal(i, c == '#');
    }
  }
  return s;
}

// A corridor with a two-cell alcove above it, left of the agent, that only corridor cells 7-10 steps away
// can see (a pocket), and, 21 cells right of the agent (just beyond its sensor), the doorway of an
// unknown room that cells up to 20 steps farther see into. The agent has sensed from where it stands.
std::vector<std::string> drawn_rows_of_alcove_and_room() {
  std::vector<std::string> rows(13, std::string(57, ' '));
  for (int x = 1; x <= 34; ++x) {
    rows[5][static_cast<std::size_t>(x)] = '#';
    rows[6][static_cast<std::size_t>(x)] = '.';
    rows[7][static_cast<std::size_t>(x)] = '#';
  }
  rows[5][5] = rows[5][6] = '?';
  rows[6][14] = 'A';
  for (int y = 0; y <= 12; ++y) {
    for (int x = 35; x <= 55; ++x) {
      const bool wall = y == 0 || y == 12 || x == 35 || x == 55;
      rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = wall && !(x == 35 && y == 6) ? '!' : '?';
    }
  }
  return rows;
}

DrawnState alcove_and_room() { return drawn_state(drawn_rows_of_alcove_and_room()); }

// The goal the planner picks in `s` (its first decision).
Cell first_goal(const FrontierConfig& config, const DrawnState& s) {
  const sim::RayTable rays(sim::SensorConfig{});
  FrontierPlanner planner(config);
  const auto action = planner.act(PlannerInput{s.knowledge, s.agent, rays});
  EXPECT_TRUE(action.has_value());
  const int goal = planner.last_goal();
  return Cell{goal % s.map.width, goal / s.map.width};
}

TEST(FrontierPlanner, PocketBonusFinishesThePocketBesideTheAgentFirst) {
  const DrawnState s = alcove_and_room();
  FrontierConfig c;     // defaults: no pocket bonus
  c.tour_weight = 0.0;  // which prices the walk to the alcove away from the room (the alcove is too small a stop)
  EXPECT_GT(first_goal(c, s).x, s.agent.x) << "without the bonus a step towards the doorway wins";
  c.pocket_bonus = 6.0;
  c.pocket_radius = 10;  // the alcove's viewpoints are 7-10 steps away; the room's reach 20 and more
  EXPECT_LT(first_goal(c, s).x, s.agent.x) << "the alcove's 2 cells, weighted 7 each, win";
  c.pocket_radius = 8;  // too small: the alcove has viewpoints farther away, so it is no pocket
  EXPECT_GT(first_goal(c, s).x, s.agent.x);
  c.pocket_radius = 10;
  c.pocket_bonus = 1.0;  // too small a bonus to outweigh the doorway
  EXPECT_GT(first_goal(c, s).x, s.agent.x);
}

TEST(FrontierPlanner, ReturnWalkCostFinishesThePocketTheDoorwayGoalWouldLeaveBehind) {
  const DrawnState s = alcove_and_room();
  FrontierConfig c;  // defaults: no return-walk cost; the lookahead weighs the doorway goals
  ASSERT_GT(first_goal(c, s).x, s.agent.x) << "without the charge a step towards the doorway wins";
  c.return_weight = 8.0;
  c.pocket_radius = 10;  // the alcove's viewpoints are 7-10 steps away: its 2 cells are pocket cells
  EXPECT_LT(first_goal(c, s).x, s.agent.x) << "leaving the alcove costs the walk back to it";
  c.pocket_radius = 8;  // the alcove has viewpoints farther away: no pocket, nothing charged
  EXPECT_GT(first_goal(c, s).x, s.agent.x);
  c.pocket_radius = 10;
  c.return_weight = 2.0;  // too small a charge to outweigh the doorway
  EXPECT_GT(first_goal(c, s).x, s.agent.x);
}

TEST(FrontierPlanner, TourWeightFinishesThePocketTheDoorwayGoalWouldLeaveOffTheWay) {
  const DrawnState s = alcove_and_room();
  FrontierConfig c;
  c.tour_weight = 0.0;
  ASSERT_GT(first_goal(c, s).x, s.agent.x) << "without the weight a step towards the doorway wins";
  c.tour_weight = 1.0;
  c.tour_weight_min_cells = 1;  // the alcove's 2 cells make a stop
  EXPECT_LT(first_goal(c, s).x, s.agent.x) << "leaving the alcove adds the walk back to the tour";
  c.tour_weight_min_cells = 3;  // the alcove is no stop (nor with the default 30): both goals leave the same tour
  EXPECT_GT(first_goal(c, s).x, s.agent.x);
  c.tour_weight_min_cells = 1;
  c.tour_weight = 0.01;  // too small a weight to outweigh the doorway
  EXPECT_GT(first_goal(c, s).x, s.agent.x);
  c.tour_weight = 1.0;
  EXPECT_NE(FrontierPlanner(c).name().find("tour weight 1/16/1"), std::string::npos);
  c.form = CostUtilityForm::kRate;  // the weight is a discount by steps: the exp form only
  EXPECT_EQ(FrontierPlanner(c).name().find("tour weight"), std::string::npos);
}

TEST(FrontierPlanner, EndLambdaAppliesOnceTheKnownExposureReachesEndExposure) {
  const DrawnState s = alcove_and_room();
  FrontierConfig c;  // lambda 0.3: a few steps towards the doorway
  const int near_goal = first_goal(c, s).x;
  EXPECT_LT(near_goal, 25);
  c.lambda = 0.05;  // distance weighs little: the doorway itself, where the whole room is in view
  const int far_goal = first_goal(c, s).x;
  EXPECT_GT(far_goal, 25);
  c.lambda = 0.3;
  c.end_lambda = 0.05;
  c.end_exposure = 0.1;
  ASSERT_GT(s.knowledge.exposure(), 0.1);
  EXPECT_EQ(first_goal(c, s).x, far_goal);
  c.end_exposure = 0.99;  // not reached: lambda 0.3 again
  ASSERT_LT(s.knowledge.exposure(), 0.99);
  EXPECT_EQ(first_goal(c, s).x, near_goal);
}

// A corridor (rows 6-8) that goes on, unknown, from x = 29 on; above it two mapped closets behind doors, and
// below it, left of the agent (x = 22), the door (x = 8-9 of row 9) of a room the agent has looked into: the
// door and the two cells behind it are known, the 14 x 10 room beyond is not.
DrawnState corridor_and_room_behind() {
  std::vector<std::string> rows(22, std::string(52, ' '));
  for (int x = 1; x <= 50; ++x) {
    rows[0][static_cast<std::size_t>(x)] = '#';
    rows[5][static_cast<std::size_t>(x)] = '#';
    for (int y = 6; y <= 8; ++y) rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = x <= 28 ? '.' : '?';
    rows[9][static_cast<std::size_t>(x)] = x <= 28 ? '#' : '!';
  }
  for (int y = 1; y <= 4; ++y) {  // the closets: x 1-18 and 20-28, mapped
    for (int x = 1; x <= 28; ++x) rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = x == 19 ? '#' : '.';
  }
  rows[5][12] = rows[5][13] = rows[5][24] = rows[5][25] = '.';  // their doors
  for (int y = 10; y <= 20; ++y) {                              // the room: x 1-14
    for (int x = 1; x <= 15; ++x) {
      rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = y == 20 || x == 15 ? '!' : '?';
    }
  }
  rows[9][8] = rows[9][9] = '.';    // its door
  rows[10][8] = rows[10][9] = '.';  // seen through it
  rows[7][22] = 'A';
  return drawn_state(rows);
}

TEST(FrontierPlanner, StartedRoomIsFinishedBeforeTheCorridorAhead) {
  const DrawnState s = corridor_and_room_behind();
  FrontierConfig c;  // defaults: no rooms; the corridor ahead, 7 steps away, beats the room 12 steps back
  ASSERT_GT(first_goal(c, s).x, s.agent.x);
  c.room_factor = 0.5;
  c.room_radius = 15;
  c.room_min_gain = 12;
  const Cell g = first_goal(c, s);
  EXPECT_GE(g.y, 9) << "the goal is the door or the room behind it";
  EXPECT_LT(g.x, 15);
  c.room_radius = 10;  // the room is 12 steps away: not started
  EXPECT_GT(first_goal(c, s).x, s.agent.x);
  c.room_radius = 15;
  c.room_max_doors = 3;  // the corridor (3 doors) counts as a room: the agent's own, and its goals score best
  EXPECT_GT(first_goal(c, s).x, s.agent.x);
  c.room_max_doors = 2;
  c.room_min_gain = 500;  // the room's best goal exposes fewer cells: not worth a visit
  EXPECT_GT(first_goal(c, s).x, s.agent.x);
}

// A corridor (row 6) whose upper wall (row 5) has unknown alcoves: cells [x0, x0 + width) of row 5, seen only
// from corridor cells a few steps from them. The agent stands at x = 20 and has sensed from there.
DrawnState corridor_with_alcoves(const std::vector<std::array<int, 3>>& alcoves) {
  std::vector<std::string> rows(9, std::string(42, ' '));
  for (int x = 1; x <= 40; ++x) {
    rows[5][static_cast<std::size_t>(x)] = '#';
    rows[6][static_cast<std::size_t>(x)] = '.';
    rows[7][static_cast<std::size_t>(x)] = '#';
  }
  for (const auto& [x0, width, depth] : alcoves) {
    for (int y = 6 - depth; y <= 5; ++y) {
      for (int x = x0; x < x0 + width; ++x) rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = '?';
    }
  }
  rows[6][20] = 'A';
  return drawn_state(rows);
}

TEST(FrontierPlanner, LookaheadPrefersTheGoalWithAGoodSecondGoalAfterIt) {
  // Right: one alcove of 4 cells. Left: a 3-cell alcove, and a 6 x 3 one a few steps beyond it.
  const DrawnState s = corridor_with_alcoves({{25, 4, 1}, {13, 3, 1}, {5, 6, 3}});
  FrontierConfig c;
  c.lookahead_top_k = 0;  // no lookahead: the right alcove (goal x = 24) beats the near left one
  EXPECT_EQ(first_goal(c, s).x, 24);
  c.lookahead_top_k = c.path_gain_top_k;  // left and right goals both among the first goals weighed
  EXPECT_EQ(first_goal(c, s).x, 16) << "the near left alcove, then the big one beyond it";
  c.lookahead_weight = 0.1;  // the second goal barely counts
  EXPECT_EQ(first_goal(c, s).x, 24);
}

TEST(FrontierPlanner, FinishTargetTakesTheNearestGoalThatWouldReachTheTarget) {
  // Right: an 8 x 3 alcove a few steps farther; left: a 3-cell alcove nearer.
  const DrawnState s = corridor_with_alcoves({{28, 8, 3}, {13, 3, 1}});
  FrontierConfig c;
  ASSERT_GT(first_goal(c, s).x, s.agent.x) << "without a target the big alcove wins";
  // The target exposure that needs `cells` more exposed building cells than the agent has.
  auto needing = [&](int cells) {
    return (s.knowledge.exposed_cells() + cells - 0.5) / static_cast<double>(s.knowledge.building_cells());
  };
  c.finish_target = needing(2);  // the left alcove's 3 cells are enough, and they are nearer
  EXPECT_LT(first_goal(c, s).x, s.agent.x);
  c.finish_target = needing(3);
  EXPECT_LT(first_goal(c, s).x, s.agent.x);
  c.finish_target = needing(4);  // only the big alcove holds enough
  EXPECT_GT(first_goal(c, s).x, s.agent.x);
  c.finish_target = needing(26);  // no one path exposes 26 cells (the alcoves hold 24 and 3): the usual rule
  ASSERT_LE(c.finish_target, 1.0);
  EXPECT_EQ(first_goal(c, s).x, first_goal(FrontierConfig{}, s).x);
  c.finish_target = needing(0) / 2;  // already reached: the usual rule
  EXPECT_EQ(first_goal(c, s).x, first_goal(FrontierConfig{}, s).x);
}

// The goal a planner picks in `s` after it chose a goal in `before` (the agent at the same cell).
Cell goal_after(const FrontierConfig& config, const DrawnState& before, const DrawnState& s) {
  const sim::RayTable rays(sim::SensorConfig{});
  FrontierPlanner planner(config);
  EXPECT_TRUE(planner.act(PlannerInput{before.knowledge, before.agent, rays}).has_value());
  EXPECT_TRUE(planner.act(PlannerInput{s.knowledge, s.agent, rays}).has_value());
  const int goal = planner.last_goal();
  return Cell{goal % s.map.width, goal / s.map.width};
}

TEST(FrontierPlanner, SwitchMarginKeepsThePreviousGoalUnlessANewOneIsClearlyBetter) {
  // First the right alcove (4 cells) beats the left one (3 cells); then the left one grows to 6 cells.
  const DrawnState before = corridor_with_alcoves({{25, 4, 1}, {13, 3, 1}});
  const DrawnState after = corridor_with_alcoves({{25, 4, 1}, {11, 6, 1}});
  for (const int lookahead : {0, 4}) {
    FrontierConfig c;
    c.lookahead_top_k = lookahead;
    ASSERT_GT(first_goal(c, before).x, before.agent.x) << "lookahead " << lookahead;
    ASSERT_LT(first_goal(c, after).x, after.agent.x) << "lookahead " << lookahead;
    EXPECT_LT(goal_after(c, before, after).x, after.agent.x) << "no margin: the planner switches to the left";
    c.switch_margin = 0.5;  // the left alcove is not 50% better: the right one stays the goal
    EXPECT_GT(goal_after(c, before, after).x, after.agent.x) << "lookahead " << lookahead;
    c.switch_margin = 0.01;  // a margin it clears
    EXPECT_LT(goal_after(c, before, after).x, after.agent.x) << "lookahead " << lookahead;
  }
}

TEST(FrontierPlanner, NeverCollidesAndAlwaysFinishesOnReachableMaps) {
  FrontierConfig pocket;
  pocket.pocket_bonus = 2.0;
  FrontierConfig lookahead;
  lookahead.lookahead_top_k = 32;
  FrontierConfig greedy;  // the greedy rule alone (the default looks ahead and has an end game)
  greedy.lookahead_top_k = 0;
  greedy.end_lambda = -1.0;
  FrontierConfig hysteresis;
  hysteresis.switch_margin = 0.3;
  FrontierConfig return_walk;
  return_walk.return_weight = 8.0;
  return_walk.pocket_radius = 10;
  FrontierConfig rooms;
  rooms.room_factor = 0.5;
  rooms.room_radius = 15;
  rooms.room_min_gain = 12;
  FrontierConfig end_game;
  end_game.end_lambda = 0.1;
  end_game.end_exposure = 0.8;
  FrontierConfig finish;  // aims at 99%: the 98% episodes end on the way, the 100% ones carry on past it
  finish.finish_target = 0.99;
  std::vector<FrontierConfig> configs{FrontierConfig{FrontierMode::kNearest, CostUtilityForm::kExp, 0.3},
                                      FrontierConfig{FrontierMode::kCostUtility, CostUtilityForm::kExp, 0.3},
                                      tour_config(1, 1),
                                      tour_config(8, 1),
                                      tour_config(16, 12),
                                      pocket,
                                      end_game,
                                      lookahead,
                                      hysteresis,
                                      return_walk,
                                      rooms,
                                      finish,
                                      greedy};
  for (const FrontierConfig& config : configs) {
    for (unsigned seed = 0; seed < 6; ++seed) {
      const Map map = rooms_map(seed);
      ASSERT_TRUE(all_free_cells_reachable(map));
      FrontierPlanner planner(config);
      // 100% too for the cost-utility configs (next-best-view candidates see inside wall corners that no
      // frontier cell borders, so nearest frontier can stop short of 100%).
      for (const double target : {0.98, 1.0}) {
        if (target == 1.0 && config.mode == FrontierMode::kNearest) continue;
        const Episode e = run(planner, map, target);
        EXPECT_TRUE(e.success) << planner.name() << " seed " << seed << " target " << target;
        EXPECT_EQ(e.collisions, 0) << planner.name() << " seed " << seed;
        EXPECT_LE(e.steps, 400);
      }
    }
  }
}

TEST(FrontierPlanner, RejectsBadConfig) {
  FrontierConfig c;
  c.lambda = -1;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.tour_cluster_size = -1;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.tour_min_gain = 0;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.path_gain_top_k = -2;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.pocket_bonus = -0.5;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.pocket_radius = -1;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.lookahead_top_k = -1;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.return_weight = -1.0;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);

  c = FrontierConfig{};
  c.end_exposure = 1.5;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.switch_margin = -0.1;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.room_factor = -0.5;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.room_radius = -1;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.room_min_gain = -1;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.room_max_doors = 0;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  for (const double t : {-0.1, 1.5}) {
    c = FrontierConfig{};
    c.finish_target = t;
    EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument) << t;
  }
  c = FrontierConfig{};
  c.tour_weight = -0.1;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.tour_weight_cluster_size = 0;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.tour_weight_min_cells = 0;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
}

TEST(DistanceField, MultiSourceGivesTheDistanceToTheNearestSource) {
  const Map map = testing::empty_room(9, 1);  // free cells (1..9, 1)
  sim::EnvConfig c;
  c.target_exposure = 1.0;
  sim::MappingEnv env(c);
  env.reset(map);  // range 20: the whole corridor is known
  DistanceField f;
  f.compute_multi(env.knowledge(), {map.index(2, 1), map.index(8, 1), map.index(2, 1)});
  EXPECT_EQ(f.distance(map.index(1, 1)), 1);
  EXPECT_EQ(f.distance(map.index(2, 1)), 0);
  EXPECT_EQ(f.distance(map.index(5, 1)), 3);
  EXPECT_EQ(f.distance(map.index(6, 1)), 2);
  EXPECT_EQ(f.distance(map.index(9, 1)), 1);
  EXPECT_EQ(f.order().size(), 9U);
  EXPECT_THROW(f.compute_multi(env.knowledge(), {}), std::logic_error);
}

TEST(FrontierPlanner, GivesUpOnlyWhenNothingReachableIsUnknown) {
  // The right room is sealed off: after the left room is mapped no frontier is reachable.
  const Map map = testing::map_from_ascii({"        ", " S.#... ", " ..#... ", "        "});
  FrontierPlanner planner(FrontierConfig{});
  const Episode e = run(planner, map, 1.0);
  EXPECT_FALSE(e.success);
  EXPECT_LT(e.steps, 10);
}

// ranked_goals: the goal act() would choose (from the same state, with no previous goal) comes first, then
// distinct reachable cells that would each expose something, at most `count`; none once nothing is left.
TEST(FrontierPlanner, RankedGoalsStartWithTheGoalActChoosesAndHoldDistinctUsefulCells) {
  const Map map = rooms_map(3);
  sim::EnvConfig c;
  c.target_exposure = 1.0;
  sim::MappingEnv env(c);
  env.reset(map);
  FrontierPlanner driver(FrontierConfig{});
  FrontierPlanner ranker(FrontierConfig{});
  int checked = 0;
  for (int t = 0; t < 120 && !env.done(); ++t) {
    const PlannerInput in{env.knowledge(), env.agent(), env.rays()};
    FrontierPlanner fresh(FrontierConfig{});
    const std::optional<int> fresh_move = fresh.act(in);
    const std::vector<int> goals = ranker.ranked_goals(in, 8);
    if (!fresh_move) {
      EXPECT_TRUE(goals.empty());
      break;
    }
    ASSERT_FALSE(goals.empty()) << "step " << t;
    EXPECT_LE(goals.size(), 8U);
    EXPECT_EQ(goals[0], fresh.last_goal()) << "step " << t;
    for (std::size_t a = 0; a < goals.size(); ++a) {
      EXPECT_GT(ranker.utility(in, goals[a]), 0) << "step " << t << " goal " << a;
      EXPECT_NE(goals[a], env.agent().y * map.width + env.agent().x);
      for (std::size_t b = a + 1; b < goals.size(); ++b) EXPECT_NE(goals[a], goals[b]);
    }
    EXPECT_EQ(ranker.ranked_goals(in, 3),
              std::vector<int>(goals.begin(), goals.begin() + std::min<std::ptrdiff_t>(3, std::ssize(goals))));
    checked += goals.size() == 8 ? 1 : 0;
    (void)env.step(*driver.act(in));
  }
  EXPECT_GT(checked, 10);  // most states had a full list of 8
  // Nothing reachable left: a one-room map, fully seen from its start.
  const Map tiny = testing::map_from_ascii({"     ", " S.. ", "     "});
  sim::MappingEnv small(c);
  small.reset(tiny);
  EXPECT_TRUE(ranker.ranked_goals({small.knowledge(), small.agent(), small.rays()}, 8).empty());
}

TEST(FrontierPlanner, UtilityCountsUnknownCellsOnceTreatingUnknownAsOpen) {
  const Map map = testing::empty_room(5, 1);  // a 5-cell corridor
  sim::EnvConfig c;
  c.sensor = sim::SensorConfig{4, 2};
  c.target_exposure = 1.0;
  sim::MappingEnv env(c);
  env.reset(map);  // start (1,1) sees (2,1) (3,1); (4,1) (5,1) unknown
  FrontierPlanner planner(FrontierConfig{});
  const PlannerInput in{env.knowledge(), env.agent(), env.rays()};
  EXPECT_EQ(planner.utility(in, map.index(3, 1)), 2);  // right ray from (3,1): (4,1) and (5,1)
  EXPECT_EQ(planner.utility(in, map.index(2, 1)), 1);  // range 2: reaches (4,1) only
}

// View blockers (a layout prior: predicted obstacles) stop the rays as known obstacles do, after counting the
// blocking cell; a planner that counted with one set of blockers counts afresh with another.
TEST(FrontierPlanner, ViewBlockersStopTheRaysAfterCountingTheBlockingCell) {
  const Map map = testing::empty_room(8, 1);  // an 8-cell corridor, x = 1..8; outside the building around it
  sim::EnvConfig c;
  c.sensor = sim::SensorConfig{4, 4};
  c.target_exposure = 1.0;
  sim::MappingEnv env(c);
  env.reset(map);  // start (1,1) sees (2,1) .. (5,1); (6,1) .. (8,1) unknown
  FrontierPlanner planner(FrontierConfig{});
  const PlannerInput open{env.knowledge(), env.agent(), env.rays()};
  std::vector<std::uint8_t> blockers(map.obstacle.size(), 0);
  blockers[static_cast<std::size_t>(map.index(7, 1))] = 1;
  const PlannerInput blocked{env.knowledge(), env.agent(), env.rays(), blockers};
  const int from = map.index(5, 1);
  EXPECT_EQ(planner.utility(open, from), 3);     // (6,1) (7,1) (8,1)
  EXPECT_EQ(planner.utility(blocked, from), 2);  // (6,1) and the blocker (7,1)
  EXPECT_EQ(planner.utility(open, from), 3);
  blockers[static_cast<std::size_t>(map.index(7, 1))] = 0;
  blockers[static_cast<std::size_t>(map.index(6, 1))] = 1;
  EXPECT_EQ(planner.utility(blocked, from), 1);  // the same span, new contents
}

// Along an episode planned with blockers that change as the knowledge does, the view cache still counts what a
// fresh planner counts with the same blockers.
TEST(FrontierPlanner, TheViewCacheFollowsChangingViewBlockers) {
  D1Episode episode(100);
  const Map& map = episode.map;
  sim::MappingEnv& env = episode.env;
  FrontierPlanner planner(FrontierConfig{});
  std::vector<std::uint8_t> blockers(map.obstacle.size(), 0);
  const int w = map.width;
  int steps = 0;
  int compared = 0;
  while (!env.done()) {
    // Every unknown wall cell on a diagonal stripe: a partial, moving prior.
    for (std::size_t i = 0; i < blockers.size(); ++i) {
      const int x = static_cast<int>(i) % w, y = static_cast<int>(i) / w;
      blockers[i] = env.knowledge().values()[i] == sim::kUnknownValue && map.obstacle[i] != 0 && (x + y) % 3 != 0;
    }
    const PlannerInput in{env.knowledge(), env.agent(), env.rays(), blockers};
    const std::optional<int> a = planner.act(in);
    ASSERT_TRUE(a.has_value());
    if (++steps % 20 == 0) {
      FrontierPlanner fresh(FrontierConfig{});
      for (int i = 0; i < w * map.height; ++i) {
        if (env.knowledge().values()[i] != sim::kFreeValue) continue;
        ASSERT_EQ(planner.utility(in, i), fresh.utility(in, i)) << "step " << steps << ", cell " << i;
        ++compared;
      }
    }
    env.step(*a);
  }
  EXPECT_GT(steps, 100);
  EXPECT_GT(compared, 1000);
}

// The view cache keeps each cell's cast across steps and re-casts it only when one of its cells became known:
// along an episode, a planner that has planned every step counts what a fresh one counts from every known free
// cell; and when the knowledge does more than refine (here a known free cell turns obstacle, as a
// re-synthesised frontier+pred map can), it drops the cache instead of counting past the new obstacle.
TEST(FrontierPlanner, TheViewCacheCountsAsAFreshCastAtEveryState) {
  D1Episode episode(100);
  const Map& map = episode.map;
  sim::MappingEnv& env = episode.env;
  FrontierPlanner planner(FrontierConfig{});
  auto expect_fresh_counts = [&](const sim::KnowledgeMap& k, const std::string& where) {
    const PlannerInput in{k, env.agent(), env.rays()};
    FrontierPlanner fresh(FrontierConfig{});
    int compared = 0;
    for (int i = 0; i < k.width() * k.height(); ++i) {
      if (k.values()[i] != sim::kFreeValue) continue;
      ASSERT_EQ(planner.utility(in, i), fresh.utility(in, i)) << where << ", cell " << i;
      ++compared;
    }
    EXPECT_GT(compared, 0) << where;
  };
  // The knowledge of `seen` with one known free cell on the frontier turned obstacle: rays from behind it
  // that crossed it into unknown space now stop there.
  auto with_a_new_obstacle = [&](const sim::KnowledgeMap& seen) {
    const int w = seen.width();
    int turned = -1;
    for (int i = 0; i < w * seen.height() && turned < 0; ++i) {
      const int x = i % w, y = i / w;
      if (seen.values()[i] != sim::kFreeValue || (Cell{x, y} == env.agent()) || x < 1 || y < 1 || x + 1 >= w ||
          y + 1 >= seen.height())
        continue;
      if (seen.at(x + 1, y) == sim::kUnknownValue && seen.at(x - 1, y) == sim::kFreeValue) turned = i;
    }
    EXPECT_GE(turned, 0);
    sim::KnowledgeMap changed(map);
    for (int i = 0; i < w * seen.height(); ++i) {
      if (seen.values()[i] == sim::kUnknownValue || changed.values()[i] != sim::kUnknownValue) continue;
      changed.reveal(i, i == turned || seen.values()[i] == sim::kObstacleValue);
    }
    return changed;
  };
  int steps = 0;
  while (!env.done()) {
    const std::optional<int> a = planner.act(PlannerInput{env.knowledge(), env.agent(), env.rays()});
    ASSERT_TRUE(a.has_value());
    env.step(*a);
    if (++steps % 25 == 0) expect_fresh_counts(env.knowledge(), "step " + std::to_string(steps));
    if (steps == 60) {
      (void)planner.act(PlannerInput{env.knowledge(), env.agent(), env.rays()});  // cache this state
      expect_fresh_counts(with_a_new_obstacle(env.knowledge()), "step 60, a known free cell turned obstacle");
    }
  }
  ASSERT_GT(steps, 100);
}

// The tour weight's stops are kept across a move that reveals nothing. With them, every decision along an
// episode is the one a fresh planner (which builds them) makes at that state; the defaults have no state
// across steps but the previous goal, which breaks exact score ties only.
TEST(FrontierPlanner, KeptTourStopsDecideAsAFreshPlanner) {
  ASSERT_GT(FrontierConfig{}.tour_weight, 0.0);
  for (const std::uint64_t seed : {100U, 101U}) {
    D1Episode episode(seed);
    sim::MappingEnv& env = episode.env;
    FrontierPlanner kept(FrontierConfig{});
    int steps = 0;
    int idle_steps = 0;  // steps on which `kept` may reuse its stops
    int last_exposed = -1;
    while (!env.done()) {
      const PlannerInput in{env.knowledge(), env.agent(), env.rays()};
      if (env.knowledge().exposed_cells() == last_exposed) ++idle_steps;
      last_exposed = env.knowledge().exposed_cells();
      const std::optional<int> a = kept.act(in);
      FrontierPlanner fresh(FrontierConfig{});
      ASSERT_EQ(a, fresh.act(in)) << "seed " << seed << ", step " << steps;
      ASSERT_TRUE(a.has_value());
      env.step(*a);
      ++steps;
    }
    EXPECT_GT(idle_steps, 20) << "seed " << seed;
  }
}

// One planner switched between cost weights (the planner actions rank under eight lambdas with one planner
// and its view cache) ranks at every state as a planner built with those weights; the weights are checked as
// the constructor checks them.
TEST(FrontierPlanner, SwitchedCostWeightsRankAsAPlannerBuiltWithThem) {
  D1Episode episode(100);
  sim::MappingEnv& env = episode.env;
  const std::array<std::pair<double, double>, 3> weights{{{0.3, 0.1}, {0.05, -1.0}, {1.0, -1.0}}};
  FrontierPlanner switched(FrontierConfig{});
  FrontierPlanner driver(FrontierConfig{});
  int differing = 0;  // states where the weights rank differently (else the test could not fail)
  for (int t = 0; t < 300 && !env.done(); ++t) {
    const PlannerInput in{env.knowledge(), env.agent(), env.rays()};
    std::vector<std::vector<int>> rankings;
    for (const auto& [lambda, end_lambda] : weights) {
      switched.set_cost_weights(lambda, end_lambda);
      FrontierConfig built;
      built.lambda = lambda;
      built.end_lambda = end_lambda;
      FrontierPlanner fresh(built);
      rankings.push_back(switched.ranked_goals(in, 4));
      ASSERT_EQ(rankings.back(), fresh.ranked_goals(in, 4)) << "step " << t << ", lambda " << lambda;
    }
    differing += rankings[1] != rankings[2] ? 1 : 0;
    const std::optional<int> a = driver.act(in);
    ASSERT_TRUE(a.has_value());
    env.step(*a);
  }
  EXPECT_GT(differing, 20);
  EXPECT_EQ(switched.lambda(), 1.0);
  EXPECT_EQ(switched.end_lambda(), -1.0);
  EXPECT_EQ(testing::error_of<std::invalid_argument>([&] { switched.set_cost_weights(-0.1, -1.0); }),
            "frontier: lambda -0.1 must be >= 0");
  EXPECT_EQ(testing::error_of<std::invalid_argument>([&] { switched.set_cost_weights(0.3, std::nan("")); }),
            "frontier: end_lambda is NaN (negative turns the end game off)");
  EXPECT_EQ(switched.lambda(), 1.0);  // a refused weight changes nothing
}

// ... and are built again when the agent stands in another part of the same knowledge, which has other stops.
TEST(FrontierPlanner, KeptTourStopsAreBuiltAgainForAnotherPartOfTheKnowledge) {
  std::vector<std::string> rows = drawn_rows_of_alcove_and_room();
  // A closed room below the corridor, known but for two cells: a stop of its own, unreachable from the corridor.
  rows[9].replace(1, 20, std::string(20, '#'));
  rows[10].replace(1, 20, "#" + std::string(18, '.') + "#");
  rows[11].replace(1, 20, std::string(20, '#'));
  rows[10][10] = rows[10][11] = '?';
  const DrawnState s = drawn_state(rows);
  FrontierConfig c;
  c.tour_weight = 1.0;
  c.tour_weight_min_cells = 1;  // as in TourWeightFinishesThePocketTheDoorwayGoalWouldLeaveOffTheWay
  ASSERT_LT(first_goal(c, s).x, s.agent.x) << "a fresh planner heads for the alcove";
  const sim::RayTable rays(sim::SensorConfig{});
  FrontierPlanner planner(c);
  ASSERT_TRUE(planner.act(PlannerInput{s.knowledge, Cell{3, 10}, rays}).has_value());  // the closed room's stops
  ASSERT_TRUE(planner.act(PlannerInput{s.knowledge, s.agent, rays}).has_value());
  EXPECT_LT(planner.last_goal() % s.map.width, s.agent.x) << "with the closed room's stops it would head right";
}

TEST(FrontierPlanner, CostUtilityBeatsNearestOnRoomMaps) {
  int nearest = 0;
  int cost_utility = 0;
  for (unsigned seed = 0; seed < 6; ++seed) {
    const Map map = rooms_map(seed);
    FrontierPlanner n(FrontierConfig{FrontierMode::kNearest, CostUtilityForm::kLinear, 0.0});
    FrontierPlanner u(FrontierConfig{FrontierMode::kCostUtility, CostUtilityForm::kExp, 0.3});
    nearest += run(n, map, 0.98).steps;
    cost_utility += run(u, map, 0.98).steps;
  }
  EXPECT_LT(cost_utility, nearest);
}

}  // namespace
}  // namespace surveyor::planning
