#include "common/planning/frontier_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "common/grid/moves.hpp"

namespace surveyor::planning {
namespace {

// f(n) for each in-bounds 4-neighbour n of cell c (index y * w + x) of a w x h grid, in the order +x, -x,
// +y, -y: the floods of rooms, door segments and unknown space share it.
template <typename F>
void for_each_4_neighbour(int c, int w, int h, F&& f) {
  const int x = c % w, y = c / w;
  if (x + 1 < w) f(c + 1);
  if (x > 0) f(c - 1);
  if (y + 1 < h) f(c + w);
  if (y > 0) f(c - w);
}

// A short open tour over nodes 0..n-1 from a start: nearest neighbour, then 2-opt until no reversal helps (at
// most 50 rounds). cost(a, b) is the edge a -> b, a == -1 the start. The order goes to p; returns its length.
template <typename Cost>
std::int64_t open_tour(int n, Cost cost, std::vector<int>& p) {
  p.clear();
  std::vector<bool> used(static_cast<std::size_t>(n), false);
  int current = -1;
  std::int64_t length = 0;
  for (int step = 0; step < n; ++step) {
    int best = -1;
    for (int j = 0; j < n; ++j) {
      if (!used[static_cast<std::size_t>(j)] && (best < 0 || cost(current, j) < cost(current, best))) best = j;
    }
    used[static_cast<std::size_t>(best)] = true;
    p.push_back(best);
    length += cost(current, best);
    current = best;
  }
  bool improved = true;
  for (int round = 0; improved && round < 50; ++round) {
    improved = false;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const int before = i == 0 ? -1 : p[static_cast<std::size_t>(i - 1)];
        const int after = j + 1 < n ? p[static_cast<std::size_t>(j + 1)] : -2;
        const int pi = p[static_cast<std::size_t>(i)];
        const int pj = p[static_cast<std::size_t>(j)];
        const std::int64_t old_cost = std::int64_t{cost(before, pi)} + (after >= 0 ? cost(pj, after) : 0);
        const std::int64_t new_cost = std::int64_t{cost(before, pj)} + (after >= 0 ? cost(pi, after) : 0);
        if (new_cost < old_cost) {
          std::reverse(p.begin() + i, p.begin() + j + 1);
          length += new_cost - old_cost;
          improved = true;
        }
      }
    }
  }
  return length;
}

// Starts a new generation of per-cell marks that are compared with the generation instead of being cleared;
// on wrap-around the marks are cleared so old ones cannot alias.
void next_generation(std::vector<std::uint32_t>& marks, std::uint32_t& generation) {
  if (++generation == 0) {
    std::fill(marks.begin(), marks.end(), 0);
    generation = 1;
  }
}

// The view cache's cells are dropped and cast afresh once it holds this many (entries re-cast as their cells
// become known leave their old cells behind).
constexpr std::size_t kMaxViewCells = std::size_t{1} << 20;

}  // namespace

FrontierPlanner::FrontierPlanner(const FrontierConfig& config) : config_(config), lambda_(config.lambda) {
  set_cost_weights(config.lambda, config.end_lambda);
  if (config.path_gain_top_k < 0)
    throw std::invalid_argument(fmt::format("frontier: path_gain_top_k {} must be >= 0", config.path_gain_top_k));
  if (config.tour_cluster_size < 0)
    throw std::invalid_argument(fmt::format("frontier: tour_cluster_size {} must be >= 0", config.tour_cluster_size));
  if (config.tour_min_gain < 1)
    throw std::invalid_argument(fmt::format("frontier: tour_min_gain {} must be >= 1", config.tour_min_gain));
  if (!(config.pocket_bonus >= 0.0))
    throw std::invalid_argument(fmt::format("frontier: pocket_bonus {} must be >= 0", config.pocket_bonus));
  if (config.pocket_radius < 0)
    throw std::invalid_argument(fmt::format("frontier: pocket_radius {} must be >= 0", config.pocket_radius));
  if (!(config.end_exposure >= 0.0 && config.end_exposure <= 1.0))
    throw std::invalid_argument(fmt::format("frontier: end_exposure {} is outside [0, 1]", config.end_exposure));
  if (config.lookahead_top_k < 0)
    throw std::invalid_argument(fmt::format("frontier: lookahead_top_k {} must be >= 0", config.lookahead_top_k));
  if (!(config.lookahead_weight >= 0.0))
    throw std::invalid_argument(fmt::format("frontier: lookahead_weight {} must be >= 0", config.lookahead_weight));
  if (!(config.switch_margin >= 0.0))
    throw std::invalid_argument(fmt::format("frontier: switch_margin {} must be >= 0", config.switch_margin));
  if (!(config.return_weight >= 0.0))
    throw std::invalid_argument(fmt::format("frontier: return_weight {} must be >= 0", config.return_weight));
  if (!(config.room_factor >= 0.0))
    throw std::invalid_argument(fmt::format("frontier: room_factor {} must be >= 0", config.room_factor));
  if (config.room_radius < 0)
    throw std::invalid_argument(fmt::format("frontier: room_radius {} must be >= 0", config.room_radius));
  if (config.room_min_gain < 0)
    throw std::invalid_argument(fmt::format("frontier: room_min_gain {} must be >= 0", config.room_min_gain));
  if (config.room_max_doors < 1)
    throw std::invalid_argument(fmt::format("frontier: room_max_doors {} must be >= 1", config.room_max_doors));
  if (!(config.finish_target >= 0.0 && config.finish_target <= 1.0))
    throw std::invalid_argument(fmt::format("frontier: finish_target {} is outside [0, 1]", config.finish_target));
  if (!(config.tour_weight >= 0.0))
    throw std::invalid_argument(fmt::format("frontier: tour_weight {} must be >= 0", config.tour_weight));
  if (config.tour_weight_cluster_size < 1)
    throw std::invalid_argument(
        fmt::format("frontier: tour_weight_cluster_size {} must be >= 1", config.tour_weight_cluster_size));
  if (config.tour_weight_min_cells < 1)
    throw std::invalid_argument(
        fmt::format("frontier: tour_weight_min_cells {} must be >= 1", config.tour_weight_min_cells));
}

std::string FrontierPlanner::name() const {
  if (config_.mode == FrontierMode::kNearest) return "nearest";
  static constexpr const char* kForms[] = {"linear", "exp", "rate"};
  std::string tour;
  if (config_.tour_cluster_size > 0)
    tour = fmt::format(", tour {}/{}", config_.tour_cluster_size, config_.tour_min_gain);
  std::string extras;
  if (config_.pocket_bonus > 0.0)
    extras += fmt::format(", pocket {:g}/{}", config_.pocket_bonus, config_.pocket_radius);
  if (config_.lookahead_top_k > 0)
    extras += fmt::format(", lookahead {}x{:g}", config_.lookahead_top_k, config_.lookahead_weight);
  if (config_.end_lambda >= 0.0)
    extras += fmt::format(", end lambda={:g} from {:g}", config_.end_lambda, config_.end_exposure);
  if (config_.switch_margin > 0.0) extras += fmt::format(", switch margin {:g}", config_.switch_margin);
  if (config_.finish_target > 0.0) extras += fmt::format(", finish at {:g}", config_.finish_target);
  if (config_.return_weight > 0.0)
    extras += fmt::format(", return walk {:g}/{}", config_.return_weight, config_.pocket_radius);
  if (prices_tour())
    extras += fmt::format(", tour weight {:g}/{}/{}", config_.tour_weight, config_.tour_weight_cluster_size,
                          config_.tour_weight_min_cells);
  if (config_.room_factor > 0.0)
    extras += fmt::format(", rooms {:g}/{}/{}/{}", config_.room_factor, config_.room_radius, config_.room_min_gain,
                          config_.room_max_doors);
  return fmt::format("frontier({}, lambda={:g}{}{}{})", kForms[static_cast<int>(config_.form)], config_.lambda,
                     config_.all_cells ? ", all cells" : "", tour, extras);
}

double FrontierPlanner::score(double utility, int cost) const {
  switch (config_.form) {
    case CostUtilityForm::kLinear: return utility - lambda_ * cost;
    case CostUtilityForm::kExp: return utility * std::exp(-lambda_ * cost);
    case CostUtilityForm::kRate: return utility / (cost + lambda_);
  }
  return 0.0;
}

void FrontierPlanner::begin_count(const sim::KnowledgeMap& k) {
  const auto cells = static_cast<std::size_t>(k.width() * k.height());
  if (stamp_.size() != cells) {
    stamp_.assign(cells, 0);
    stamp_value_ = 0;
  }
  next_generation(stamp_, stamp_value_);
  pockets_ = 0;
}

void FrontierPlanner::begin_view(const PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  const auto cells = static_cast<std::size_t>(k.width() * k.height());
  const std::uint8_t* v = k.values();
  const sim::SensorConfig& sensor = input.rays.config();
  bool refines = view_knowledge_.size() == cells && view_width_ == k.width() &&
                 view_sensor_.num_rays == sensor.num_rays && view_sensor_.range == sensor.range &&
                 view_cells_.size() < kMaxViewCells;
  bool same = refines;
  for (std::size_t c = 0; refines && c < cells; ++c) {
    refines = view_knowledge_[c] == sim::kUnknownValue || view_knowledge_[c] == v[c];
    same = same && view_knowledge_[c] == v[c];
  }
  if (!(same && refines)) ++knowledge_version_;
  // Casts stop at the blockers too, so another set of blockers makes every entry stale.
  const std::span<const std::uint8_t> blockers = input.view_blockers;
  if (!std::equal(blockers.begin(), blockers.end(), view_blockers_.begin(), view_blockers_.end())) {
    refines = false;
    view_blockers_.assign(blockers.begin(), blockers.end());
  }
  view_knowledge_.assign(v, v + cells);
  view_width_ = k.width();
  view_sensor_ = sensor;
  if (refines) return;
  if (view_step_.size() != cells) {
    view_step_.assign(cells, 0);
    view_begin_.assign(cells, 0);
    view_end_.assign(cells, 0);
    view_generation_ = 0;
  }
  next_generation(view_step_, view_generation_);
  view_cells_.clear();
}

std::span<const int> FrontierPlanner::unknown_in_view(const PlannerInput& input, int i) {
  const auto ci = static_cast<std::size_t>(i);
  const sim::KnowledgeMap& k = input.knowledge;
  const std::uint8_t* v = k.values();
  if (view_step_[ci] == view_generation_) {
    int* const begin = view_cells_.data() + view_begin_[ci];
    int* const end = view_cells_.data() + view_end_[ci];
    int* const first_known = std::find_if(begin, end, [v](int c) { return v[c] != sim::kUnknownValue; });
    if (first_known == end) return {begin, end};
    // Cells that became free do not stop a ray, so a fresh cast would list the same cells less the known ones;
    // only a cell that became an obstacle cuts its rays short and needs the cast again.
    if (std::none_of(first_known, end, [v](int c) { return v[c] == sim::kObstacleValue; })) {
      int* const kept_end = std::remove_if(begin, end, [v](int c) { return v[c] != sim::kUnknownValue; });
      view_end_[ci] = static_cast<std::uint32_t>(kept_end - view_cells_.data());
      return {begin, kept_end};
    }
  }
  view_step_[ci] = view_generation_;
  view_begin_[ci] = static_cast<std::uint32_t>(view_cells_.size());
  sim::cast_rays(
      input.rays, i % k.width(), i / k.width(), k.width(), k.height(),
      [v, blockers = input.view_blockers.data(), any = !input.view_blockers.empty()](int c) {
        return v[c] == sim::kObstacleValue || (any && blockers[c] != 0);
      },
      [&](int c) {
        if (v[c] == sim::kUnknownValue) view_cells_.push_back(c);
      });
  view_end_[ci] = static_cast<std::uint32_t>(view_cells_.size());
  return {view_cells_.data() + view_begin_[ci], view_end_[ci] - view_begin_[ci]};
}

int FrontierPlanner::count_from(const PlannerInput& input, int i) {
  int gain = 0;
  const std::int32_t d = pocket_pass_ == PocketPass::kRecord ? field_.distance(i) : 0;
  for (const int c : unknown_in_view(input, i)) {
    const auto cs = static_cast<std::size_t>(c);
    if (stamp_[cs] == stamp_value_) continue;
    stamp_[cs] = stamp_value_;
    if (!virtual_.empty() && virtual_[cs] != 0) continue;  // lookahead: exposed on the way to the first goal
    if (collect_virtual_) virtual_cells_.push_back(c);
    ++gain;
    if (pocket_pass_ == PocketPass::kRecord) {
      // Candidates come by increasing distance: the first one to reach a cell is its nearest viewpoint,
      // the last one its farthest.
      if (far_step_[cs] != step_) {
        near_[cs] = d;
        near_cell_[cs] = i;
        recorded_.push_back(c);
      }
      far_step_[cs] = step_;
      far_[cs] = d;
    } else if (pocket_pass_ == PocketPass::kCount && far_step_[cs] == step_ && far_[cs] <= config_.pocket_radius) {
      ++pockets_;
    }
  }
  return gain;
}

double FrontierPlanner::second_goal_score(const PlannerInput& input, int goal, std::size_t n) {
  const sim::KnowledgeMap& k = input.knowledge;
  const auto cells = static_cast<std::size_t>(k.width() * k.height());
  // The path to `goal` as path_utility walks it, collecting the cells it would expose.
  collect_virtual_ = true;
  virtual_cells_.clear();
  path_utility(input, goal);
  collect_virtual_ = false;
  virtual_.assign(cells, 0);
  for (const int c : virtual_cells_) virtual_[static_cast<std::size_t>(c)] = 1;
  second_field_.compute(moves_, Cell{goal % k.width(), goal / k.width()});
  const std::int32_t to_goal = field_.distance(goal);
  double best = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const int c = candidates_[j].cell;
    const std::int32_t d = second_field_.distance(c);
    if (c == goal || d == DistanceField::kUnreachable) continue;
    begin_count(k);
    const int gain = count_from(input, c);
    if (gain == 0) continue;
    best = std::max(best, score(weighted(gain), to_goal + d));
  }
  virtual_.clear();  // count_from counts every unknown cell again
  return best;
}

double FrontierPlanner::path_score(const PlannerInput& input, int goal, double* gain) {
  const std::int32_t to_goal = field_.distance(goal);
  const bool charged = !pocket_cells_.empty();  // the return walk needs the cells the path exposes
  collect_virtual_ = charged || prices_tour();  // so does the tour weight (act())
  virtual_cells_.clear();
  const double u = path_utility(input, goal);
  collect_virtual_ = false;
  if (gain != nullptr) *gain = u;
  const double s = score(u, to_goal);
  if (!charged) return s;
  // The pocket cells the path would expose are not left behind; the others are charged the walk back from
  // the goal to the nearest pocket viewpoint.
  const std::int32_t back = pocket_field_.distance(goal);
  const double later = back == DistanceField::kUnreachable ? 0.0 : score(1.0, to_goal + back);
  ++stamp_value_;
  if (stamp_value_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_value_ = 1;
  }
  for (const int c : virtual_cells_) stamp_[static_cast<std::size_t>(c)] = stamp_value_;
  double charge = 0.0;
  for (const int c : pocket_cells_) {
    const auto cs = static_cast<std::size_t>(c);
    if (stamp_[cs] == stamp_value_) continue;
    charge += std::max(0.0, score(1.0, near_[cs]) - later);
  }
  return s - config_.return_weight * charge;
}

void FrontierPlanner::begin_pockets(const sim::KnowledgeMap& k) {
  const auto cells = static_cast<std::size_t>(k.width() * k.height());
  if (far_step_.size() != cells) {
    far_step_.assign(cells, 0);
    far_.assign(cells, 0);
    near_.assign(cells, 0);
    near_cell_.assign(cells, 0);
    step_ = 0;
  }
  next_generation(far_step_, step_);
  recorded_.clear();
  pocket_pass_ = PocketPass::kRecord;
}

int FrontierPlanner::utility(const PlannerInput& input, int i) {
  begin_view(input);  // called from outside a step: the knowledge may be new
  return cell_utility(input, i);
}

int FrontierPlanner::cell_utility(const PlannerInput& input, int i) {
  begin_count(input.knowledge);
  return count_from(input, i);
}

double FrontierPlanner::path_utility(const PlannerInput& input, int goal) {
  const sim::KnowledgeMap& k = input.knowledge;
  field_.path_from_goal(k, Cell{goal % k.width(), goal / k.width()}, path_);
  begin_count(k);
  int gain = 0;
  for (const int c : path_) gain += count_from(input, c);
  return weighted(gain);
}

bool FrontierPlanner::is_door(const sim::KnowledgeMap& k, int x, int y) const {
  // A door is a gap of at most kMaxDoorWidth known free cells in a straight wall: along one axis the free run
  // through (x, y) ends at known obstacles (the jambs) on both sides, and at least one jamb is the end of a
  // thin wall on that axis (the wall goes on beyond it, and both its neighbours across the axis are not
  // obstacles). The last test keeps corridors whole: a corridor's cross-section also ends at obstacles, but
  // those are cells of long walls along the corridor, with obstacles on both sides across the axis.
  constexpr int kMaxDoorWidth = 4;  // d1 doors are 2-4 cells wide (common/maps/gen_d1.cpp)
  const int w = k.width();
  const int h = k.height();
  auto obstacle = [&](int cx, int cy) {  // outside the grid counts as an obstacle
    return cx < 0 || cy < 0 || cx >= w || cy >= h || k.at(cx, cy) == sim::kObstacleValue;
  };
  for (int axis = 0; axis < 2; ++axis) {
    const int dx = axis == 0 ? 1 : 0;
    const int dy = 1 - dx;
    int ends[2] = {0, 0};  // steps to the jamb on each side
    bool ok = true;
    for (int side = 0; side < 2 && ok; ++side) {
      const int s = side == 0 ? -1 : 1;
      int d = 1;
      for (; d <= kMaxDoorWidth; ++d) {
        const int cx = x + s * d * dx;
        const int cy = y + s * d * dy;
        if (obstacle(cx, cy)) break;
        if (k.at(cx, cy) != sim::kFreeValue) {  // unknown: not a door (yet)
          ok = false;
          break;
        }
      }
      if (d > kMaxDoorWidth) ok = false;
      ends[side] = d;
    }
    if (!ok || ends[0] + ends[1] - 1 > kMaxDoorWidth) continue;
    for (int side = 0; side < 2; ++side) {
      const int s = side == 0 ? -1 : 1;
      const int jx = x + s * ends[side] * dx;
      const int jy = y + s * ends[side] * dy;
      if (obstacle(jx + s * dx, jy + s * dy) && !obstacle(jx + dy, jy + dx) && !obstacle(jx - dy, jy - dx)) return true;
    }
  }
  return false;
}

int FrontierPlanner::focus_room(const PlannerInput& input, double best_score) {
  const sim::KnowledgeMap& k = input.knowledge;
  const int w = k.width();
  const int h = k.height();
  const auto cells = static_cast<std::size_t>(w * h);
  region_.assign(cells, -1);
  door_.assign(cells, 0);
  door_cells_.clear();
  for (const int i : field_.order()) {
    if (is_door(k, i % w, i / w)) {
      door_[static_cast<std::size_t>(i)] = 1;
      door_cells_.push_back(i);
    }
  }
  // Regions: 4-connected reachable non-door cells (a door spans its gap, so every way across it passes a
  // door cell), seeded in order of distance, so a region's seed is its nearest cell.
  region_near_.clear();
  for (const int seed : field_.order()) {
    const auto ss = static_cast<std::size_t>(seed);
    if (region_[ss] >= 0 || door_[ss] != 0) continue;
    const int id = static_cast<int>(region_near_.size());
    region_near_.push_back(field_.distance(seed));
    region_[ss] = id;
    queue_.assign(1, seed);
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      for_each_4_neighbour(queue_[head], w, h, [&](int n) {
        const auto ns = static_cast<std::size_t>(n);
        if (region_[ns] >= 0 || door_[ns] != 0 || field_.distance(n) == DistanceField::kUnreachable) return;
        region_[ns] = id;
        queue_.push_back(n);
      });
    }
  }
  const auto regions = region_near_.size();
  if (regions == 0) return -1;
  // Known doors per region: the door segments (4-connected door cells) beside it.
  region_doors_.assign(regions, 0);
  region_last_segment_.assign(regions, -1);
  std::vector<std::uint8_t>& seen = door_;  // 1: a door cell not yet in a segment, 2: in one
  int segment = 0;
  for (const int seed : door_cells_) {
    if (seen[static_cast<std::size_t>(seed)] != 1) continue;
    seen[static_cast<std::size_t>(seed)] = 2;
    queue_.assign(1, seed);
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      for_each_4_neighbour(queue_[head], w, h, [&](int n) {
        const auto ns = static_cast<std::size_t>(n);
        if (seen[ns] == 1) {
          seen[ns] = 2;
          queue_.push_back(n);
        } else if (const int r = region_[ns]; r >= 0 && region_last_segment_[static_cast<std::size_t>(r)] != segment) {
          region_last_segment_[static_cast<std::size_t>(r)] = segment;
          ++region_doors_[static_cast<std::size_t>(r)];
        }
      });
    }
    ++segment;
  }
  // Each region's best candidate.
  region_best_.assign(regions, -1);
  region_score_.assign(regions, -std::numeric_limits<double>::infinity());
  for (const Candidate& c : candidates_) {
    const int r = region_[static_cast<std::size_t>(c.cell)];
    if (r < 0) continue;
    const auto rs = static_cast<std::size_t>(r);
    if (c.score > region_score_[rs]) {
      region_score_[rs] = c.score;
      region_best_[rs] = c.cell;
    }
  }
  // A started room: a region with at most room_max_doors known doors whose best goal would expose at least
  // room_min_gain cells.
  auto started = [&](int r) {
    const auto rs = static_cast<std::size_t>(r);
    return region_doors_[rs] <= config_.room_max_doors && region_best_[rs] >= 0 &&
           cell_utility(input, region_best_[rs]) >= config_.room_min_gain;
  };
  // The last step's focus while it is still started (measured: without this the agent turned back and forth
  // at a door between two rooms and stalled on 2-3% of the d1 tuning maps); else the agent's own room while
  // its best goal scores at least room_factor of the best; else (from a hub, a
  // door or a finished room) the best-scoring started room within room_radius steps, however low its score:
  // the exp discount makes a room 13 steps back worth nearly nothing against the goals ahead, and leaving it
  // for the end is the walk back the greedy rule takes.
  if (focus_cell_ >= 0 && static_cast<std::size_t>(focus_cell_) < cells) {
    const int kept = region_[static_cast<std::size_t>(focus_cell_)];
    if (kept >= 0 && started(kept)) {
      focus_cell_ = region_best_[static_cast<std::size_t>(kept)];
      return kept;
    }
  }
  focus_cell_ = -1;
  const int own = region_[static_cast<std::size_t>(input.agent.y * w + input.agent.x)];
  if (own >= 0 && region_score_[static_cast<std::size_t>(own)] >= config_.room_factor * best_score && started(own)) {
    focus_cell_ = region_best_[static_cast<std::size_t>(own)];
    return own;
  }
  int focus = -1;
  for (std::size_t r = 0; r < regions; ++r) {
    if (static_cast<int>(r) == own || region_near_[r] > config_.room_radius || region_best_[r] < 0) continue;
    if (focus >= 0 && region_score_[r] <= region_score_[static_cast<std::size_t>(focus)]) continue;
    if (started(static_cast<int>(r))) focus = static_cast<int>(r);
  }
  if (focus >= 0) focus_cell_ = region_best_[static_cast<std::size_t>(focus)];
  return focus;
}

void FrontierPlanner::build_clusters(const sim::KnowledgeMap& k, int max_cells) {
  const int w = k.width();
  const int h = k.height();
  cluster_of_.assign(static_cast<std::size_t>(w * h), -1);
  clusters_.clear();
  auto at = [&](int i) -> int& { return cluster_of_[static_cast<std::size_t>(i)]; };
  // Frontier clusters: grown breadth-first over 8-connected reachable frontier cells, seeds in row-major
  // order, each stopping at max_cells cells. The clusters depend on the map only, not on where the agent
  // stands, so they stay the same while the agent walks through known cells.
  const auto max_size = static_cast<std::size_t>(max_cells);
  for (int seed = 0; seed < w * h; ++seed) {
    if (at(seed) != -1 || field_.distance(seed) == DistanceField::kUnreachable || !is_frontier(k, seed % w, seed / w))
      continue;
    const int id = static_cast<int>(clusters_.size());
    clusters_.emplace_back();
    std::vector<int>& members = clusters_.back();
    queue_.assign(1, seed);
    at(seed) = id;
    std::size_t head = 0;
    for (; head < queue_.size() && members.size() < max_size; ++head) {
      const int c = queue_[head];
      members.push_back(c);
      const Cell cc{c % w, c / w};
      for (int a = 0; a < kNumMoves; ++a) {
        const Cell n = move_target(cc, a);
        if (n.x < 0 || n.y < 0 || n.x >= w || n.y >= h) continue;
        const int ni = n.y * w + n.x;
        if (at(ni) != -1 || field_.distance(ni) == DistanceField::kUnreachable || !is_frontier(k, n.x, n.y)) continue;
        at(ni) = id;
        queue_.push_back(ni);
      }
    }
    for (; head < queue_.size(); ++head) at(queue_[head]) = -1;  // queued past the size limit: next cluster
  }
  // Unknown cells: flooded 4-connected through unknown space from the frontier, so each belongs to the
  // cluster it is nearest to (ties to the earlier, nearer cluster).
  queue_.clear();
  auto claim_unknown_neighbours = [&](int c, int id) {
    for_each_4_neighbour(c, w, h, [&](int u) {
      if (k.is_unknown(u) && at(u) == -1) {
        at(u) = id;
        queue_.push_back(u);
      }
    });
  };
  for (int id = 0; id < static_cast<int>(clusters_.size()); ++id) {
    for (const int f : clusters_[static_cast<std::size_t>(id)]) claim_unknown_neighbours(f, id);
  }
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int c = queue_[head];
    claim_unknown_neighbours(c, at(c));
  }
}

void FrontierPlanner::order_tour(int n) {
  // Open tour from the agent over tour_nodes_[0..n).
  auto cost = [&](int a, int b) {  // a == -1: the agent
    return a < 0 ? start_edge_[static_cast<std::size_t>(b)] : edge_[static_cast<std::size_t>(a * n + b)];
  };
  std::vector<int>& p = queue_;  // positions 0..n-1 into tour_nodes_
  open_tour(n, cost, p);
  std::vector<int> ordered(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    ordered[static_cast<std::size_t>(i)] = tour_nodes_[static_cast<std::size_t>(p[static_cast<std::size_t>(i)])];
  tour_nodes_ = std::move(ordered);
}

int FrontierPlanner::tour_first_cluster(const PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  build_clusters(k, config_.tour_cluster_size);
  const int clusters = static_cast<int>(clusters_.size());
  gains_.clear();
  if (clusters == 0) return -1;
  // Each candidate's gain per cluster, and each cluster's best gain.
  cluster_gain_.assign(static_cast<std::size_t>(clusters), 0);
  count_.assign(static_cast<std::size_t>(clusters), 0);
  for (const int i : field_.order()) {
    if (field_.distance(i) == 0) continue;
    if (!config_.all_cells && !is_frontier(k, i % k.width(), i / k.width())) continue;
    begin_count(k);
    touched_.clear();
    for (const int c : unknown_in_view(input, i)) {
      const auto cs = static_cast<std::size_t>(c);
      if (stamp_[cs] == stamp_value_) continue;
      stamp_[cs] = stamp_value_;
      const int l = cluster_of_[cs];
      if (l < 0) continue;
      if (count_[static_cast<std::size_t>(l)]++ == 0) touched_.push_back(l);
    }
    for (const int l : touched_) {
      const int g = count_[static_cast<std::size_t>(l)];
      gains_.push_back(ClusterGain{i, l, g});
      cluster_gain_[static_cast<std::size_t>(l)] = std::max(cluster_gain_[static_cast<std::size_t>(l)], g);
      count_[static_cast<std::size_t>(l)] = 0;
    }
  }
  // Tour nodes: clusters worth a visit now; the small ones only when nothing else is left.
  tour_nodes_.clear();
  for (int threshold : {config_.tour_min_gain, 1}) {
    for (int c = 0; c < clusters; ++c) {
      if (cluster_gain_[static_cast<std::size_t>(c)] >= std::max(threshold, 1)) tour_nodes_.push_back(c);
    }
    if (!tour_nodes_.empty()) break;
  }
  const int n = static_cast<int>(tour_nodes_.size());
  if (n == 0) return -1;
  if (n == 1) return tour_nodes_[0];
  // The agent-to-cluster edge is the path length to the cluster's cost-utility best cell (its
  // viewpoint), the cell the agent would head for: a step towards it shortens that edge by exactly one and
  // every other by at most one, so the tour keeps its first cluster from one step to the next. The
  // cluster that holds the previous goal gets kTourHysteresis steps off, so near-ties do not flip.
  constexpr std::int32_t kTourHysteresis = 2;
  start_edge_.assign(static_cast<std::size_t>(n), std::numeric_limits<std::int32_t>::max());
  std::vector<double> best(static_cast<std::size_t>(clusters), -1.0);
  std::vector<std::int32_t> viewpoint_distance(static_cast<std::size_t>(clusters), 0);
  std::vector<bool> holds_previous(static_cast<std::size_t>(clusters), false);
  for (const ClusterGain& g : gains_) {
    const auto c = static_cast<std::size_t>(g.cluster);
    const double sc = score(g.gain, field_.distance(g.cell));
    if (sc > best[c]) {
      best[c] = sc;
      viewpoint_distance[c] = field_.distance(g.cell);
    }
    if (g.cell == previous_goal_) holds_previous[c] = true;
  }
  for (int a = 0; a < n; ++a) {
    const auto c = static_cast<std::size_t>(tour_nodes_[static_cast<std::size_t>(a)]);
    start_edge_[static_cast<std::size_t>(a)] =
        std::max<std::int32_t>(0, viewpoint_distance[c] - (holds_previous[c] ? kTourHysteresis : 0));
  }
  cluster_fields_and_edges(tour_nodes_);
  order_tour(n);
  return tour_nodes_[0];
}

void FrontierPlanner::begin_tour_to_go(const sim::KnowledgeMap& k, Cell agent) {
  if (stops_version_ == knowledge_version_ && stops_agent_ >= 0 &&
      field_.distance(stops_agent_) != DistanceField::kUnreachable)
    return;
  stops_version_ = knowledge_version_;
  stops_agent_ = agent.y * k.width() + agent.x;
  build_clusters(k, config_.tour_weight_cluster_size);
  const int clusters = static_cast<int>(clusters_.size());
  std::vector<int>& cells = count_;  // per cluster: its unknown cells
  cells.assign(static_cast<std::size_t>(clusters), 0);
  for (std::size_t c = 0; c < cluster_of_.size(); ++c) {
    if (cluster_of_[c] >= 0 && k.is_unknown(static_cast<int>(c))) ++cells[static_cast<std::size_t>(cluster_of_[c])];
  }
  cluster_stop_.assign(static_cast<std::size_t>(clusters), -1);
  tour_stops_.clear();
  stop_cells_.clear();
  for (int c = 0; c < clusters; ++c) {
    if (cells[static_cast<std::size_t>(c)] < config_.tour_weight_min_cells) continue;
    cluster_stop_[static_cast<std::size_t>(c)] = static_cast<int>(tour_stops_.size());
    tour_stops_.push_back(c);
    stop_cells_.push_back(cells[static_cast<std::size_t>(c)]);
  }
  // (Unreachable stop pairs cannot occur: every cluster is made of reachable cells.)
  cluster_fields_and_edges(tour_stops_);
}

void FrontierPlanner::cluster_fields_and_edges(const std::vector<int>& nodes) {
  const auto n = nodes.size();
  if (cluster_field_.size() < n) cluster_field_.resize(n);
  for (std::size_t a = 0; a < n; ++a)
    cluster_field_[a].compute_multi(moves_, clusters_[static_cast<std::size_t>(nodes[a])]);
  edge_.assign(n * n, std::numeric_limits<std::int32_t>::max());
  for (std::size_t a = 0; a < n; ++a) {
    const DistanceField& fa = cluster_field_[a];
    for (std::size_t b = 0; b < n; ++b) {
      std::int32_t& e = edge_[a * n + b];  // a node to itself: 0, its own cells are the sources
      for (const int f : clusters_[static_cast<std::size_t>(nodes[b])]) {
        const std::int32_t d = fa.distance(f);
        if (d >= 0) e = std::min(e, d);
      }
    }
  }
}

std::int64_t FrontierPlanner::tour_to_go(int goal) {
  const int n = static_cast<int>(tour_stops_.size());
  stop_covered_.assign(static_cast<std::size_t>(n), 0);
  for (const int c : virtual_cells_) {
    const int cluster = cluster_of_[static_cast<std::size_t>(c)];
    if (cluster < 0) continue;
    const int stop = cluster_stop_[static_cast<std::size_t>(cluster)];
    if (stop >= 0) ++stop_covered_[static_cast<std::size_t>(stop)];
  }
  std::vector<int>& left = queue_;  // the stops the path to goal leaves
  left.clear();
  for (int a = 0; a < n; ++a) {
    if (2 * stop_covered_[static_cast<std::size_t>(a)] < stop_cells_[static_cast<std::size_t>(a)]) left.push_back(a);
  }
  auto cost = [&](int a, int b) -> std::int32_t {
    if (a < 0) {
      const std::int32_t d = cluster_field_[static_cast<std::size_t>(left[static_cast<std::size_t>(b)])].distance(goal);
      return d < 0 ? std::numeric_limits<std::int16_t>::max() : d;
    }
    return edge_[static_cast<std::size_t>(left[static_cast<std::size_t>(a)] * n + left[static_cast<std::size_t>(b)])];
  };
  return open_tour(static_cast<int>(left.size()), cost, stop_order_);
}

void FrontierPlanner::set_cost_weights(double lambda, double end_lambda) {
  if (!(lambda >= 0.0)) throw std::invalid_argument(fmt::format("frontier: lambda {} must be >= 0", lambda));
  if (std::isnan(end_lambda))
    throw std::invalid_argument("frontier: end_lambda is NaN (negative turns the end game off)");
  config_.lambda = lambda;
  config_.end_lambda = end_lambda;
}

std::vector<int> FrontierPlanner::ranked_goals(const PlannerInput& input, int count) {
  reset();
  ranking_count_ = static_cast<std::size_t>(std::max(count, 0));
  (void)act(input);
  ranking_count_ = 0;
  return ranking_;
}

void FrontierPlanner::rank_candidates(int best, std::size_t path_top) {
  ranking_.clear();
  if (best < 0) return;
  ranking_.push_back(best);
  // Groups in the order of the rules that scored them last, each best first; a cell is listed once.
  auto append = [&](std::vector<Candidate>::iterator first, std::vector<Candidate>::iterator last) {
    std::sort(first, last, [](const Candidate& a, const Candidate& b) {
      return a.score > b.score || (a.score == b.score && a.cell < b.cell);
    });
    for (auto it = first; it != last && ranking_.size() < ranking_count_; ++it) {
      if (std::find(ranking_.begin(), ranking_.end(), it->cell) == ranking_.end()) ranking_.push_back(it->cell);
    }
  };
  append(lookahead_scores_.begin(), lookahead_scores_.end());
  const auto split = candidates_.begin() + static_cast<std::ptrdiff_t>(std::min(path_top, candidates_.size()));
  append(candidates_.begin(), split);
  append(split, candidates_.end());
  if (ranking_.size() > ranking_count_) ranking_.resize(ranking_count_);
}

std::optional<int> FrontierPlanner::act(const PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  moves_.compute(k);  // every search of this step runs on it
  field_.compute(moves_, input.agent);
  begin_view(input);
  pocket_pass_ = PocketPass::kOff;
  lambda_ = config_.end_lambda >= 0.0 && k.exposure() >= config_.end_exposure ? config_.end_lambda : config_.lambda;
  // The tour always commits: re-choosing its first cluster every step flipped between two clusters on
  // some tuning maps (measured: 1-3 of 20 d1 maps stalled), as FUEL re-plans at a reached viewpoint.
  const bool commit = config_.commit || (config_.mode == FrontierMode::kCostUtility && config_.tour_cluster_size > 0);
  if (commit && previous_goal_ >= 0 && field_.distance(previous_goal_) > 0 && cell_utility(input, previous_goal_) > 0) {
    return field_.first_action_towards(k, Cell{previous_goal_ % k.width(), previous_goal_ / k.width()});
  }
  int best = -1;
  candidates_.clear();
  // Which rule chose `best` (for the hysteresis), and the candidates the lookahead drew second goals from.
  enum class Stage { kCells, kPathGain, kLookahead };
  Stage final_stage = Stage::kCells;
  std::size_t final_pool = 0;
  std::size_t path_top = 0;      // candidates_[0..path_top) hold path-gain scores (the ranking's second group)
  std::int64_t tour_least = -1;  // tour weight: the least tour cost of this step's path-gain goals (-1: unpriced)
  lookahead_scores_.clear();
  double best_score = -std::numeric_limits<double>::infinity();
  const int first_cluster =
      config_.mode == FrontierMode::kCostUtility && config_.tour_cluster_size > 0 ? tour_first_cluster(input) : -1;
  if (first_cluster >= 0) {
    // Goal: the best cell for the tour's first cluster, scored by that cluster's cells (gains_ holds the
    // candidates in order of distance, so ties favour the nearer cell).
    for (const ClusterGain& g : gains_) {
      if (g.cluster != first_cluster) continue;
      const double s = score(g.gain, field_.distance(g.cell));
      candidates_.push_back(Candidate{s, g.cell});
      if (s > best_score || (s == best_score && g.cell == previous_goal_)) {
        best = g.cell;
        best_score = s;
      }
    }
  }
  const bool pockets = config_.pocket_bonus > 0.0 && config_.mode == FrontierMode::kCostUtility && first_cluster < 0;
  const bool returns = config_.return_weight > 0.0 && config_.mode == FrontierMode::kCostUtility && first_cluster < 0;
  pocket_cells_.clear();
  if (pockets || returns) begin_pockets(k);
  for (const int i : field_.order()) {
    if (first_cluster >= 0) break;  // increasing distance: ties already favour the nearer cell
    // The agent's own cell is never a goal (after sensing it cannot be a frontier anyway, but a
    // predicted map may leave it so).
    if (field_.distance(i) == 0) continue;
    const bool frontier = is_frontier(k, i % k.width(), i / k.width());
    if (!frontier && !(config_.all_cells && config_.mode == FrontierMode::kCostUtility)) continue;
    if (config_.mode == FrontierMode::kNearest) {
      best = i;
      break;
    }
    const int u = cell_utility(input, i);
    if (u == 0) continue;
    const double s = score(u, field_.distance(i));
    candidates_.push_back(Candidate{s, i});
    if (s > best_score || (s == best_score && i == previous_goal_)) {
      best = i;
      best_score = s;
    }
  }
  if (returns) {
    for (const int c : recorded_) {
      if (far_[static_cast<std::size_t>(c)] <= config_.pocket_radius) pocket_cells_.push_back(c);
    }
    if (!pocket_cells_.empty()) {
      viewpoints_.clear();
      for (const int c : pocket_cells_) viewpoints_.push_back(near_cell_[static_cast<std::size_t>(c)]);
      pocket_field_.compute_multi(moves_, viewpoints_);
    }
  }
  pocket_pass_ = PocketPass::kOff;
  if (pockets) {
    // Every viewpoint of a pocket cell is within pocket_radius steps, so only the candidates that near can
    // see one: re-score them with their pocket cells weighted.
    pocket_pass_ = PocketPass::kCount;
    best = -1;
    best_score = -std::numeric_limits<double>::infinity();
    for (Candidate& c : candidates_) {
      const std::int32_t d = field_.distance(c.cell);
      if (d <= config_.pocket_radius) {
        begin_count(k);
        c.score = score(weighted(count_from(input, c.cell)), d);
      }
      if (c.score > best_score || (c.score == best_score && c.cell == previous_goal_)) {
        best = c.cell;
        best_score = c.score;
      }
    }
  }
  if (config_.room_factor > 0.0 && config_.mode == FrontierMode::kCostUtility && first_cluster < 0 && best >= 0) {
    // Rooms: keep the goals to the started room (and the door cells beside it) while it is worth finishing.
    const int focus = focus_room(input, best_score);
    if (focus >= 0) {
      const int w = k.width();
      auto in_focus = [&](int c) {
        if (region_[static_cast<std::size_t>(c)] == focus) return true;
        if (door_[static_cast<std::size_t>(c)] == 0) return false;
        const int x = c % w;
        const int y = c / w;
        return (x > 0 && region_[static_cast<std::size_t>(c - 1)] == focus) ||
               (x + 1 < w && region_[static_cast<std::size_t>(c + 1)] == focus) ||
               (y > 0 && region_[static_cast<std::size_t>(c - w)] == focus) ||
               (y + 1 < k.height() && region_[static_cast<std::size_t>(c + w)] == focus);
      };
      std::erase_if(candidates_, [&](const Candidate& c) { return !in_focus(c.cell); });
      best = -1;
      best_score = -std::numeric_limits<double>::infinity();
      for (const Candidate& c : candidates_) {
        if (c.score > best_score || (c.score == best_score && c.cell == previous_goal_)) {
          best = c.cell;
          best_score = c.score;
        }
      }
    }
  }
  if (config_.path_gain_top_k > 0 && candidates_.size() > 1) {
    // Re-rank the best few by what the whole path would expose, not just its end cell.
    const auto k_top = std::min<std::size_t>(static_cast<std::size_t>(config_.path_gain_top_k), candidates_.size());
    std::partial_sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(k_top), candidates_.end(),
                      [](const Candidate& a, const Candidate& b) {
                        return a.score > b.score || (a.score == b.score && a.cell < b.cell);
                      });
    best_score = -std::numeric_limits<double>::infinity();
    path_gains_.assign(k_top, 0.0);
    const bool priced = prices_tour();
    if (priced) begin_tour_to_go(k, input.agent);
    tour_costs_.clear();
    for (std::size_t c = 0; c < k_top; ++c) {
      const int i = candidates_[c].cell;
      candidates_[c].score = path_score(input, i, &path_gains_[c]);
      // path_score left the cells of the path to i in virtual_cells_ (collect_virtual_ is on when priced).
      if (priced) tour_costs_.push_back(field_.distance(i) + tour_to_go(i));
    }
    if (priced) {
      tour_least = *std::min_element(tour_costs_.begin(), tour_costs_.end());
      for (std::size_t c = 0; c < k_top; ++c) {
        candidates_[c].factor = std::exp(-config_.tour_weight * static_cast<double>(tour_costs_[c] - tour_least));
        candidates_[c].score *= candidates_[c].factor;
      }
    }
    for (std::size_t c = 0; c < k_top; ++c) {
      const int i = candidates_[c].cell;
      const double s = candidates_[c].score;
      if (s > best_score || (s == best_score && i == previous_goal_)) {
        best = i;
        best_score = s;
      }
    }
    final_stage = Stage::kPathGain;
    path_top = k_top;
    if (config_.lookahead_top_k > 0 && k_top > 1) {
      // Two-step lookahead: the best few first goals (by path score) plus the best second goal after each,
      // the second's cost counted from the agent through the first.
      std::vector<Candidate> firsts(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(k_top));
      const auto l_top = std::min<std::size_t>(static_cast<std::size_t>(config_.lookahead_top_k), k_top);
      std::partial_sort(firsts.begin(), firsts.begin() + static_cast<std::ptrdiff_t>(l_top), firsts.end(),
                        [](const Candidate& a, const Candidate& b) {
                          return a.score > b.score || (a.score == b.score && a.cell < b.cell);
                        });
      best_score = -std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < l_top; ++c) {
        const int i = firsts[c].cell;
        // The tour weight's factor prices the pair: the second goal comes after the first's detour too.
        const double s =
            firsts[c].score + firsts[c].factor * config_.lookahead_weight * second_goal_score(input, i, k_top);
        lookahead_scores_.push_back(Candidate{s, i});
        if (s > best_score || (s == best_score && i == previous_goal_)) {
          best = i;
          best_score = s;
        }
      }
      final_stage = Stage::kLookahead;
      final_pool = k_top;
    }
  }
  bool finishing = false;
  if (config_.finish_target > 0.0 && path_top > 0) {
    // The end: the nearest goal whose path would expose every cell still needed (its path score breaks ties).
    const double needed = std::ceil(config_.finish_target * k.building_cells() - 1e-9) - k.exposed_cells();
    int finisher = -1;
    double finisher_score = 0.0;
    for (std::size_t c = 0; c < path_top && needed > 0.0; ++c) {
      if (path_gains_[c] < needed) continue;
      const int i = candidates_[c].cell;
      if (finisher < 0 || field_.distance(i) < field_.distance(finisher) ||
          (field_.distance(i) == field_.distance(finisher) && candidates_[c].score > finisher_score)) {
        finisher = i;
        finisher_score = candidates_[c].score;
      }
    }
    if (finisher >= 0) {
      best = finisher;
      finishing = true;
    }
  }
  if (!finishing && config_.switch_margin > 0.0 && config_.mode == FrontierMode::kCostUtility && first_cluster < 0 &&
      best >= 0 && previous_goal_ >= 0 && previous_goal_ != best && field_.distance(previous_goal_) > 0) {
    // Hysteresis: the previous goal, scored by the same rule as the winner, stays the goal unless the
    // winner beats it by switch_margin (relative).
    const int p = previous_goal_;
    const int u = cell_utility(input, p);
    if (u > 0) {
      double s = 0.0;
      if (final_stage == Stage::kCells) {
        s = score(weighted(u), field_.distance(p));
      } else {
        s = path_score(input, p);
        // Priced as the winner was: path_score left the path's cells in virtual_cells_ for the tour.
        const double factor =
            tour_least < 0
                ? 1.0
                : std::exp(-config_.tour_weight * static_cast<double>(field_.distance(p) + tour_to_go(p) - tour_least));
        s *= factor;
        if (final_stage == Stage::kLookahead) {
          s += factor * config_.lookahead_weight * second_goal_score(input, p, final_pool);
        }
      }
      if (best_score - s <= config_.switch_margin * std::abs(s)) best = p;
    }
  }
  pocket_pass_ = PocketPass::kOff;
  previous_goal_ = best;
  if (ranking_count_ > 0) rank_candidates(best, path_top);
  if (best < 0) return std::nullopt;
  return field_.first_action_towards(k, Cell{best % k.width(), best / k.width()});
}

}  // namespace surveyor::planning
