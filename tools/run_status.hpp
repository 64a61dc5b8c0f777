#pragma once
// Following a run's status topics (LearnerStatus, ActorStatus) as `surveyor monitor` and `surveyor launch`
// do: one console line per learner update, JSON lines for files, and the ETA from the update budget.
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/wire/topics.hpp"

namespace surveyor::tools {

// "update 12/500  env steps 98304  4200 steps/s  actors 2  lag 0.40 [0, 2]  dropped 3  rejected 1  ..."
[[nodiscard]] std::string format_status(const wire::LearnerStatus& s);
[[nodiscard]] nlohmann::json status_json(const wire::LearnerStatus& s);
// Seconds left at the current speed; NaN when unknown.
[[nodiscard]] double eta_seconds(const wire::LearnerStatus& s, std::uint64_t batch_hint = 0);

class RunStatusReader {
 public:
  explicit RunStatusReader(const dds::Participant& participant, const std::string& run);

  // New learner statuses since the last call (oldest first; the topic keeps the newest per run, so a slow
  // reader sees fewer), and the actors' latest heartbeats.
  std::vector<wire::LearnerStatus> poll();
  [[nodiscard]] const std::map<std::string, wire::ActorStatus>& actors() const { return actors_; }
  // true when any learner status was received in the last `within`.
  [[nodiscard]] bool learner_heard(std::chrono::seconds within) const;

 private:
  dds::RunScope scope_;
  dds::Reader<wire::LearnerStatusTopic> learner_;
  dds::Reader<wire::ActorStatusTopic> actors_reader_;
  std::map<std::string, wire::ActorStatus> actors_;
  std::optional<std::chrono::steady_clock::time_point> last_heard_;
};

}  // namespace surveyor::tools
