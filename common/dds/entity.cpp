#include "common/dds/entity.hpp"

#include <spdlog/spdlog.h>

#include <utility>

#include "common/dds/error.hpp"

namespace surveyor::dds {

Entity::Entity(dds_entity_t handle, std::string_view what)
    : handle_(check_entity(handle, std::string("create ") + std::string(what))), what_(what) {}

Entity::Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)), what_(std::move(other.what_)) {}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = std::exchange(other.handle_, 0);
    what_ = std::move(other.what_);
  }
  return *this;
}

dds_entity_t Entity::release() noexcept { return std::exchange(handle_, 0); }

void Entity::reset() noexcept {
  const dds_entity_t handle = std::exchange(handle_, 0);
  if (handle <= 0) return;
  const dds_return_t rc = dds_delete(handle);
  if (rc == DDS_RETCODE_OK) return;
  // The handle is gone already: a parent was deleted first, which deleted this one too (once the last
  // entity is gone Cyclone also shuts down, and every call then answers PRECONDITION_NOT_MET).
  if (dds_get_parent(handle) < 0 && rc != DDS_RETCODE_OUT_OF_RESOURCES) return;
  spdlog::warn("dds: delete {} failed: {}", what_, dds_strretcode(rc));  // spdlog catches its own errors
}

}  // namespace surveyor::dds
