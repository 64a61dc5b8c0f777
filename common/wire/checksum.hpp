#pragma once
// Integrity check for PolicyWeights: CRC-32 (zlib's polynomial) of the parameters' little-endian bytes, so
// any reader (this code, Python's zlib.crc32(np.float32 array)) computes the same number.
#include <cstdint>
#include <span>

namespace surveyor::wire {

[[nodiscard]] std::uint32_t weights_checksum(std::span<const float> params);

}  // namespace surveyor::wire
