#pragma once
// Participant: the root of every DDS entity a Surveyor process creates.
//
// Network rule: with no configuration Cyclone DDS picks the first non-loopback interface and multicasts
// discovery on it. So a Participant refuses to start unless either CYCLONEDDS_URI is set (normally
// file://.../deploy/cyclonedds/loopback.xml, or cluster.xml on purpose) or the caller passes an explicit
// configuration string, which then creates the domain with exactly that configuration.
//
// Deleting the participant deletes everything created under it (topics, publishers, subscribers,
// readers, writers, conditions, waitsets), and with an explicit config, the domain too.
//
// How fast peers notice this process is gone is set per writer (liveliness in the QoS presets,
// common/dds/qos.hpp), not here: Cyclone folds the shortest automatic-liveliness lease of a participant's
// writers into the participant's own lease.
#include <dds/dds.h>

#include <optional>
#include <string>

#include "common/dds/entity.hpp"

namespace surveyor::dds {

struct ParticipantOptions {
  dds_domainid_t domain = 0;  // one DDS domain per deployment; runs are separated by partitions
  // Cyclone XML (or a "file://..." list) used instead of CYCLONEDDS_URI. Creates the domain in this process,
  // so only the first participant of a domain may pass one.
  std::optional<std::string> config;
};

class Participant {
 public:
  // Throws std::runtime_error when CYCLONEDDS_URI is unset/empty and no config was given, and DdsError
  // naming the domain when Cyclone refuses (bad XML, too many participants on the host, ...).
  explicit Participant(const ParticipantOptions& options = {});

  [[nodiscard]] dds_entity_t get() const { return participant_.get(); }
  [[nodiscard]] dds_domainid_t domain() const { return domain_id_; }

 private:
  dds_domainid_t domain_id_;
  Entity domain_;  // only with an explicit config; declared first so it is deleted last
  Entity participant_;
};

}  // namespace surveyor::dds
