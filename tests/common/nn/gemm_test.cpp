// The AVX-512 product kernels against the portable loops, over shapes that hit every tile edge case.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "common/nn/kernels/gemm.hpp"
#include "common/nn/rng.hpp"

namespace surveyor::nn::kernels {
namespace {

std::vector<float> random_values(std::size_t n, Rng& rng) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.uniform() * 2.0 - 1.0);
  return v;
}

float max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
  float worst = 0.0f;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

struct RowsCase {
  int m, n, seg_len, segments;
};

TEST(Gemm, RowsMatchesPortableOnEdgeShapes) {
  Rng rng(1);
  const RowsCase cases[] = {{1, 1, 1, 1},    {7, 5, 3, 2},     {13, 17, 9, 3},    {12, 64, 64, 1},  {25, 65, 300, 1},
                            {97, 33, 48, 3}, {200, 100, 8, 8}, {6, 512, 1030, 1}, {50, 129, 20, 20}};
  for (const RowsCase& c : cases) {
    const int k = c.seg_len * c.segments;
    const std::ptrdiff_t seg_stride = c.seg_len + 5;  // gaps between segments, as in a padded image row
    const std::ptrdiff_t row_stride = seg_stride * c.segments + 3;
    const auto a_storage = random_values(static_cast<std::size_t>(row_stride * c.m), rng);
    std::vector<const float*> rows(static_cast<std::size_t>(c.m));
    for (int i = 0; i < c.m; ++i) rows[static_cast<std::size_t>(i)] = a_storage.data() + i * row_stride;
    const std::ptrdiff_t ldb = c.n + 2;
    const auto b = random_values(static_cast<std::size_t>(ldb * k), rng);
    const auto bias = random_values(static_cast<std::size_t>(c.n), rng);
    const std::ptrdiff_t ldc = c.n + 1;
    for (int variant = 0; variant < 3; ++variant) {
      const Epilogue epilogue{variant >= 1 ? bias.data() : nullptr, variant == 1, variant == 2};
      auto fast = random_values(static_cast<std::size_t>(ldc * c.m), rng);
      auto reference = fast;
      const SegmentedRows a{rows.data(), c.seg_len, c.segments, seg_stride};
      gemm_rows(c.m, c.n, a, {b.data(), ldb}, fast.data(), ldc, epilogue);
      portable::gemm_rows(c.m, c.n, a, {b.data(), ldb}, reference.data(), ldc, epilogue);
      EXPECT_LT(max_abs_diff(fast, reference), 2e-5f * static_cast<float>(k))
          << "m=" << c.m << " n=" << c.n << " k=" << k << " variant " << variant;
    }
  }
}

TEST(Gemm, AtBMatchesPortableOnEdgeShapes) {
  Rng rng(2);
  const int shapes[][3] = {{1, 1, 1}, {13, 17, 3}, {12, 32, 600}, {37, 45, 1100}, {100, 64, 7}, {8, 16, 2048}};
  for (const auto& s : shapes) {
    const int m = s[0], n = s[1], k = s[2];
    const auto a_storage = random_values(static_cast<std::size_t>((m + 4) * k), rng);
    const auto b_storage = random_values(static_cast<std::size_t>((n + 4) * k), rng);
    std::vector<const float*> a_rows(static_cast<std::size_t>(k)), b_rows(static_cast<std::size_t>(k));
    for (int r = 0; r < k; ++r) {
      a_rows[static_cast<std::size_t>(r)] = a_storage.data() + r * (m + 4);
      b_rows[static_cast<std::size_t>(r)] = b_storage.data() + r * (n + 4);
    }
    for (bool accumulate : {false, true}) {
      auto fast = random_values(static_cast<std::size_t>(m * n), rng);
      auto reference = fast;
      gemm_at_b(m, n, k, {a_rows.data(), 2}, {b_rows.data(), 1}, fast.data(), n, accumulate);
      portable::gemm_at_b(m, n, k, {a_rows.data(), 2}, {b_rows.data(), 1}, reference.data(), n, accumulate);
      EXPECT_LT(max_abs_diff(fast, reference), 2e-5f * static_cast<float>(k)) << "m=" << m << " n=" << n << " k=" << k;
    }
  }
}

TEST(Gemm, RowResultDoesNotDependOnWhichTileComputesIt) {
  // The same row computed alone (a 1-row edge tile) and inside a full block must agree bit for bit:
  // that is what makes forward results independent of batch size and thread count.
  Rng rng(3);
  const int m = 50, n = 70, k = 300;
  const auto a = random_values(static_cast<std::size_t>(m) * k, rng);
  const auto b = random_values(static_cast<std::size_t>(k) * n, rng);
  std::vector<const float*> rows(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) rows[static_cast<std::size_t>(i)] = a.data() + i * k;
  std::vector<float> all(static_cast<std::size_t>(m) * n), one(static_cast<std::size_t>(n));
  gemm_rows(m, n, {rows.data(), k, 1, 0}, {b.data(), n}, all.data(), n, {});
  for (int i = 0; i < m; ++i) {
    gemm_rows(1, n, {rows.data() + i, k, 1, 0}, {b.data(), n}, one.data(), n, {});
    for (int j = 0; j < n; ++j) ASSERT_EQ(one[static_cast<std::size_t>(j)], all[static_cast<std::size_t>(i * n + j)]);
  }
}

TEST(Gemm, TransposeSwapsRowsAndColumns) {
  const float src[6] = {1, 2, 3, 4, 5, 6};  // 2 x 3
  float dst[6] = {};
  transpose(src, 2, 3, 3, dst, 2);
  const float expected[6] = {1, 4, 2, 5, 3, 6};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(dst[i], expected[i]);
}

TEST(Gemm, TransposeOfBlockedAndRaggedSizesWithLeadingDimensions) {
  // Sizes that mix whole 8 x 8 register blocks, partial 32 x 32 tiles and scalar edges.
  for (const auto& [rows, cols] : {std::pair{37, 45}, std::pair{64, 512}, std::pair{8, 8}, std::pair{7, 9}}) {
    const int ld_src = cols + 3;
    const int ld_dst = rows + 5;
    std::vector<float> src(static_cast<std::size_t>(rows * ld_src));
    for (std::size_t i = 0; i < src.size(); ++i) src[i] = static_cast<float>(i);
    std::vector<float> dst(static_cast<std::size_t>(cols * ld_dst), -1.0f);
    transpose(src.data(), rows, cols, ld_src, dst.data(), ld_dst);
    for (int j = 0; j < cols; ++j) {
      for (int i = 0; i < ld_dst; ++i) {
        const float want = i < rows ? src[static_cast<std::size_t>(i * ld_src + j)] : -1.0f;  // padding untouched
        ASSERT_EQ(dst[static_cast<std::size_t>(j * ld_dst + i)], want)
            << rows << "x" << cols << " at " << i << "," << j;
      }
    }
  }
}

}  // namespace
}  // namespace surveyor::nn::kernels
