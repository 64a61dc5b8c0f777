#include "common/wire/observation_codec.hpp"

#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

namespace surveyor::wire {
namespace {

constexpr std::uint8_t kOffPalette = 0xFF;

// value -> 2-bit code, or kOffPalette.
constexpr std::array<std::uint8_t, 256> make_code_table() {
  std::array<std::uint8_t, 256> table{};
  table.fill(kOffPalette);
  for (std::uint8_t code = 0; code < 4; ++code) table[kObservationPalette[code]] = code;
  return table;
}
constexpr std::array<std::uint8_t, 256> kCodeOf = make_code_table();

// packed byte -> its four decoded cells, in memory order.
constexpr std::array<std::array<std::uint8_t, 4>, 256> make_unpack_table() {
  std::array<std::array<std::uint8_t, 4>, 256> table{};
  for (unsigned byte = 0; byte < 256; ++byte) {
    for (unsigned k = 0; k < 4; ++k) table[byte][k] = kObservationPalette[(byte >> (2 * k)) & 3U];
  }
  return table;
}
constexpr std::array<std::array<std::uint8_t, 4>, 256> kUnpack = make_unpack_table();

void check_known(ObservationEncoding encoding, const char* function) {
  if (encoding != ObservationEncoding::kRawU8 && encoding != ObservationEncoding::kPalette2Bit) {
    throw std::invalid_argument(std::string(function) + ": unknown observation encoding " +
                                std::to_string(static_cast<int>(encoding)));
  }
}

}  // namespace

std::size_t encoded_size(ObservationEncoding encoding, std::size_t cells) {
  check_known(encoding, "encoded_size");
  return encoding == ObservationEncoding::kRawU8 ? cells : (cells + 3) / 4;
}

bool fits_palette(std::span<const std::uint8_t> cells) {
  std::uint8_t any_off = 0;
  for (const std::uint8_t c : cells) any_off |= static_cast<std::uint8_t>(kCodeOf[c] == kOffPalette);
  return any_off == 0;
}

EncodedObservations encode_observations(std::span<const std::uint8_t> cells, ObservationEncoding preferred) {
  check_known(preferred, "encode_observations");
  EncodedObservations out;
  if (preferred == ObservationEncoding::kPalette2Bit && fits_palette(cells)) {
    out.encoding = ObservationEncoding::kPalette2Bit;
    out.bytes.assign(encoded_size(out.encoding, cells.size()), 0);
    const std::size_t full = cells.size() / 4;
    for (std::size_t i = 0; i < full; ++i) {
      const std::uint8_t* c = cells.data() + 4 * i;
      out.bytes[i] =
          static_cast<std::uint8_t>(kCodeOf[c[0]] | (kCodeOf[c[1]] << 2) | (kCodeOf[c[2]] << 4) | (kCodeOf[c[3]] << 6));
    }
    for (std::size_t j = 4 * full; j < cells.size(); ++j) {
      out.bytes[full] = static_cast<std::uint8_t>(out.bytes[full] | (kCodeOf[cells[j]] << (2 * (j % 4))));
    }
    return out;
  }
  out.encoding = ObservationEncoding::kRawU8;
  out.bytes.assign(cells.begin(), cells.end());
  return out;
}

void decode_observations(ObservationEncoding encoding, std::span<const std::uint8_t> bytes,
                         std::span<std::uint8_t> out) {
  const std::size_t expected = encoded_size(encoding, out.size());
  if (bytes.size() != expected) {
    throw std::invalid_argument("decode_observations: " + std::to_string(out.size()) + " cells need " +
                                std::to_string(expected) + " bytes, got " + std::to_string(bytes.size()));
  }
  if (encoding == ObservationEncoding::kRawU8) {
    if (!out.empty()) std::memcpy(out.data(), bytes.data(), out.size());
    return;
  }
  const std::size_t full = out.size() / 4;
  for (std::size_t i = 0; i < full; ++i) std::memcpy(out.data() + 4 * i, kUnpack[bytes[i]].data(), 4);
  for (std::size_t j = 4 * full; j < out.size(); ++j) out[j] = kUnpack[bytes[full]][j % 4];
}

std::vector<std::uint8_t> decode_observations(ObservationEncoding encoding, std::span<const std::uint8_t> bytes,
                                              std::size_t cells) {
  std::vector<std::uint8_t> out(cells);
  decode_observations(encoding, bytes, out);
  return out;
}

}  // namespace surveyor::wire
