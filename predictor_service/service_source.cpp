#include "predictor_service/service_source.hpp"

#include <stdexcept>
#include <utility>

#include <spdlog/spdlog.h>

namespace surveyor::predictor_service {

ServiceProbabilitySource::ServiceProbabilitySource(ClientOptions client, std::chrono::milliseconds retry_after,
                                                   std::shared_ptr<predict::PredictionUse> use)
    : client_(std::move(client)), retry_after_(retry_after), use_(std::move(use)) {
  if (retry_after_.count() < 0) throw std::invalid_argument("ServiceProbabilitySource: retry_after must be >= 0");
  if (!use_) use_ = std::make_shared<predict::PredictionUse>();
}

std::optional<std::vector<float>> ServiceProbabilitySource::probabilities(std::span<const std::uint8_t> cells,
                                                                          int width, int height) {
  const auto now = std::chrono::steady_clock::now();
  if (failing_ && now < retry_at_) {
    use_->add({.skipped = 1});
    return std::nullopt;
  }
  const std::uint64_t timeouts_before = client_.timeouts();
  std::optional<std::vector<float>> p = client_.try_predict(cells, width, height);  // throws on a bad request
  predict::PredictionUseCounts d{.requests = 1};
  if (p) {
    d.answered = 1;
    d.min_model_version = d.max_model_version = client_.model_version();
    use_->add(d);
    if (failing_) {
      spdlog::info("frontier+pred: surveyor-predictor answers again (model v{}): planning with prediction",
                   client_.model_version());
    }
    failing_ = false;
    answered_before_ = true;
    return p;
  }
  const bool timed_out = client_.timeouts() > timeouts_before;
  d.timeouts = timed_out ? 1 : 0;
  d.errors = timed_out ? 0 : 1;
  use_->add(d);
  if (!failing_) {
    spdlog::warn("frontier+pred: {}{}: planning WITHOUT prediction until it answers (asking again every {} ms)",
                 answered_before_ ? "surveyor-predictor stopped answering: " : "", client_.last_error(),
                 retry_after_.count());
  }
  failing_ = true;
  retry_at_ = std::chrono::steady_clock::now() + retry_after_;
  return std::nullopt;
}

}  // namespace surveyor::predictor_service
