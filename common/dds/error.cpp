#include "common/dds/error.hpp"

namespace surveyor::dds {

std::string describe(std::string_view what, dds_return_t code) {
  return std::string(what) + ": " + dds_strretcode(code);
}

DdsError::DdsError(std::string_view what, dds_return_t code) : std::runtime_error(describe(what, code)), code_(code) {}

}  // namespace surveyor::dds
