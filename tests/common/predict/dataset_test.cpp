// The predictor's dataset: deterministic for a seed at any thread count, observations consistent with the
// truth, exposure levels in range; the 8 symmetries of the square.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "common/maps/generate.hpp"
#include "common/models/map_predictor.hpp"
#include "common/predict/dataset.hpp"
#include "common/predict/evaluate.hpp"
#include "common/util/atomic_file.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/temp_dir.hpp"

namespace surveyor::predict {
namespace {

std::vector<Map> d1_maps(int n) { return maps::generate_map_set(maps::MapKind::kD1, n, 7).maps; }

DatasetConfig small_config(std::uint64_t seed) {
  return {.seed = seed,
          .snapshots_per_episode = 3,
          .min_exposure = 0.1,
          .max_exposure = 0.4,
          .random_walk_fraction = 0.5,
          .max_steps = 60};
}

bool same(const Dataset& a, const Dataset& b) {
  if (a.samples.size() != b.samples.size()) return false;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const Sample& x = a.samples[i];
    const Sample& y = b.samples[i];
    if (x.map != y.map || x.exposure != y.exposure || x.explorer != y.explorer || x.observed != y.observed)
      return false;
  }
  return true;
}

TEST(Dataset, IsDeterministicForASeedAtAnyThreadCountAndChangesWithTheSeed) {
  const auto maps = d1_maps(4);
  const Dataset a = make_dataset(maps, small_config(5), 1);
  const Dataset b = make_dataset(maps, small_config(5), 2);
  const Dataset c = make_dataset(maps, small_config(6), 1);
  ASSERT_FALSE(a.samples.empty());
  EXPECT_TRUE(same(a, b));
  EXPECT_FALSE(same(a, c));
  std::set<Explorer> explorers;
  for (const Sample& s : a.samples) explorers.insert(s.explorer);
  EXPECT_EQ(explorers.size(), 2U) << "both explorers should appear with random_walk_fraction 0.5 on 4 maps";
}

TEST(Dataset, ObservationsAgreeWithTheTruthAndFrontierLevelsAreInRange) {
  const auto maps = d1_maps(3);
  const Dataset d = make_dataset(maps, small_config(11), 1);
  for (const Sample& s : d.samples) {
    const Map& m = d.maps[static_cast<std::size_t>(s.map)];
    ASSERT_EQ(s.observed.size(), static_cast<std::size_t>(m.cell_count()));
    int exposed = 0;
    int building = 0;
    for (std::size_t i = 0; i < s.observed.size(); ++i) {
      const std::uint8_t v = s.observed[i];
      building += m.building[i];
      if (v == models::kCellUnknown) continue;
      ASSERT_EQ(v == models::kCellObstacle, m.obstacle[i] != 0) << "cell " << i;
      exposed += m.building[i];
    }
    EXPECT_NEAR(s.exposure, static_cast<double>(exposed) / building, 1e-6);
    if (s.explorer == Explorer::kFrontier) {
      EXPECT_GE(s.exposure, 0.1 - 1e-6);
      EXPECT_LE(s.exposure, 0.5);  // the step that crosses 0.4 may expose a few percent more
    }
  }
}

TEST(Dataset, FrontierSnapshotsReachEachLevelInOrder) {
  const Map m = maps::generate_map(maps::MapKind::kD1, 1000, 0);
  const std::vector<double> levels{0.25, 0.5};
  const auto s = frontier_snapshots(m, 0, levels, sim::EnvConfig{});
  ASSERT_EQ(s.size(), 2U);
  EXPECT_GE(s[0].exposure, 0.25F);
  EXPECT_LT(s[0].exposure, 0.35F);
  EXPECT_GE(s[1].exposure, 0.5F);
  const auto grouped = level_samples({m, m}, levels, sim::EnvConfig{}, 2);
  ASSERT_EQ(grouped.size(), 2U);
  EXPECT_EQ(grouped[1].samples.size(), 2U);
  EXPECT_EQ(grouped[1].samples[1].map, 1);
  EXPECT_EQ(grouped[0].samples[0].observed, s[0].observed);
}

std::string error_of_read(const std::filesystem::path& path, const std::string& key, const std::vector<Map>& maps) {
  try {
    (void)read_samples(path, key, maps);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(SamplesFile, RoundTripsAndRefusesAnotherKeyATruncatedFileAndSamplesThatDoNotFitTheMaps) {
  const auto maps = d1_maps(3);
  const Dataset d = make_dataset(maps, small_config(5), 1);
  const std::string key = dataset_key(maps, small_config(5));
  testing::TempDir dir;
  const auto file = dir.file("train.samples");
  write_samples(file, key, d.samples);
  Dataset back{maps, read_samples(file, key, maps)};
  EXPECT_TRUE(same(d, back));

  // The key changes with any config field and with the maps.
  DatasetConfig other = small_config(5);
  other.episodes_per_map = 2;
  EXPECT_NE(dataset_key(maps, other), key);
  EXPECT_NE(dataset_key(d1_maps(2), small_config(5)), key);
  Map changed = maps[2];
  changed.obstacle[changed.obstacle.size() / 2] ^= 1;
  EXPECT_NE(dataset_key({maps[0], maps[1], changed}, small_config(5)), key);
  EXPECT_EQ(dataset_key(maps, small_config(5)), key);

  std::string e = error_of_read(file, dataset_key(maps, other), maps);
  EXPECT_NE(e.find("train.samples: made for another dataset"), std::string::npos) << e;
  const std::string bytes = read_file(file);
  const auto cut = dir.write("cut.samples", bytes.substr(0, bytes.size() - 7));
  e = error_of_read(cut, key, maps);
  EXPECT_NE(e.find("cut.samples: data ends early in sample"), std::string::npos) << e;
  const auto junk = dir.write("junk.samples", "not a samples file at all");
  e = error_of_read(junk, key, maps);
  EXPECT_NE(e.find("junk.samples: not a samples file"), std::string::npos) << e;
  // A sample of map 2 read against two maps (same key, to reach the per-sample check).
  const std::vector<Map> fewer{maps[0], maps[1]};
  e = error_of_read(file, key, fewer);
  EXPECT_NE(e.find("does not fit the 2 maps"), std::string::npos) << e;
  e = error_of_read(dir.file("missing.samples"), key, maps);
  EXPECT_NE(e.find("missing.samples"), std::string::npos) << e;
}

TEST(Dataset, BadConfigNamesTheField) {
  DatasetConfig c = small_config(1);
  c.max_exposure = 0.05;
  try {
    validate(c);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_exposure"), std::string::npos) << e.what();
  }
}

TEST(Symmetry, EightDistinctImagesQuarterTurnsCycleAndSizesSwap) {
  // A 3 x 2 grid with distinct values.
  const std::vector<std::uint8_t> g{1, 2, 3, 4, 5, 6};
  std::vector<std::vector<std::uint8_t>> images;
  for (int s = 0; s < kSymmetries; ++s) {
    const auto [w, h] = symmetric_size(3, 2, s);
    EXPECT_EQ(w * h, 6);
    EXPECT_EQ(w, s % 2 == 0 ? 3 : 2);
    std::vector<std::uint8_t> out(6);
    apply_symmetry(g, 3, 2, s, out);
    for (const auto& other : images) EXPECT_NE(out, other) << "symmetry " << s << " repeats an earlier image";
    images.push_back(out);
  }
  // One quarter turn clockwise: 1 2 3  becomes  4 1
  //                            4 5 6          5 2
  //                                           6 3
  std::vector<std::uint8_t> turned(6);
  apply_symmetry(g, 3, 2, 1, turned);
  EXPECT_EQ(turned, (std::vector<std::uint8_t>{4, 1, 5, 2, 6, 3}));
  // A horizontal flip: 3 2 1 / 6 5 4.
  std::vector<std::uint8_t> flipped(6);
  apply_symmetry(g, 3, 2, 4, flipped);
  EXPECT_EQ(flipped, (std::vector<std::uint8_t>{3, 2, 1, 6, 5, 4}));
  // Four quarter turns are the identity.
  std::vector<std::uint8_t> x = g;
  int w = 3, h = 2;
  for (int k = 0; k < 4; ++k) {
    std::vector<std::uint8_t> y(6);
    apply_symmetry(x, w, h, 1, y);
    std::tie(w, h) = symmetric_size(w, h, 1);
    x = y;
  }
  EXPECT_EQ(x, g);
  std::vector<std::uint8_t> small(5);
  EXPECT_EQ(surveyor::testing::error_of<std::invalid_argument>([&] { apply_symmetry(g, 3, 2, 1, small); }),
            "apply_symmetry: symmetry 1 of 3x2x1 with 6 bytes in, 5 out");
  EXPECT_EQ(surveyor::testing::error_of<std::invalid_argument>([&] { apply_symmetry(g, 3, 2, 8, turned); }),
            "apply_symmetry: symmetry 8 of 3x2x1 with 6 bytes in, 6 out");
  EXPECT_EQ(surveyor::testing::error_of<std::invalid_argument>([&] { apply_symmetry(g, 3, 2, 1, turned, 0); }),
            "apply_symmetry: symmetry 1 of 3x2x0 with 6 bytes in, 6 out");
}

TEST(Symmetry, ACellsChannelsMoveTogether) {
  // The 3 x 2 grid above with two interleaved channels per cell (v, 10 v), as an observation image's.
  const std::vector<std::uint8_t> g{1, 10, 2, 20, 3, 30, 4, 40, 5, 50, 6, 60};
  std::vector<std::uint8_t> turned(12);
  apply_symmetry(g, 3, 2, 1, turned, 2);
  EXPECT_EQ(turned, (std::vector<std::uint8_t>{4, 40, 1, 10, 5, 50, 2, 20, 6, 60, 3, 30}));
  std::vector<std::uint8_t> odd(11);
  EXPECT_THROW(apply_symmetry(std::span(g).first(11), 3, 2, 1, odd, 2), std::invalid_argument);
}

}  // namespace
}  // namespace surveyor::predict
