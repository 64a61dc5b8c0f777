#include "common/dds/participant.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "common/dds/error.hpp"

namespace surveyor::dds {
namespace {

Entity create_domain(const ParticipantOptions& options) {
  if (options.config) {
    if (options.config->empty()) {
      throw std::invalid_argument("dds::Participant: explicit config is empty (Cyclone would use its defaults)");
    }
    return Entity(dds_create_domain(options.domain, options.config->c_str()),
                  "domain " + std::to_string(options.domain) + " from explicit config");
  }
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || *uri == '\0') {
    throw std::runtime_error(
        "dds::Participant: CYCLONEDDS_URI is not set; refusing to start Cyclone DDS with its defaults "
        "(it would multicast on the first non-loopback interface). Set "
        "CYCLONEDDS_URI=file://<repo>/deploy/cyclonedds/loopback.xml, or cluster.xml for a multi-host run.");
  }
  return Entity();  // the domain is created implicitly from CYCLONEDDS_URI
}

}  // namespace

Participant::Participant(const ParticipantOptions& options)
    : domain_id_(options.domain), domain_(create_domain(options)) {
  participant_ = Entity(dds_create_participant(options.domain, nullptr, nullptr),
                        "participant in domain " + std::to_string(options.domain));
}

}  // namespace surveyor::dds
