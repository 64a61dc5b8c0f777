// surveyor plot-curve: the learning curve of one or more training runs as a PNG, from their metrics.jsonl.
//   surveyor plot-curve --metrics out/runs/ppo_d1_98/metrics.jsonl --label "PPO 98%"
//                       --baseline-steps 318.8 --baseline-label frontier --out docs/figures/ppo_d1_98_curve.png
// Three panels over env steps: success rate (%), final exposure (%) and mean steps to target of successful
// episodes (with the baseline planner's mean as a dashed line). Each curve is a moving average over --smooth
// records.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tools/commands.hpp"

namespace surveyor::tools {
namespace {

struct PlotOptions {
  std::vector<std::string> metrics;
  std::vector<std::string> labels;
  std::vector<double> offsets;  // env steps added to each run's global_step (a run warm-started from another)
  double baseline_steps = std::nan("");
  std::string baseline_label = "frontier";
  std::string out;
  int smooth = 10;
};

struct Series {
  std::string label;
  std::vector<double> steps, success, exposure, length;  // length NaN where no episode succeeded yet
};

Series read_series(const std::string& path, const std::string& label, double offset) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("plot-curve: cannot open {}", path));
  Series s;
  s.label = label;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
      s.steps.push_back(offset + j.at("global_step").get<double>());
      const auto& sr = j.at("charts/success_rate");
      const auto& len = j.at("charts/steps_to_target");
      s.success.push_back(sr.is_number() ? 100.0 * sr.get<double>() : 0.0);
      const auto& fe = j.at("charts/final_exposure");
      s.exposure.push_back(fe.is_number() ? 100.0 * fe.get<double>() : std::nan(""));
      s.length.push_back(len.is_number() ? len.get<double>() : std::nan(""));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("plot-curve: {} line {}: {}", path, n, e.what()));
    }
  }
  if (s.steps.empty()) throw std::runtime_error(fmt::format("plot-curve: {} holds no metrics records", path));
  return s;
}

std::vector<double> moving_average(const std::vector<double>& v, int k) {
  std::vector<double> out(v.size(), std::nan(""));
  for (std::size_t i = 0; i < v.size(); ++i) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t j = i + 1 > static_cast<std::size_t>(k) ? i + 1 - static_cast<std::size_t>(k) : 0; j <= i; ++j) {
      if (std::isfinite(v[j])) {
        sum += v[j];
        ++n;
      }
    }
    if (n > 0) out[i] = sum / n;
  }
  return out;
}

const cv::Scalar kColours[] = {{200, 90, 30}, {40, 40, 200}, {40, 150, 40}, {160, 40, 160}};  // BGR

// An x tick: millions with one decimal once the axis reaches 2M, thousands below (a short run's axis would
// otherwise read 0.0M, 0.0M, ... 0.1M).
std::string step_label(double x, double x_max) {
  return x_max >= 2e6 ? fmt::format("{:.1f}M", x / 1e6) : fmt::format("{:.0f}k", x / 1e3);
}

// One panel: axes, ticks, curves; y range [y0, y1].
enum class Metric { kSuccess, kExposure, kLength };

void panel(cv::Mat& img, cv::Rect area, const std::vector<Series>& series, Metric metric, double x_max, double y0,
           double y1, const std::string& title, double baseline, const std::string& baseline_label) {
  const cv::Scalar black(0, 0, 0), grey(200, 200, 200);
  const int left = area.x + 70, right = area.x + area.width - 20, top = area.y + 30, bottom = area.y + area.height - 45;
  auto px = [&](double x) { return left + static_cast<int>((right - left) * x / x_max); };
  auto py = [&](double y) { return bottom - static_cast<int>((bottom - top) * (y - y0) / (y1 - y0)); };
  cv::putText(img, title, {left, area.y + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, black, 1, cv::LINE_AA);
  for (int t = 0; t <= 5; ++t) {
    const double y = y0 + (y1 - y0) * t / 5.0;
    cv::line(img, {left, py(y)}, {right, py(y)}, grey, 1);
    cv::putText(img, fmt::format("{:.0f}", y), {area.x + 15, py(y) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                cv::LINE_AA);
    const double x = x_max * t / 5.0;
    cv::putText(img, step_label(x, x_max), {px(x) - 15, bottom + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, {left, top}, {right, bottom}, black, 1);
  cv::putText(img, "env steps", {(left + right) / 2 - 35, bottom + 40}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
              cv::LINE_AA);
  if (std::isfinite(baseline)) {
    for (int x = left; x < right; x += 12)
      cv::line(img, {x, py(baseline)}, {std::min(x + 6, right), py(baseline)}, black, 2);
    cv::putText(img, fmt::format("{} {:.1f}", baseline_label, baseline), {right - 170, py(baseline) - 6},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  }
  for (std::size_t s = 0; s < series.size(); ++s) {
    const auto& v = metric == Metric::kLength     ? series[s].length
                    : metric == Metric::kExposure ? series[s].exposure
                                                  : series[s].success;
    const cv::Scalar c = kColours[s % std::size(kColours)];
    for (std::size_t i = 1; i < v.size(); ++i) {
      if (!std::isfinite(v[i - 1]) || !std::isfinite(v[i])) continue;
      const double a = std::clamp(v[i - 1], y0, y1), b = std::clamp(v[i], y0, y1);
      cv::line(img, {px(series[s].steps[i - 1]), py(a)}, {px(series[s].steps[i]), py(b)}, c, 2, cv::LINE_AA);
    }
    if (metric == Metric::kSuccess) {
      cv::putText(img, series[s].label, {left + 10, top + 20 + 18 * static_cast<int>(s)}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  c, 1, cv::LINE_AA);
    }
  }
}

int run_plot(const PlotOptions& o) {
  if (o.metrics.empty()) throw std::invalid_argument("plot-curve: --metrics FILE is required");
  if (o.out.empty()) throw std::invalid_argument("plot-curve: --out FILE.png is required");
  if (!o.labels.empty() && o.labels.size() != o.metrics.size()) {
    throw std::invalid_argument(
        fmt::format("plot-curve: {} --label for {} --metrics", o.labels.size(), o.metrics.size()));
  }
  if (!o.offsets.empty() && o.offsets.size() != o.metrics.size()) {
    throw std::invalid_argument(
        fmt::format("plot-curve: {} --offset for {} --metrics", o.offsets.size(), o.metrics.size()));
  }
  if (o.smooth < 1) throw std::invalid_argument(fmt::format("plot-curve: --smooth {} must be >= 1", o.smooth));
  std::vector<Series> series;
  double x_max = 1.0, len_max = std::isfinite(o.baseline_steps) ? o.baseline_steps : 0.0;
  for (std::size_t i = 0; i < o.metrics.size(); ++i) {
    Series s = read_series(o.metrics[i], o.labels.empty() ? o.metrics[i] : o.labels[i],
                           o.offsets.empty() ? 0.0 : o.offsets[i]);
    s.success = moving_average(s.success, o.smooth);
    s.length = moving_average(s.length, o.smooth);
    s.exposure = moving_average(s.exposure, o.smooth);
    x_max = std::max(x_max, s.steps.back());
    for (double l : s.length) {
      if (std::isfinite(l)) len_max = std::max(len_max, l);
    }
    series.push_back(std::move(s));
  }
  if (len_max <= 0.0) len_max = 400.0;
  cv::Mat img(3 * 330, 900, CV_8UC3, cv::Scalar(255, 255, 255));
  panel(img, {0, 0, 900, 330}, series, Metric::kSuccess, x_max, 0.0, 100.0, "success rate (%), training episodes",
        std::nan(""), "");
  panel(img, {0, 330, 900, 330}, series, Metric::kExposure, x_max, 0.0, 100.0, "final exposure (%), training episodes",
        std::nan(""), "");
  panel(img, {0, 660, 900, 330}, series, Metric::kLength, x_max, 0.0, 50.0 * std::ceil(len_max / 50.0),
        "mean steps to target (successful training episodes)", o.baseline_steps, o.baseline_label);
  if (!cv::imwrite(o.out, img)) throw std::runtime_error(fmt::format("plot-curve: cannot write {}", o.out));
  spdlog::info("wrote {}", o.out);
  return 0;
}

}  // namespace

void add_plot_curve_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* cmd =
      app.add_subcommand("plot-curve", "plot learning curves (success rate, steps to target) from metrics.jsonl");
  cmd->add_option("--metrics", o->metrics, "a run's metrics.jsonl (repeat for several runs)");
  cmd->add_option("--label", o->labels, "legend label per --metrics");
  cmd->add_option("--offset", o->offsets,
                  "env steps to add to each run's x axis (one per --metrics: a run started from another's weights)");
  cmd->add_option("--baseline-steps", o->baseline_steps, "draw the baseline planner's mean steps to target");
  cmd->add_option("--baseline-label", o->baseline_label, "legend of the baseline line")->capture_default_str();
  cmd->add_option("--smooth", o->smooth, "moving average over this many records")->capture_default_str();
  cmd->add_option("--out", o->out, "output PNG");
  table.add(cmd, [o] { return run_plot(*o); });
}

}  // namespace surveyor::tools
