// Fuzz target: the map-set file (common/maps/map_set.hpp).
// An input starting with 'S' is a whole file, as read from disk. Anything else is taken as the payload
// (the part after zlib): the target compresses it and writes a correct header around it, so the fuzzer
// reaches the map records behind the checksum and the compression it could not forge byte by byte.
// Good input must give maps that pass validate_map and survive an encode/parse round trip unchanged.
#include <zlib.h>

#include <stdexcept>
#include <vector>

#include "common/maps/map_set.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// Header (magic, version 1, CRC-32, sizes) + zlib stream of `payload`: the layout map_set.hpp documents.
std::vector<std::uint8_t> wrap_payload(std::span<const std::uint8_t> payload) {
  uLongf packed_len = compressBound(static_cast<uLong>(payload.size()));
  std::vector<std::uint8_t> packed(packed_len);
  if (compress2(packed.data(), &packed_len, payload.data(), static_cast<uLong>(payload.size()), 1) != Z_OK) {
    surveyor::fuzz::fuzz_fail("zlib compress2 failed");
  }
  std::vector<std::uint8_t> file{'S', 'V', 'Y', 'M', 'A', 'P', 'S', 0};
  put_le(file, 1, 4);
  put_le(file, crc32(crc32(0L, Z_NULL, 0), payload.data(), static_cast<uInt>(payload.size())), 4);
  put_le(file, payload.size(), 8);
  put_le(file, packed_len, 8);
  file.insert(file.end(), packed.begin(), packed.begin() + static_cast<std::ptrdiff_t>(packed_len));
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surveyor;
  const std::string source = "fuzz.svymaps";
  const std::span<const std::uint8_t> input(data, size);
  const std::vector<std::uint8_t> wrapped =
      size > 0 && data[0] == 'S' ? std::vector<std::uint8_t>() : wrap_payload(input);
  maps::MapSet set;
  try {
    set = maps::parse_map_set(wrapped.empty() ? input : std::span<const std::uint8_t>(wrapped), source);
  } catch (const std::runtime_error& e) {
    fuzz::expect_names_source(e, source);
    return 0;
  }
  fuzz::note("accepted: " + std::to_string(set.maps.size()) + " maps");
  for (const Map& map : set.maps) validate_map(map, source);  // throws (and so fails) on a broken map
  const std::vector<std::uint8_t> again = maps::encode_map_set(set, source);
  const maps::MapSet back = maps::parse_map_set(again, source);
  if (back.kind != set.kind || back.seed != set.seed || back.source != set.source ||
      back.maps.size() != set.maps.size()) {
    fuzz::fuzz_fail("map-set header changed in an encode/parse round trip");
  }
  for (std::size_t i = 0; i < set.maps.size(); ++i) {
    const Map& a = set.maps[i];
    const Map& b = back.maps[i];
    if (a.name != b.name || a.width != b.width || a.height != b.height || a.start != b.start ||
        a.obstacle != b.obstacle || a.building != b.building) {
      fuzz::fuzz_fail("a map changed in an encode/parse round trip");
    }
  }
  return 0;
}
