#include "common/wire/observation_codec.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

namespace surveyor::wire {
namespace {

std::vector<std::uint8_t> random_palette_cells(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> cells(n);
  for (auto& c : cells) c = kObservationPalette[rng() % 4];
  return cells;
}

TEST(ObservationCodec, PaletteRoundTripsEveryLengthIncludingPartialBytes) {
  for (std::size_t n : {0U, 1U, 2U, 3U, 4U, 5U, 7U, 8U, 9U, 84U * 84U, 84U * 84U + 3U}) {
    const auto cells = random_palette_cells(n, static_cast<unsigned>(n));
    const EncodedObservations enc = encode_observations(cells);
    ASSERT_EQ(enc.encoding, ObservationEncoding::kPalette2Bit) << n;
    EXPECT_EQ(enc.bytes.size(), (n + 3) / 4) << n;
    EXPECT_EQ(decode_observations(enc.encoding, enc.bytes, n), cells) << n;
  }
}

TEST(ObservationCodec, PalettePacksFourCellsPerByteLowBitsFirst) {
  const std::vector<std::uint8_t> cells = {0, 15, 30, 255, 255};
  const EncodedObservations enc = encode_observations(cells);
  ASSERT_EQ(enc.bytes.size(), 2U);
  EXPECT_EQ(enc.bytes[0], 0b11'10'01'00);  // codes 0,1,2,3 in bits 0-1, 2-3, 4-5, 6-7
  EXPECT_EQ(enc.bytes[1], 0b11);
}

TEST(ObservationCodec, PackingRatioIsFourToOne) {
  const auto cells = random_palette_cells(8 * 16 * 84 * 84, 1);  // a T=8, N=16 chunk of 84x84 maps
  const EncodedObservations enc = encode_observations(cells);
  EXPECT_DOUBLE_EQ(static_cast<double>(cells.size()) / static_cast<double>(enc.bytes.size()), 4.0);
}

TEST(ObservationCodec, FallsBackToRawForOffPaletteCells) {
  std::vector<std::uint8_t> cells = random_palette_cells(100, 2);
  cells[57] = 16;
  EXPECT_FALSE(fits_palette(cells));
  const EncodedObservations enc = encode_observations(cells);
  EXPECT_EQ(enc.encoding, ObservationEncoding::kRawU8);
  EXPECT_EQ(enc.bytes, cells);
  EXPECT_EQ(decode_observations(enc.encoding, enc.bytes, cells.size()), cells);
}

TEST(ObservationCodec, RawIsUsedWhenAskedFor) {
  const auto cells = random_palette_cells(10, 3);
  const EncodedObservations enc = encode_observations(cells, ObservationEncoding::kRawU8);
  EXPECT_EQ(enc.encoding, ObservationEncoding::kRawU8);
  EXPECT_EQ(enc.bytes, cells);
}

TEST(ObservationCodec, DecodeRejectsWrongLengthsAndUnknownEncodings) {
  const std::vector<std::uint8_t> bytes(3);
  EXPECT_THROW((void)decode_observations(ObservationEncoding::kPalette2Bit, bytes, 13), std::invalid_argument);
  EXPECT_THROW((void)decode_observations(ObservationEncoding::kRawU8, bytes, 4), std::invalid_argument);
  EXPECT_THROW((void)decode_observations(static_cast<ObservationEncoding>(9), bytes, 3), std::invalid_argument);
  EXPECT_NO_THROW((void)decode_observations(ObservationEncoding::kPalette2Bit, bytes, 12));
}

}  // namespace
}  // namespace surveyor::wire
