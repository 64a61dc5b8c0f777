#include "common/maps/generate.hpp"

#include <cctype>
#include <stdexcept>

#include <fmt/format.h>

#include "common/maps/generators.hpp"
#include "common/maps/invariants.hpp"
#include "common/maps/rng.hpp"

namespace surveyor::maps {
namespace {

// A candidate that breaks an invariant (rare: a door that found no place) is redrawn from the next
// stream; the attempt number is part of the stream, so redraws are as reproducible as first draws.
constexpr int kMaxAttempts = 64;

std::uint64_t stream_seed(MapKind kind, std::uint64_t seed, int index, int attempt) {
  std::uint64_t h = splitmix64(seed ^ (kind == MapKind::kD1 ? 0xD1D1D1D1ULL : 0xD2D2D2D2ULL));
  h = splitmix64(h ^ static_cast<std::uint64_t>(index));
  return splitmix64(h ^ (static_cast<std::uint64_t>(attempt) << 32));
}

}  // namespace

MapKind parse_map_kind(std::string_view text) {
  std::string lower;
  for (const char c : text) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (lower == "d1") return MapKind::kD1;
  if (lower == "d2") return MapKind::kD2;
  throw std::invalid_argument(fmt::format("unknown map kind '{}' (expected d1 or d2)", text));
}

std::string_view map_kind_name(MapKind kind) { return kind == MapKind::kD1 ? "d1" : "d2"; }

Map generate_map(MapKind kind, std::uint64_t seed, int index) {
  if (index < 0) throw std::invalid_argument(fmt::format("generate_map: negative index {}", index));
  const std::string name = fmt::format("{}-s{}-{:05}", map_kind_name(kind), seed, index);
  std::string problem;
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    Rng rng(stream_seed(kind, seed, index, attempt));
    Map map = kind == MapKind::kD1 ? detail::generate_d1(rng, name) : detail::generate_d2(rng, name);
    problem = invariant_violation(map);
    if (problem.empty()) return map;
  }
  throw std::logic_error(fmt::format("generate_map: {} attempts all failed, last: {}", kMaxAttempts, problem));
}

MapSet generate_map_set(MapKind kind, int count, std::uint64_t seed) {
  if (count <= 0) throw std::invalid_argument(fmt::format("generate_map_set: count {} is not positive", count));
  MapSet set;
  set.kind = std::string(map_kind_name(kind));
  set.seed = seed;
  set.source = "generated";
  set.maps.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) set.maps.push_back(generate_map(kind, seed, i));
  return set;
}

}  // namespace surveyor::maps
