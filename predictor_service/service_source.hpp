#pragma once
// frontier+pred's probabilities from a surveyor-predictor service (predict::ProbabilitySource over a
// PredictorClient): `surveyor eval --planner frontier+pred --predictor-service` (docs/PREDICTOR.md, "Planning
// through the service").
//
// Each probabilities() call is one request. A request that gets no answer (no service in the run, a reply
// later than the timeout, an overloaded or failing service) returns nullopt, so the planner plans that step
// without prediction; the source then does not ask again for `retry_after` (it returns nullopt at once,
// counted as skipped), so a run with the service down costs one timeout per retry_after, not one per step.
// The first failure after an answer (or the first ever) logs a warning with the reason, and the first answer
// after a failure logs that prediction is back. A PREDICT_BAD_REQUEST reply throws std::invalid_argument (a
// bug in the caller's map, not an outage). Counts go to the shared PredictionUse. One source per thread.
#include <chrono>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/predict/probability_source.hpp"
#include "predictor_service/predictor_client.hpp"

namespace surveyor::predictor_service {

class ServiceProbabilitySource final : public predict::ProbabilitySource {
 public:
  // Joins the run (PredictorClient's constructor; throws std::invalid_argument for a bad run or timeout).
  ServiceProbabilitySource(ClientOptions client, std::chrono::milliseconds retry_after,
                           std::shared_ptr<predict::PredictionUse> use);
  [[nodiscard]] std::optional<std::vector<float>> probabilities(std::span<const std::uint8_t> cells, int width,
                                                                int height) override;

 private:
  PredictorClient client_;
  std::chrono::milliseconds retry_after_;
  std::shared_ptr<predict::PredictionUse> use_;
  std::chrono::steady_clock::time_point retry_at_{};
  bool answered_before_ = false;
  bool failing_ = false;
};

}  // namespace surveyor::predictor_service
