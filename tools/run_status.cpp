#include "tools/run_status.hpp"

#include <cmath>

#include <fmt/format.h>

namespace surveyor::tools {

double eta_seconds(const wire::LearnerStatus& s, std::uint64_t) {
  if (s.total_updates == 0 || s.update == 0 || !(s.steps_per_second > 0.0F)) return std::nan("");
  const double steps_per_update = static_cast<double>(s.env_steps) / static_cast<double>(s.update);
  const double left = static_cast<double>(s.total_updates - std::min(s.update, s.total_updates)) * steps_per_update;
  return left / s.steps_per_second;
}

std::string format_status(const wire::LearnerStatus& s) {
  const double eta = eta_seconds(s);
  return fmt::format(
      "update {}/{}  env steps {}  {:.0f} steps/s  actors {}  lag {:.2f} [{:.0f}, {:.0f}]  chunks {} dropped {} "
      "rejected {}  "
      "episodes {}  return {:.2f}  success {:.1f}%  kl {:.4f}  clip {:.3f}  ev {:.2f}  eta {}",
      s.update, s.total_updates, s.env_steps, s.steps_per_second, s.actors_alive, s.policy_lag_mean, s.policy_lag_min,
      s.policy_lag_max, s.chunks_accepted, s.chunks_dropped, s.chunks_rejected, s.episodes, s.episode_return_mean,
      100.0 * s.success_rate, s.approx_kl, s.clipfrac, s.explained_variance,
      std::isfinite(eta) ? fmt::format("{:.0f}s", eta) : "?");
}

nlohmann::json status_json(const wire::LearnerStatus& s) {
  return {{"run", s.run},
          {"update", s.update},
          {"total_updates", s.total_updates},
          {"env_steps", s.env_steps},
          {"policy_version", s.policy_version},
          {"losses/policy_loss", s.policy_loss},
          {"losses/value_loss", s.value_loss},
          {"losses/entropy", s.entropy},
          {"losses/approx_kl", s.approx_kl},
          {"losses/clipfrac", s.clipfrac},
          {"losses/explained_variance", s.explained_variance},
          {"charts/SPS", s.steps_per_second},
          {"charts/episodic_return", s.episode_return_mean},
          {"charts/success_rate", s.success_rate},
          {"policy_lag/min", s.policy_lag_min},
          {"policy_lag/mean", s.policy_lag_mean},
          {"policy_lag/max", s.policy_lag_max},
          {"actors_alive", s.actors_alive},
          {"chunks/accepted", s.chunks_accepted},
          {"chunks/dropped", s.chunks_dropped},
          {"chunks/rejected", s.chunks_rejected},
          {"episodes", s.episodes}};
}

RunStatusReader::RunStatusReader(const dds::Participant& participant, const std::string& run)
    : scope_(participant, run), learner_(scope_, dds::status_qos()), actors_reader_(scope_, dds::status_qos()) {}

std::vector<wire::LearnerStatus> RunStatusReader::poll() {
  std::vector<wire::LearnerStatus> out = learner_.take_all();
  if (!out.empty()) last_heard_ = std::chrono::steady_clock::now();
  for (auto& a : actors_reader_.take_all()) actors_[a.actor_id] = std::move(a);
  return out;
}

bool RunStatusReader::learner_heard(std::chrono::seconds within) const {
  return last_heard_.has_value() && std::chrono::steady_clock::now() - *last_heard_ < within;
}

}  // namespace surveyor::tools
