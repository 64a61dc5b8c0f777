#include "common/wire/checksum.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cstddef>

namespace surveyor::wire {

static_assert(std::endian::native == std::endian::little, "weights_checksum assumes a little-endian host");

std::uint32_t weights_checksum(std::span<const float> params) {
  const auto* bytes = reinterpret_cast<const Bytef*>(params.data());
  std::size_t left = params.size_bytes();
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths; feed at most 1 GiB per call.
  constexpr std::size_t kStep = std::size_t{1} << 30;
  while (left > 0) {
    const std::size_t n = std::min(left, kStep);
    crc = crc32(crc, bytes, static_cast<uInt>(n));
    bytes += n;
    left -= n;
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace surveyor::wire
