#include "common/dds/run_scope.hpp"

#include <stdexcept>

#include "common/dds/qos.hpp"

namespace surveyor::dds {

void check_run_name(std::string_view run) {
  const bool bad_char = run.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") !=
                        std::string_view::npos;
  if (run.empty() || run.size() > 128 || bad_char) {
    throw std::invalid_argument("run name '" + std::string(run) + "' must be 1-128 characters from [A-Za-z0-9_.-]");
  }
}

std::string run_partition(std::string_view run) {
  check_run_name(run);
  return "surveyor." + std::string(run);
}

RunScope::RunScope(const Participant& participant, std::string_view run) : participant_(participant.get()), run_(run) {
  const Qos qos = partition_qos(run_partition(run));
  publisher_ = Entity(dds_create_publisher(participant_, qos.get(), nullptr), "publisher for run " + run_);
  subscriber_ = Entity(dds_create_subscriber(participant_, qos.get(), nullptr), "subscriber for run " + run_);
}

}  // namespace surveyor::dds
