#include "common/maps/map_set.hpp"

#include <zlib.h>

#include <array>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "common/maps/byte_io.hpp"
#include "common/util/atomic_file.hpp"

namespace surveyor::maps {
namespace {

constexpr std::array<std::uint8_t, 8> kMagic{'S', 'V', 'Y', 'M', 'A', 'P', 'S', 0};
constexpr std::size_t kHeaderBytes = 32;
// zlib cannot expand data by more than about 1032:1, so a header claiming more is corrupt; the absolute
// cap keeps a corrupt header from asking for more memory than any real set needs.
constexpr std::uint64_t kMaxExpansion = 1100;
constexpr std::uint64_t kMaxPayloadBytes = std::uint64_t{1} << 32;
// The smallest possible map record (empty name, 1 x 1 cells): count is checked against the payload size.
constexpr std::size_t kMinMapRecordBytes = 2 + 8 + 2;

std::vector<std::uint8_t> pack_bits(const std::vector<std::uint8_t>& cells) {
  std::vector<std::uint8_t> bits((cells.size() + 7) / 8, 0);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i] != 0) bits[i / 8] = static_cast<std::uint8_t>(bits[i / 8] | (1u << (i % 8)));
  }
  return bits;
}

std::vector<std::uint8_t> unpack_bits(std::span<const std::uint8_t> bits, std::size_t n) {
  std::vector<std::uint8_t> cells(n);
  for (std::size_t i = 0; i < n; ++i) cells[i] = static_cast<std::uint8_t>((unsigned{bits[i / 8]} >> (i % 8)) & 1u);
  return cells;
}

std::uint32_t crc_of(std::span<const std::uint8_t> data) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // crc32 takes a uInt length: feed large buffers in chunks.
  for (std::size_t off = 0; off < data.size();) {
    const std::size_t n = std::min<std::size_t>(data.size() - off, std::size_t{1} << 30);
    crc = crc32(crc, data.data() + off, static_cast<uInt>(n));
    off += n;
  }
  return static_cast<std::uint32_t>(crc);
}

Map read_map(detail::ByteReader& in, const std::string& source, std::size_t index) {
  in.set_context(fmt::format("map {}", index));
  Map map;
  map.name = in.str16();
  map.width = in.u16();
  map.height = in.u16();
  map.start.x = in.u16();
  map.start.y = in.u16();
  if (map.width < 1 || map.height < 1 || map.width > kMaxMapSide || map.height > kMaxMapSide) {
    throw std::runtime_error(fmt::format("{}: map {} ('{}') has size {}x{}, outside 1..{}", source, index, map.name,
                                         map.width, map.height, kMaxMapSide));
  }
  const auto n = static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height);
  map.obstacle = unpack_bits(in.bytes((n + 7) / 8), n);
  map.building = unpack_bits(in.bytes((n + 7) / 8), n);
  validate_map(map, fmt::format("{}: map {} ('{}')", source, index, map.name));
  return map;
}

}  // namespace

MapSet read_map_set(const std::filesystem::path& path) {
  const std::string file = read_file(path);
  return parse_map_set(std::span(reinterpret_cast<const std::uint8_t*>(file.data()), file.size()), path.string());
}

std::string describe_map_set(const std::filesystem::path& path, const MapSet& set) {
  if (!set.generated()) return fmt::format("{} (imported, {} maps)", path.filename().string(), set.maps.size());
  return fmt::format("{} (kind {}, seed {}, {} maps)", path.filename().string(), set.kind, set.seed, set.maps.size());
}

MapSet read_nonempty_map_set(const std::filesystem::path& path) {
  MapSet set = read_map_set(path);
  if (set.maps.empty()) throw std::runtime_error(fmt::format("{}: map set holds no maps", path.string()));
  return set;
}

MapSet parse_map_set(std::span<const std::uint8_t> file, const std::string& source) {
  const std::uint8_t* bytes = file.data();
  if (file.size() < kHeaderBytes) {
    throw std::runtime_error(
        fmt::format("{}: truncated map-set file: {} bytes, the header alone is {}", source, file.size(), kHeaderBytes));
  }
  if (std::memcmp(bytes, kMagic.data(), kMagic.size()) != 0) {
    throw std::runtime_error(fmt::format("{}: not a Surveyor map-set file (bad magic)", source));
  }
  detail::ByteReader header(std::span(bytes + kMagic.size(), kHeaderBytes - kMagic.size()), source);
  const std::uint32_t version = header.u32();
  const std::uint32_t crc = header.u32();
  const std::uint64_t payload_bytes = header.u64();
  const std::uint64_t compressed_bytes = header.u64();
  if (version != kMapSetVersion) {
    throw std::runtime_error(
        fmt::format("{}: map-set version {} is not supported (expected {})", source, version, kMapSetVersion));
  }
  if (compressed_bytes != file.size() - kHeaderBytes) {
    throw std::runtime_error(fmt::format("{}: {} map-set file: header promises {} compressed bytes, file holds {}",
                                         source,
                                         compressed_bytes > file.size() - kHeaderBytes ? "truncated" : "oversized",
                                         compressed_bytes, file.size() - kHeaderBytes));
  }
  if (payload_bytes > kMaxPayloadBytes || payload_bytes > compressed_bytes * kMaxExpansion + 64) {
    throw std::runtime_error(fmt::format("{}: corrupt header: {} payload bytes from {} compressed", source,
                                         payload_bytes, compressed_bytes));
  }
  std::vector<std::uint8_t> payload(static_cast<std::size_t>(payload_bytes));
  uLongf out_len = static_cast<uLongf>(payload.size());
  const int rc = uncompress(payload.data(), &out_len, bytes + kHeaderBytes, static_cast<uLong>(compressed_bytes));
  if (rc != Z_OK || out_len != payload.size()) {
    throw std::runtime_error(
        fmt::format("{}: corrupt compressed data ({})", source, rc == Z_OK ? "wrong length" : zError(rc)));
  }
  if (crc_of(payload) != crc) {
    throw std::runtime_error(fmt::format("{}: checksum mismatch: the map data is corrupt", source));
  }

  detail::ByteReader in(payload, source);
  MapSet set;
  set.kind = in.str16();
  set.seed = in.u64();
  set.source = in.str32();
  const std::uint32_t count = in.u32();
  if (count > in.remaining() / kMinMapRecordBytes) {
    throw std::runtime_error(
        fmt::format("{}: header claims {} maps but holds only {} bytes", source, count, in.remaining()));
  }
  set.maps.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i) set.maps.push_back(read_map(in, source, i));
  if (in.remaining() != 0) {
    throw std::runtime_error(fmt::format("{}: {} unexpected bytes after the last map", source, in.remaining()));
  }
  return set;
}

void write_map_set(const std::filesystem::path& path, const MapSet& set) {
  const std::vector<std::uint8_t> data = encode_map_set(set, path.string());
  write_file_atomically(path, std::as_bytes(std::span(data.data(), data.size())));
}

std::vector<std::uint8_t> encode_map_set(const MapSet& set, const std::string& source) {
  detail::ByteWriter out;
  out.str16(set.kind);
  out.u64(set.seed);
  out.str32(set.source);
  out.u32(static_cast<std::uint32_t>(set.maps.size()));
  for (std::size_t i = 0; i < set.maps.size(); ++i) {
    const Map& map = set.maps[i];
    validate_map(map, fmt::format("{}: map {} ('{}')", source, i, map.name));
    if (map.name.size() > std::numeric_limits<std::uint16_t>::max()) {
      throw std::runtime_error(fmt::format("{}: map {} has a name longer than 65535 bytes", source, i));
    }
    out.str16(map.name);
    out.u16(static_cast<std::uint16_t>(map.width));
    out.u16(static_cast<std::uint16_t>(map.height));
    out.u16(static_cast<std::uint16_t>(map.start.x));
    out.u16(static_cast<std::uint16_t>(map.start.y));
    out.bytes(pack_bits(map.obstacle));
    out.bytes(pack_bits(map.building));
  }
  const std::vector<std::uint8_t>& payload = out.buffer();
  uLongf packed_len = compressBound(static_cast<uLong>(payload.size()));
  std::vector<std::uint8_t> packed(packed_len);
  if (compress2(packed.data(), &packed_len, payload.data(), static_cast<uLong>(payload.size()), 6) != Z_OK) {
    throw std::runtime_error(fmt::format("{}: zlib compression failed", source));
  }
  detail::ByteWriter file;
  file.bytes(kMagic);
  file.u32(kMapSetVersion);
  file.u32(crc_of(payload));
  file.u64(payload.size());
  file.u64(packed_len);
  file.bytes(std::span(packed.data(), packed_len));
  return std::move(file.buffer());
}

}  // namespace surveyor::maps
