#include "tools/eval_results.hpp"

#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/util/atomic_file.hpp"

namespace surveyor::tools {
namespace {

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;
};

MeanStd mean_std(const std::vector<double>& v) {
  if (v.empty()) return {};
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double sq = 0.0;
  for (const double x : v) sq += (x - mean) * (x - mean);
  return {mean, std::sqrt(sq / static_cast<double>(v.size()))};
}

template <typename T>
T field(const nlohmann::json& j, const char* name, std::string_view source) {
  if (!j.is_object() || !j.contains(name))
    throw std::runtime_error(fmt::format("{}: missing field '{}'", source, name));
  try {
    return j.at(name).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::runtime_error(fmt::format("{}: field '{}' has the wrong type", source, name));
  }
}

}  // namespace

EvalSummary summarize(const EvalRun& run) {
  EvalSummary s;
  s.maps = static_cast<int>(run.episodes.size());
  std::vector<double> steps;
  double exposure = 0.0;
  double decision = 0.0;
  long total_steps = 0;
  long fallback_moves = 0;
  std::int64_t predictions = 0;
  double prediction_seconds = 0.0;
  s.has_map_score = !run.episodes.empty();
  std::vector<double> decisions;
  for (const auto& e : run.episodes) {
    fallback_moves += e.fallback_moves;
    if (decisions.size() < e.decisions.size()) decisions.resize(e.decisions.size(), 0.0);
    for (std::size_t a = 0; a < e.decisions.size(); ++a) decisions[a] += e.decisions[a];
    s.collisions += e.collisions;
    s.has_map_score = s.has_map_score && e.map_score.building_cells > 0;
    s.prediction = s.prediction || e.prediction;
    s.mean_map_accuracy += e.map_score.accuracy();
    s.mean_free_accuracy += e.map_score.free_accuracy();
    s.mean_obstacle_accuracy += e.map_score.obstacle_accuracy();
    if (e.map_score.building_cells > 0)
      s.mean_map_decided += static_cast<double>(e.map_score.decided) / e.map_score.building_cells;
    s.mean_final_observed_exposure += e.final_observed_exposure;
    predictions += e.predictions;
    prediction_seconds += e.prediction_seconds;
    if (e.success) steps.push_back(e.steps);
    exposure += e.final_exposure;
    decision += e.decision_seconds;
    total_steps += e.steps;
  }
  s.successes = static_cast<int>(steps.size());
  s.success_rate = s.maps > 0 ? static_cast<double>(s.successes) / s.maps : 0.0;
  const MeanStd ms = mean_std(steps);
  s.mean_steps = ms.mean;
  s.std_steps = ms.std;
  s.mean_final_exposure = s.maps > 0 ? exposure / s.maps : 0.0;
  s.mean_decision_ms = total_steps > 0 ? 1e3 * decision / static_cast<double>(total_steps) : 0.0;
  s.fallback_share = total_steps > 0 ? static_cast<double>(fallback_moves) / static_cast<double>(total_steps) : 0.0;
  double all_decisions = 0.0;
  for (const double d : decisions) all_decisions += d;
  if (all_decisions > 0.0) {
    for (const double d : decisions) s.decision_shares.push_back(d / all_decisions);
  }
  const double n = s.maps > 0 ? s.maps : 1.0;
  s.mean_map_accuracy /= n;
  s.mean_free_accuracy /= n;
  s.mean_obstacle_accuracy /= n;
  s.mean_map_decided /= n;
  s.mean_final_observed_exposure /= n;
  s.predictions_per_episode = static_cast<double>(predictions) / n;
  s.mean_prediction_ms = predictions > 0 ? 1e3 * prediction_seconds / static_cast<double>(predictions) : 0.0;
  return s;
}

nlohmann::json to_json(const EvalRun& run) {
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& e : run.episodes) {
    nlohmann::json path = nlohmann::json::array();
    for (const Cell& c : e.path) path.push_back({c.x, c.y});
    episodes.push_back({{"map_id", e.map_id},
                        {"steps", e.steps},
                        {"success", e.success},
                        {"gave_up", e.gave_up},
                        {"collisions", e.collisions},
                        {"fallback_moves", e.fallback_moves},
                        {"final_exposure", e.final_exposure},
                        {"exposure_curve", e.exposure_curve},
                        {"path", path},
                        {"prediction", e.prediction},
                        {"final_observed_exposure", e.final_observed_exposure},
                        {"predictions", e.predictions},
                        {"prediction_seconds", e.prediction_seconds}});
    if (!e.decisions.empty()) episodes.back()["decisions"] = e.decisions;
    if (e.map_score.building_cells > 0) {
      episodes.back()["map"] = {{"building_cells", e.map_score.building_cells},
                                {"decided", e.map_score.decided},
                                {"correct", e.map_score.correct},
                                {"free_decided", e.map_score.free_decided},
                                {"free_correct", e.map_score.free_correct},
                                {"obstacle_decided", e.map_score.obstacle_decided},
                                {"obstacle_correct", e.map_score.obstacle_correct},
                                {"accuracy", e.map_score.accuracy()}};
    }
  }
  const EvalSummary s = summarize(run);
  return {{"planner", run.planner},
          {"planner_detail", run.planner_detail},
          {"map_set", run.map_set},
          {"target", run.target},
          {"max_steps", run.max_steps},
          {"summary",
           {{"maps", s.maps},
            {"successes", s.successes},
            {"success_rate", s.success_rate},
            {"mean_steps", s.mean_steps},
            {"std_steps", s.std_steps},
            {"mean_final_exposure", s.mean_final_exposure},
            {"mean_decision_ms", s.mean_decision_ms},
            {"fallback_share", s.fallback_share},
            {"decision_shares", s.decision_shares},
            {"collisions", s.collisions},
            {"prediction", s.prediction},
            {"mean_map_accuracy", s.mean_map_accuracy},
            {"mean_free_accuracy", s.mean_free_accuracy},
            {"mean_obstacle_accuracy", s.mean_obstacle_accuracy},
            {"mean_map_decided", s.mean_map_decided},
            {"mean_final_observed_exposure", s.mean_final_observed_exposure},
            {"predictions_per_episode", s.predictions_per_episode},
            {"mean_prediction_ms", s.mean_prediction_ms}}},
          {"episodes", episodes}};
}

EvalRun eval_run_from_json(const nlohmann::json& j, std::string_view source) {
  EvalRun run;
  run.planner = field<std::string>(j, "planner", source);
  run.planner_detail = j.value("planner_detail", "");
  run.map_set = field<std::string>(j, "map_set", source);
  run.target = field<double>(j, "target", source);
  run.max_steps = field<int>(j, "max_steps", source);
  const auto& episodes = j.contains("episodes") ? j.at("episodes") : nlohmann::json();
  if (!episodes.is_array()) throw std::runtime_error(fmt::format("{}: missing array 'episodes'", source));
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    const std::string where = fmt::format("{}: episodes[{}]", source, i);
    planning::EpisodeRecord e;
    e.map_id = field<std::string>(episodes[i], "map_id", where);
    e.steps = field<int>(episodes[i], "steps", where);
    e.success = field<bool>(episodes[i], "success", where);
    e.final_exposure = field<double>(episodes[i], "final_exposure", where);
    if (episodes[i].contains("collisions")) e.collisions = field<int>(episodes[i], "collisions", where);
    if (episodes[i].contains("fallback_moves")) e.fallback_moves = field<int>(episodes[i], "fallback_moves", where);
    if (episodes[i].contains("decisions")) e.decisions = field<std::vector<int>>(episodes[i], "decisions", where);
    if (episodes[i].contains("exposure_curve"))
      e.exposure_curve = field<std::vector<float>>(episodes[i], "exposure_curve", where);
    // Written since frontier+pred (older files have none of them: no map score, no prediction).
    e.final_observed_exposure = e.final_exposure;
    if (episodes[i].contains("prediction")) e.prediction = field<bool>(episodes[i], "prediction", where);
    if (episodes[i].contains("final_observed_exposure"))
      e.final_observed_exposure = field<double>(episodes[i], "final_observed_exposure", where);
    if (episodes[i].contains("predictions")) e.predictions = field<std::int64_t>(episodes[i], "predictions", where);
    if (episodes[i].contains("prediction_seconds"))
      e.prediction_seconds = field<double>(episodes[i], "prediction_seconds", where);
    if (episodes[i].contains("map")) {
      const auto& m = episodes[i].at("map");
      const std::string mwhere = where + ".map";
      e.map_score.building_cells = field<int>(m, "building_cells", mwhere);
      e.map_score.decided = field<int>(m, "decided", mwhere);
      e.map_score.correct = field<int>(m, "correct", mwhere);
      e.map_score.free_decided = field<int>(m, "free_decided", mwhere);
      e.map_score.free_correct = field<int>(m, "free_correct", mwhere);
      e.map_score.obstacle_decided = field<int>(m, "obstacle_decided", mwhere);
      e.map_score.obstacle_correct = field<int>(m, "obstacle_correct", mwhere);
      const auto& ms = e.map_score;
      if (ms.building_cells < 1 || ms.decided < 0 || ms.decided > ms.building_cells || ms.correct < 0 ||
          ms.correct > ms.decided || ms.free_decided + ms.obstacle_decided != ms.decided ||
          ms.free_correct + ms.obstacle_correct != ms.correct || ms.free_correct > ms.free_decided ||
          ms.obstacle_correct > ms.obstacle_decided || ms.free_correct < 0 || ms.obstacle_correct < 0) {
        throw std::runtime_error(fmt::format("{}: inconsistent cell counts", mwhere));
      }
    }
    run.episodes.push_back(std::move(e));
  }
  return run;
}

EvalRun read_eval_run(const std::string& path) {
  const std::string text = read_file(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: not valid JSON: {}", path, e.what()));
  }
  return eval_run_from_json(j, path);
}

std::vector<CompareRow> compare_runs(const std::vector<EvalRun>& runs) {
  // Group key: (map set, target). std::map keeps the output order stable.
  std::map<std::tuple<std::string, double>, std::vector<const EvalRun*>> groups;
  for (const auto& r : runs) groups[{r.map_set, r.target}].push_back(&r);
  std::vector<CompareRow> rows;
  for (const auto& [key, group] : groups) {
    const EvalRun* base = nullptr;
    for (const EvalRun* r : group) {
      // The cost-utility planner, at the default lambda ("frontier") or another ("frontier-lambda0.1").
      if (base == nullptr && (r->planner == "frontier" || r->planner.starts_with("frontier-"))) base = r;
    }
    if (base == nullptr) {
      throw std::runtime_error(
          fmt::format("compare: no 'frontier' run for map set {} at target {}", std::get<0>(key), std::get<1>(key)));
    }
    // Maps on which every run of the group succeeded.
    std::map<std::string, int> success_count;
    std::set<std::string> base_maps;
    for (const auto& e : base->episodes) base_maps.insert(e.map_id);
    for (const EvalRun* r : group) {
      std::set<std::string> maps;
      for (const auto& e : r->episodes) {
        maps.insert(e.map_id);
        if (e.success) ++success_count[e.map_id];
      }
      if (maps != base_maps) {
        throw std::runtime_error(
            fmt::format("compare: run '{}' covers other maps than the frontier run ({} vs {} maps)", r->planner,
                        maps.size(), base_maps.size()));
      }
    }
    std::map<std::string, int> base_steps;
    for (const auto& e : base->episodes) base_steps[e.map_id] = e.steps;
    for (const EvalRun* r : group) {
      std::vector<double> reductions;
      for (const auto& e : r->episodes) {
        if (success_count[e.map_id] != static_cast<int>(group.size())) continue;
        const int b = base_steps[e.map_id];
        reductions.push_back(b > 0 ? 1.0 - static_cast<double>(e.steps) / b : 0.0);
      }
      const MeanStd ms = mean_std(reductions);
      const EvalSummary summary = summarize(*r);
      rows.push_back(CompareRow{r->planner, r->map_set, r->target, static_cast<int>(reductions.size()), ms.mean, ms.std,
                                summary.success_rate, r == base, summary.has_map_score, summary.mean_map_accuracy});
    }
  }
  return rows;
}

std::string format_compare_table(const std::vector<CompareRow>& rows) {
  std::string out = fmt::format("{:<28} {:>7} {:<20} {:>6} {:>22} {:>9} {:>8}\n", "map set", "target", "planner",
                                "maps", "reduction mean (std)", "[success]", "map acc");
  for (const auto& r : rows) {
    // No map that every run completes: there is nothing to average, and "0.00%" would read as parity.
    const std::string reduction = r.baseline ? std::string("baseline")
                                  : r.common_maps == 0
                                      ? std::string("n/a (no common map)")
                                      : fmt::format("{:.2f}% ({:.2f}%)", 100 * r.mean_reduction, 100 * r.std_reduction);
    const std::string accuracy = r.has_map_score ? fmt::format("{:.2f}%", 100 * r.map_accuracy) : std::string("-");
    out += fmt::format("{:<28} {:>6.0f}% {:<20} {:>6} {:>22} {:>8.0f}% {:>8}\n", r.map_set, 100 * r.target, r.planner,
                       r.common_maps, reduction, 100 * r.success_rate, accuracy);
  }
  return out;
}

std::string format_summary_line(const EvalRun& run, const EvalSummary& s) {
  std::string fallback =
      s.fallback_share > 0.0 ? fmt::format("  fallback {:.1f}% of moves", 100 * s.fallback_share) : "";
  if (s.collisions > 0 || s.prediction) fallback += fmt::format("  collisions {}", s.collisions);
  if (!s.decision_shares.empty()) {
    std::vector<std::string> shares;
    for (const double d : s.decision_shares) shares.push_back(fmt::format("{:.1f}", 100 * d));
    fallback += fmt::format("  decisions per action {}%", fmt::join(shares, " / "));
  }
  std::string map;
  if (s.prediction) {
    map = fmt::format(
        "\n{:<16} exposure counts predicted cells: observed only {:.2f}%  final map accuracy {:.2f}% (free {:.2f}%, "
        "obstacle {:.2f}%, decided {:.2f}% of the building)  predictor {:.1f} runs/episode, {:.2f} ms/run",
        "", 100 * s.mean_final_observed_exposure, 100 * s.mean_map_accuracy, 100 * s.mean_free_accuracy,
        100 * s.mean_obstacle_accuracy, 100 * s.mean_map_decided, s.predictions_per_episode, s.mean_prediction_ms);
  } else if (s.has_map_score) {
    map = fmt::format("  map accuracy {:.2f}%", 100 * s.mean_map_accuracy);
  }
  if (!s.prediction && s.predictions_per_episode > 0.0) {  // a predictor that informs the planner (frontier+prior)
    map +=
        fmt::format("  predictor {:.1f} runs/episode, {:.2f} ms/run", s.predictions_per_episode, s.mean_prediction_ms);
  }
  return fmt::format(
             "{:<16} target {:.0f}%  maps {:>4}  success {:>6.2f}%  steps {:>6.1f} ({:.1f})  final exposure {:.2f}%  "
             "decision {:.3f} ms/step",
             run.planner, 100 * run.target, s.maps, 100 * s.success_rate, s.mean_steps, s.std_steps,
             100 * s.mean_final_exposure, s.mean_decision_ms) +
         fallback + map;
}

}  // namespace surveyor::tools
