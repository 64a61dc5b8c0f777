#include "common/rl/goal_label_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace surveyor::rl {
namespace {

GoalLabelRecord parse_record(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line);  // throws nlohmann::json::exception
  GoalLabelRecord r;
  r.map_index = j.at("map_index").get<int>();
  r.map_id = j.at("map_id").get<std::string>();
  r.episode = j.at("episode").get<int>();
  r.label.start_cell = j.at("start").get<int>();
  r.settings.target = j.at("target").get<double>();
  r.settings.max_steps = j.at("max_steps").get<int>();
  r.settings.goal_max_moves = j.at("goal_max_moves").get<int>();
  if (r.map_index < 0) throw std::invalid_argument(fmt::format("map_index {} is < 0", r.map_index));
  if (r.episode < 0) throw std::invalid_argument(fmt::format("episode {} is < 0", r.episode));
  if (r.label.start_cell < 0) throw std::invalid_argument(fmt::format("start {} is < 0", r.label.start_cell));
  for (const char c : j.at("moves").get<std::string>()) {
    if (c < '0' || c > '7') throw std::invalid_argument(fmt::format("moves holds '{}', not a move 0-7", c));
    r.label.moves.push_back(static_cast<std::uint8_t>(c - '0'));
  }
  const nlohmann::json& steps = j.at("steps");
  const nlohmann::json& success = j.at("success");
  const nlohmann::json& exposure = j.at("exposure");
  for (const auto* field : {&steps, &success, &exposure}) {
    if (!field->is_array() || field->size() != kGoalActions)
      throw std::invalid_argument(fmt::format("steps, success and exposure must hold {} values each", kGoalActions));
  }
  for (std::size_t k = 0; k < kGoalActions; ++k) {
    GoalOutcome& o = r.label.outcomes[k];
    o.steps = steps[k].get<int>();
    o.success = success[k].get<bool>();
    o.final_exposure = exposure[k].get<float>();
    if (o.steps < static_cast<int>(r.label.moves.size()))
      throw std::invalid_argument(
          fmt::format("steps[{}] {} is fewer than the {} moves", k, o.steps, r.label.moves.size()));
    if (!(o.final_exposure >= 0.0F && o.final_exposure <= 1.0F))
      throw std::invalid_argument(fmt::format("exposure[{}] {} is outside [0, 1]", k, o.final_exposure));
  }
  return r;
}

}  // namespace

GoalLabelSettings goal_label_settings(const GoalLabelConfig& config) {
  return GoalLabelSettings{config.env.target_exposure, config.env.max_steps, config.goals.max_moves};
}

std::string describe(const GoalLabelSettings& s) {
  return fmt::format("target {}, max_steps {}, goal_max_moves {}", s.target, s.max_steps, s.goal_max_moves);
}

void check_goal_label_settings(const std::vector<GoalLabelRecord>& records, const GoalLabelSettings& expected,
                               const std::string& source) {
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (records[i].settings != expected) {
      throw std::runtime_error(fmt::format("{}: label {} was measured with {}, not {}", source, i + 1,
                                           describe(records[i].settings), describe(expected)));
    }
  }
}

std::string goal_label_line(const GoalLabelRecord& record) {
  std::string moves;
  moves.reserve(record.label.moves.size());
  for (const std::uint8_t m : record.label.moves) moves.push_back(static_cast<char>('0' + m));
  nlohmann::json steps = nlohmann::json::array(), success = nlohmann::json::array(), exposure = nlohmann::json::array();
  for (const GoalOutcome& o : record.label.outcomes) {
    steps.push_back(o.steps);
    success.push_back(o.success);
    exposure.push_back(o.final_exposure);
  }
  const nlohmann::json j{{"map_index", record.map_index},
                         {"map_id", record.map_id},
                         {"episode", record.episode},
                         {"start", record.label.start_cell},
                         {"moves", moves},
                         {"steps", steps},
                         {"success", success},
                         {"exposure", exposure},
                         {"target", record.settings.target},
                         {"max_steps", record.settings.max_steps},
                         {"goal_max_moves", record.settings.goal_max_moves}};
  return j.dump();
}

std::vector<GoalLabelRecord> read_goal_labels(const std::filesystem::path& path, bool drop_torn_tail, bool* torn_tail) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the goal-label file", path.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (torn_tail != nullptr) *torn_tail = false;
  std::vector<GoalLabelRecord> records;
  std::size_t begin = 0;
  for (int line_no = 1; begin < text.size(); ++line_no) {
    const std::size_t end = text.find('\n', begin);
    const bool complete = end != std::string::npos;
    const std::string line = text.substr(begin, complete ? end - begin : std::string::npos);
    begin = complete ? end + 1 : text.size();
    if (!complete && drop_torn_tail) {
      if (torn_tail != nullptr) *torn_tail = true;
      break;
    }
    if (line.empty()) continue;
    try {
      records.push_back(parse_record(line));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("{}:{}: not a goal label: {}", path.string(), line_no, e.what()));
    }
  }
  return records;
}

void check_goal_label_maps(const std::vector<GoalLabelRecord>& records, const std::vector<Map>& maps,
                           const std::string& source) {
  for (std::size_t i = 0; i < records.size(); ++i) {
    const GoalLabelRecord& r = records[i];
    if (static_cast<std::size_t>(r.map_index) >= maps.size()) {
      throw std::runtime_error(fmt::format("{}: label {} is on map {}, but the map set has {} maps", source, i + 1,
                                           r.map_index, maps.size()));
    }
    const Map& map = maps[static_cast<std::size_t>(r.map_index)];
    if (r.map_id != map.name) {
      throw std::runtime_error(fmt::format("{}: label {} is on map '{}', but map {} of the map set is '{}'", source,
                                           i + 1, r.map_id, r.map_index, map.name));
    }
  }
}

}  // namespace surveyor::rl
