#include "learner/metrics_log.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace surveyor::learner {

void EpisodeWindow::add(const rl::EpisodeStats& e) {
  episodes_.push_back(e);
  ++total_;
  if (episodes_.size() > capacity_) episodes_.pop_front();
}

double EpisodeWindow::mean_return() const {
  double s = 0.0;
  for (const auto& e : episodes_) s += e.episode_return;
  return episodes_.empty() ? std::nan("") : s / static_cast<double>(episodes_.size());
}

double EpisodeWindow::success_rate() const {
  double s = 0.0;
  for (const auto& e : episodes_) s += e.success ? 1.0 : 0.0;
  return episodes_.empty() ? std::nan("") : s / static_cast<double>(episodes_.size());
}

double EpisodeWindow::mean_length() const {
  double s = 0.0;
  for (const auto& e : episodes_) s += e.length;
  return episodes_.empty() ? std::nan("") : s / static_cast<double>(episodes_.size());
}

double EpisodeWindow::mean_success_length() const {
  double s = 0.0;
  int n = 0;
  for (const auto& e : episodes_) {
    if (e.success) {
      s += e.length;
      ++n;
    }
  }
  return n == 0 ? std::nan("") : s / n;
}

double EpisodeWindow::mean_final_exposure() const {
  double s = 0.0;
  for (const auto& e : episodes_) s += e.final_exposure;
  return episodes_.empty() ? std::nan("") : s / static_cast<double>(episodes_.size());
}

MetricsLog::MetricsLog(const std::filesystem::path& path) : path_(path), out_(path, std::ios::app) {
  if (!out_) throw std::runtime_error(fmt::format("{}: cannot open the metrics file for appending", path.string()));
}

void MetricsLog::write(std::int64_t update, std::int64_t env_steps, const UpdateMetrics& m, const EpisodeWindow& w,
                       double sps) {
  // JSON has no NaN: metrics without data yet are written as null.
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  nlohmann::json j{{"update", update},
                   {"global_step", env_steps},
                   {"charts/SPS", sps},
                   {"charts/learning_rate", m.learning_rate},
                   {"charts/episodic_return", num(w.mean_return())},
                   {"charts/episodic_length", num(w.mean_length())},
                   {"charts/success_rate", num(w.success_rate())},
                   {"charts/steps_to_target", num(w.mean_success_length())},
                   {"charts/final_exposure", num(w.mean_final_exposure())},
                   {"charts/episodes", w.total()},
                   {"losses/explained_variance", num(m.explained_variance)},
                   {"losses/grad_norm", m.grad_norm},
                   {"losses/prior_kl", m.prior_kl}};
  for (const auto& [name, value] : m.loss.named()) j[name] = value;
  out_ << j.dump() << '\n';
  out_.flush();  // a crash loses at most the record being written
  if (!out_) throw std::runtime_error(fmt::format("{}: write failed", path_.string()));
}

}  // namespace surveyor::learner
