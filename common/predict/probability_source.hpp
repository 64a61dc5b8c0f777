#pragma once
// Where frontier+pred (predicted_planner.hpp) gets P(obstacle) from: a local copy of the network
// (LocalProbabilitySource, here) or the surveyor-predictor service over DDS (predictor_service/
// service_source.hpp). A source may have no answer for a step (the service is down or late); the planner
// then plans that step on the observation alone and counts it (PredictionUse::unpredicted_moves).
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/predict/predictor.hpp"

namespace surveyor::predict {

class ProbabilitySource {
 public:
  ProbabilitySource() = default;
  ProbabilitySource(const ProbabilitySource&) = delete;
  ProbabilitySource& operator=(const ProbabilitySource&) = delete;
  virtual ~ProbabilitySource() = default;
  // P(obstacle) per cell [height * width] of a map of observation codes, or nullopt when no prediction is
  // available for it now. Throws std::invalid_argument on a malformed map.
  [[nodiscard]] virtual std::optional<std::vector<float>> probabilities(std::span<const std::uint8_t> cells, int width,
                                                                        int height) = 0;
};

// The network in this process (one per thread: a Predictor is not thread-safe). Always answers.
class LocalProbabilitySource final : public ProbabilitySource {
 public:
  // Throws std::invalid_argument for a null predictor.
  explicit LocalProbabilitySource(std::shared_ptr<Predictor> predictor);
  [[nodiscard]] std::optional<std::vector<float>> probabilities(std::span<const std::uint8_t> cells, int width,
                                                                int height) override;

 private:
  std::shared_ptr<Predictor> predictor_;
};

// What the sources and planners of one evaluation did, summed over its threads (each adds under the lock).
struct PredictionUseCounts {
  std::int64_t requests = 0;            // predictions asked of a service
  std::int64_t answered = 0;            // of them answered with probabilities
  std::int64_t timeouts = 0;            // of them not answered in time (no service, a late or lost reply)
  std::int64_t errors = 0;              // of them answered with an error status (overloaded, internal error)
  std::int64_t skipped = 0;             // predictions not asked: the source was backing off after a failure
  std::int64_t moves = 0;               // planner moves
  std::int64_t unpredicted_moves = 0;   // of them planned on the observation alone (no prediction available)
  std::uint64_t min_model_version = 0;  // of the answers (0: none)
  std::uint64_t max_model_version = 0;
};

class PredictionUse {
 public:
  void add(const PredictionUseCounts& delta);
  [[nodiscard]] PredictionUseCounts counts() const;

 private:
  mutable std::mutex mutex_;
  PredictionUseCounts counts_;
};

}  // namespace surveyor::predict
