#include "common/sim/knowledge.hpp"

namespace surveyor::sim {

KnowledgeMap::KnowledgeMap(const Map& truth)
    : width_(truth.width), height_(truth.height), building_cells_(truth.building_cells()) {
  values_.resize(truth.obstacle.size());
  for (std::size_t i = 0; i < values_.size(); ++i) {
    values_[i] = truth.building[i] != 0 ? kUnknownValue : kObstacleValue;
  }
}

}  // namespace surveyor::sim
