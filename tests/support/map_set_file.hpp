#pragma once
// A map-set file (common/maps/map_set.hpp layout) around any payload, with a correct header and zlib stream:
// lets tests store what write_map_set refuses, for the C++ reader and for scripts that read the format.
#include <zlib.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/maps/byte_io.hpp"
#include "common/maps/map_set.hpp"

namespace surveyor::testing {

inline std::string map_set_container(const std::vector<std::uint8_t>& payload) {
  uLongf packed_len = compressBound(static_cast<uLong>(payload.size()));
  std::vector<std::uint8_t> packed(packed_len);
  EXPECT_EQ(compress2(packed.data(), &packed_len, payload.data(), static_cast<uLong>(payload.size()), 9), Z_OK);
  maps::detail::ByteWriter file;
  const std::uint8_t magic[8] = {'S', 'V', 'Y', 'M', 'A', 'P', 'S', 0};
  file.bytes(magic);
  file.u32(maps::kMapSetVersion);
  file.u32(static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), payload.data(), static_cast<uInt>(payload.size()))));
  file.u64(payload.size());
  file.u64(packed_len);
  file.bytes(std::span(packed.data(), packed_len));
  return std::string(file.buffer().begin(), file.buffer().end());
}

}  // namespace surveyor::testing
