#pragma once
// Compact observation encoding for TrajectoryChunk::observations.
//
// An observation map holds only four values: free 0, unknown 15, obstacle 30, agent 255 (the paper's
// state). kPalette2Bit stores each cell as a 2-bit palette index, four cells per byte, first cell in the
// lowest two bits: a 4x saving over kRawU8. Any other value (a channel carrying something else) makes
// encode_observations fall back to kRawU8, which stores the bytes unchanged.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "common/wire/messages.hpp"

namespace surveyor::wire {

// The palette, in index order: kObservationPalette[code] is the cell value.
inline constexpr std::uint8_t kObservationPalette[4] = {0, 15, 30, 255};

struct EncodedObservations {
  ObservationEncoding encoding = ObservationEncoding::kRawU8;
  std::vector<std::uint8_t> bytes;
};

// Bytes that `cells` cells take in `encoding`. Throws std::invalid_argument for an unknown encoding.
[[nodiscard]] std::size_t encoded_size(ObservationEncoding encoding, std::size_t cells);

// True when every cell is one of the four palette values.
[[nodiscard]] bool fits_palette(std::span<const std::uint8_t> cells);

// Encodes with `preferred`, or with kRawU8 when `preferred` is kPalette2Bit and a cell is off-palette.
[[nodiscard]] EncodedObservations encode_observations(
    std::span<const std::uint8_t> cells, ObservationEncoding preferred = ObservationEncoding::kPalette2Bit);

// Writes `out.size()` decoded cells. Throws std::invalid_argument if `bytes` does not have
// encoded_size(encoding, out.size()) bytes or the encoding is unknown.
void decode_observations(ObservationEncoding encoding, std::span<const std::uint8_t> bytes,
                         std::span<std::uint8_t> out);
[[nodiscard]] std::vector<std::uint8_t> decode_observations(ObservationEncoding encoding,
                                                            std::span<const std::uint8_t> bytes, std::size_t cells);

}  // namespace surveyor::wire
