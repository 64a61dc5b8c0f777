#include "common/predict/probability_source.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace surveyor::predict {

LocalProbabilitySource::LocalProbabilitySource(std::shared_ptr<Predictor> predictor)
    : predictor_(std::move(predictor)) {
  if (!predictor_) throw std::invalid_argument("LocalProbabilitySource: no predictor");
}

std::optional<std::vector<float>> LocalProbabilitySource::probabilities(std::span<const std::uint8_t> cells, int width,
                                                                        int height) {
  return predictor_->predict(cells, width, height);
}

void PredictionUse::add(const PredictionUseCounts& d) {
  const std::lock_guard lock(mutex_);
  PredictionUseCounts& c = counts_;
  c.requests += d.requests;
  c.answered += d.answered;
  c.timeouts += d.timeouts;
  c.errors += d.errors;
  c.skipped += d.skipped;
  c.moves += d.moves;
  c.unpredicted_moves += d.unpredicted_moves;
  if (d.min_model_version > 0) {
    c.min_model_version =
        c.min_model_version == 0 ? d.min_model_version : std::min(c.min_model_version, d.min_model_version);
  }
  c.max_model_version = std::max(c.max_model_version, d.max_model_version);
}

PredictionUseCounts PredictionUse::counts() const {
  const std::lock_guard lock(mutex_);
  return counts_;
}

}  // namespace surveyor::predict
