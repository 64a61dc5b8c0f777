#pragma once
// RunScope: a publisher and a subscriber in the DDS partition of one run, so writers and readers created
// through it only ever match peers of the same run: two runs on one machine (or one domain) never see
// each other's samples. The partition name is "surveyor.<run>".
//
// A RunScope refers to its Participant; the Participant must outlive it (deleting the participant first
// also deletes the publisher and subscriber, which the RunScope's destructor then tolerates).
#include <dds/dds.h>

#include <string>
#include <string_view>

#include "common/dds/entity.hpp"
#include "common/dds/participant.hpp"

namespace surveyor::dds {

// Run names: 1-128 characters from [A-Za-z0-9_.-]. Throws std::invalid_argument naming the run otherwise
// (a '*' would make the partition a wildcard that matches every run).
void check_run_name(std::string_view run);
[[nodiscard]] std::string run_partition(std::string_view run);  // "surveyor.<run>"

class RunScope {
 public:
  RunScope(const Participant& participant, std::string_view run);

  [[nodiscard]] dds_entity_t participant() const { return participant_; }
  [[nodiscard]] dds_entity_t publisher() const { return publisher_.get(); }
  [[nodiscard]] dds_entity_t subscriber() const { return subscriber_.get(); }
  [[nodiscard]] const std::string& run() const { return run_; }

 private:
  dds_entity_t participant_;  // not owned
  std::string run_;
  Entity publisher_;
  Entity subscriber_;
};

}  // namespace surveyor::dds
