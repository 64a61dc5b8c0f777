#pragma once
// The paper's synthesised map of the agent's knowledge, kept up to date along an episode, and the map a
// planner or a policy with prediction plans on. Shared by the "+pred" planners of `surveyor eval`
// (predicted_planner.hpp) and the training envs of ppo+pred (rl::VecEnv), so a policy trained with
// prediction in the loop sees in evaluation exactly what it saw in training.
//
// When the predictor runs: whenever at least `predict_every_cells` building cells were revealed since its
// last run (1: every time the observation changed; a step that reveals nothing leaves the network's input
// and so its output unchanged). Between runs the synthesised map is the last prediction with the current
// observation overlaid. When the synthesizer has no answer (the predictor service is down or late), the
// synthesised map is the observation itself and the next change asks again; a move planned on it counts as
// unpredicted (count_move).
//
// Safety (planning_map). Moves are judged on the true map, and a predicted free cell may be a wall, so no
// move may depend on a prediction: the agent's 8 neighbours keep their observed value in the planning map
// (an unobserved neighbour stays unknown, so it is neither walkable nor a corner a diagonal may cut). The
// first step of every path on it therefore runs over observed free cells and cannot collide. (With the
// paper's 16-ray sensor all 8 neighbours are observed after every sweep; it matters for sparser sensors.)
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "common/grid/map.hpp"
#include "common/predict/probability_source.hpp"
#include "common/predict/threshold.hpp"
#include "common/sim/knowledge.hpp"

namespace surveyor::predict {

class SynthesizedView {
 public:
  // The synthesised map of an observation (cells, width, height), or nullopt when there is no prediction
  // for it: Predictor::synthesize, the thresholded probabilities of a ProbabilitySource, or a fake in tests.
  using Synthesizer = std::function<std::optional<std::vector<std::uint8_t>>(std::span<const std::uint8_t>, int, int)>;

  // Throws std::invalid_argument for an empty synthesizer or predict_every_cells < 1 (`who` names the caller).
  SynthesizedView(Synthesizer synthesizer, int predict_every_cells, const char* who = "prediction");

  // Forgets the running episode's prediction (a new episode).
  void reset();
  // The synthesised map of `knowledge`: [height * width] cell codes (free 0, unknown 15, obstacle 30), every
  // observed cell as observed. Valid until the next call or reset(). Throws std::runtime_error when the
  // synthesizer returns a map of another size.
  [[nodiscard]] std::span<const std::uint8_t> synthesized(const sim::KnowledgeMap& knowledge);
  // The unknown cells of `knowledge` that its synthesised map decides are obstacles, nonzero, [height * width]:
  // the view blockers of frontier+prior (planning::PlannerInput::view_blockers). Valid until the next call
  // or reset().
  [[nodiscard]] std::span<const std::uint8_t> obstacle_blockers(const sim::KnowledgeMap& knowledge);
  // The knowledge to plan on at `agent`: the synthesised map, except that the agent's unobserved neighbours
  // stay unknown (Safety, above). Valid until the next call.
  [[nodiscard]] const sim::KnowledgeMap& planning_map(const sim::KnowledgeMap& knowledge, Cell agent);

  // Counts a move planned on the current synthesised map: unpredicted_moves() when that map is the observation
  // alone (the synthesizer had no answer for it), and the move in `use` when given.
  void count_move(PredictionUse* use);
  // Moves counted while the synthesised map was the observation alone, since construction.
  [[nodiscard]] std::int64_t unpredicted_moves() const { return unpredicted_moves_; }
  // Predictor runs that answered and their wall time, since construction.
  [[nodiscard]] std::int64_t predictions() const { return predictions_; }
  [[nodiscard]] double prediction_seconds() const { return prediction_seconds_; }
  // Predicted cells next to the agent that planning_map left unknown, since construction.
  [[nodiscard]] std::int64_t masked_neighbours() const { return masked_neighbours_; }

 private:
  Synthesizer synthesizer_;
  int predict_every_cells_;
  std::vector<std::uint8_t> synthesized_;
  std::vector<std::uint8_t> blockers_;
  const std::uint8_t* cached_for_ = nullptr;  // knowledge the synthesis is of (values(), exposed_cells())
  int cached_exposed_ = -1;
  int predicted_exposed_ = -1;  // exposed_cells() at the last predictor run (-1: none, or it had no answer)
  bool unpredicted_ = false;
  Map open_;  // all-building, all-free map of the current size (to build the planning map)
  sim::KnowledgeMap plan_;
  std::int64_t predictions_ = 0;
  std::int64_t unpredicted_moves_ = 0;
  double prediction_seconds_ = 0.0;
  std::int64_t masked_neighbours_ = 0;
};

// The synthesizer of `source`'s probabilities thresholded with `thresholds` and overlaid with the
// observation; nullopt where the source has no answer. Throws std::invalid_argument naming `who` for a null
// source or invalid thresholds.
[[nodiscard]] SynthesizedView::Synthesizer thresholded(std::shared_ptr<ProbabilitySource> source,
                                                       const Thresholds& thresholds, const char* who);

}  // namespace surveyor::predict
