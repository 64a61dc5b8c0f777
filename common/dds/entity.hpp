#pragma once
// Entity: the RAII owner of one dds_entity_t, in the style of fmt::buffered_file.
//
//  - move-only; a moved-from Entity owns nothing (get() == 0);
//  - the constructor takes a fresh handle from dds_create_* and throws DdsError naming `what` if it is an
//    error code, so an Entity always owns a live handle;
//  - the destructor (and reset()) calls dds_delete, is noexcept, and only logs a failure;
//  - get() exposes the raw handle for C calls; the Entity still owns it.
//
// Ownership in DDS is hierarchical: deleting a participant deletes every topic, publisher, subscriber,
// reader, writer, condition and waitset created under it. An Entity whose parent was deleted first is
// harmless: its dds_delete reports "already deleted", which the destructor ignores. Declare children
// after their parent (members are destroyed in reverse) so each one is deleted while its parent lives.
#include <dds/dds.h>

#include <string>
#include <string_view>

namespace surveyor::dds {

class Entity {
 public:
  Entity() = default;
  Entity(dds_entity_t handle, std::string_view what);  // throws DdsError if handle <= 0
  ~Entity() { reset(); }

  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept;
  Entity& operator=(Entity&& other) noexcept;

  [[nodiscard]] dds_entity_t get() const { return handle_; }
  [[nodiscard]] explicit operator bool() const { return handle_ > 0; }
  [[nodiscard]] const std::string& what() const { return what_; }

  // Deletes the entity (and its children) now; a second call does nothing.
  void reset() noexcept;
  // Gives up ownership without deleting: returns the handle (0 if none) and owns nothing afterwards.
  [[nodiscard]] dds_entity_t release() noexcept;

 private:
  dds_entity_t handle_ = 0;
  std::string what_;  // e.g. "writer on topic surveyor_PolicyWeights", for log lines
};

}  // namespace surveyor::dds
