#include "common/dds/qos.hpp"

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace surveyor::dds {
namespace {

dds_qos_t* create_or_throw() {
  dds_qos_t* qos = dds_create_qos();
  if (qos == nullptr) throw std::bad_alloc();
  return qos;
}

void reliable(const Qos& qos, std::chrono::milliseconds max_blocking_time) {
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, to_dds(max_blocking_time));
}

void automatic_liveliness(const Qos& qos) {
  dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, to_dds(kLivelinessLease));
}

}  // namespace

Qos::Qos() : qos_(create_or_throw()) {}
Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}
Qos::Qos(const Qos& other) : qos_(create_or_throw()) {
  if (const dds_return_t rc = dds_copy_qos(qos_, other.qos_); rc != DDS_RETCODE_OK) {
    dds_delete_qos(qos_);
    throw std::runtime_error(std::string("dds_copy_qos: ") + dds_strretcode(rc));
  }
}
Qos& Qos::operator=(const Qos& other) {
  if (this != &other) *this = Qos(other);
  return *this;
}
Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
Qos& Qos::operator=(Qos&& other) noexcept {
  std::swap(qos_, other.qos_);
  return *this;
}

dds_duration_t to_dds(std::chrono::nanoseconds d) {
  if (d.count() <= 0) return 0;
  if (d == std::chrono::nanoseconds::max()) return DDS_INFINITY;
  return static_cast<dds_duration_t>(d.count());
}

Qos weights_qos() {
  Qos qos;
  reliable(qos, std::chrono::milliseconds{1000});
  dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
  automatic_liveliness(qos);
  return qos;
}

Qos trajectory_qos(const TrajectoryLimits& limits) {
  if (limits.max_samples <= 0 || limits.max_samples_per_actor <= 0 ||
      limits.max_samples_per_actor > limits.max_samples) {
    throw std::invalid_argument("trajectory_qos: need 0 < max_samples_per_actor <= max_samples, got " +
                                std::to_string(limits.max_samples_per_actor) + " and " +
                                std::to_string(limits.max_samples));
  }
  Qos qos;
  reliable(qos, limits.max_blocking_time);
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  dds_qset_resource_limits(qos.get(), limits.max_samples, DDS_LENGTH_UNLIMITED, limits.max_samples_per_actor);
  automatic_liveliness(qos);
  return qos;
}

Qos status_qos() {
  Qos qos;
  reliable(qos, std::chrono::milliseconds{100});
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
  automatic_liveliness(qos);
  return qos;
}

Qos request_reply_qos(std::int32_t depth) {
  if (depth <= 0) throw std::invalid_argument("request_reply_qos: depth must be positive");
  Qos qos;
  reliable(qos, std::chrono::milliseconds{100});
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
  automatic_liveliness(qos);
  return qos;
}

Qos partition_qos(std::string_view partition) {
  if (partition.empty() || partition.find_first_of("*?[]\\") != std::string_view::npos) {
    throw std::invalid_argument("partition_qos: '" + std::string(partition) +
                                "' is empty or contains a DDS wildcard character (* ? [ ] \\)");
  }
  Qos qos;
  const std::string name(partition);
  dds_qset_partition1(qos.get(), name.c_str());
  return qos;
}

}  // namespace surveyor::dds
