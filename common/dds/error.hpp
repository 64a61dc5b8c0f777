#pragma once
// DDS failures as exceptions. Every dds_* return code in Surveyor goes through check() or check_entity().
#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace surveyor::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(std::string_view what, dds_return_t code);
  [[nodiscard]] dds_return_t code() const { return code_; }  // DDS_RETCODE_* (negative)

 private:
  dds_return_t code_;
};

// "<what>: <dds_strretcode>" for a negative code.
[[nodiscard]] std::string describe(std::string_view what, dds_return_t code);

// Throws DdsError naming `what` when rc < 0; returns rc otherwise (a count, for dds_take).
inline dds_return_t check(dds_return_t rc, std::string_view what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

// dds_create_* return a handle > 0 or a negative code.
inline dds_entity_t check_entity(dds_entity_t handle, std::string_view what) {
  if (handle <= 0) throw DdsError(what, handle == 0 ? DDS_RETCODE_ERROR : handle);
  return handle;
}

}  // namespace surveyor::dds
