// AVX-512 micro-kernels for the two product shapes of gemm.hpp, and the blocked loops around them.
//
// A tile of C (MR rows x NV vectors of 16 floats) lives in zmm registers for a whole block of k: each step
// broadcasts MR values of A and multiplies them with NV vectors of B (MR * NV fused multiply-adds). Neither
// operand is packed: A's rows are pointer lists (implicit im2col) and B's rows are already contiguous, so
// the only memory traffic is the operands themselves. bench/nn_bench.cpp reports the GFLOP/s the whole
// networks reach on them (docs/BENCHMARKS.md, "NN").
#include <algorithm>
#include <array>
#include <utility>

#include "common/nn/kernels/gemm.hpp"

#if defined(__AVX512F__)
// GCC 12 warns -Wmaybe-uninitialized inside its own AVX-512 headers once intrinsics are inlined
// (_mm512_undefined_ps initialises itself; GCC bug 105593, fixed in GCC 13). Silenced for this file only.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

namespace surveyor::nn::kernels {
namespace {

constexpr std::size_t to_size(int v) { return static_cast<std::size_t>(v); }
constexpr int kLanes = 16;
// k values per pass over C: the B block (kBlockK x NV*16 floats) stays in L1 while MR-row tiles stream by.
constexpr int kBlockK = 256;
// Rows per pass: the A block (kBlockM x kBlockK) stays in L2. A multiple of every MR below.
constexpr int kBlockM = 96;
// Reduction length per pass of gemm_at_b.
constexpr int kBlockKAtB = 512;
// Largest MR for NV = 1..4 vectors: MR * NV accumulators + NV B vectors + 1 broadcast fit in 32 registers.
constexpr std::array<int, 4> kMaxRows{12, 12, 8, 6};
// Widest tiles (vectors of 16 columns) while enough columns remain. Measured on the networks' shapes:
// gemm_rows is fastest with 4 x 6 (fewer broadcasts per FMA), gemm_at_b with 2 x 12 (fewer A re-reads).
constexpr int kRowsTileVectors = 4;
constexpr int kAtBTileVectors = 2;

// The part of K one pass covers: either whole segments [s_begin, s_begin + s_count) or one slice
// [t_begin, t_begin + t_len) of segment s_begin (s_count == 1). k_begin is its first column of A.
struct KRange {
  int s_begin;
  int s_count;
  int t_begin;
  int t_len;
  int k_begin;
};

struct RowsTileArgs {
  const float* const* a_rows;  // MR row pointers
  std::ptrdiff_t seg_stride;
  const float* b;  // B at row 0, column n0
  std::ptrdiff_t ldb;
  float* c;  // C at the tile's top-left
  std::ptrdiff_t ldc;
  __mmask16 tail;     // valid lanes of the last vector
  const float* bias;  // at column n0, or null
  bool load_c;        // add the existing C (accumulating or a later k pass)
  bool relu;
};

template <int MR, int NV>
void rows_tile(const KRange& kr, const RowsTileArgs& p) {
  __m512 acc[to_size(MR)][to_size(NV)];
#pragma GCC unroll 12
  for (int i = 0; i < MR; ++i)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) acc[i][v] = _mm512_setzero_ps();
  const float* bk = p.b + static_cast<std::ptrdiff_t>(kr.k_begin) * p.ldb;
  for (int s = 0; s < kr.s_count; ++s) {
    const float* a[to_size(MR)];
#pragma GCC unroll 12
    for (int i = 0; i < MR; ++i) a[i] = p.a_rows[i] + (kr.s_begin + s) * p.seg_stride + kr.t_begin;
    for (int t = 0; t < kr.t_len; ++t, bk += p.ldb) {
      __m512 bv[to_size(NV)];
#pragma GCC unroll 4
      for (int v = 0; v + 1 < NV; ++v) bv[v] = _mm512_loadu_ps(bk + v * kLanes);
      bv[NV - 1] = _mm512_maskz_loadu_ps(p.tail, bk + (NV - 1) * kLanes);
#pragma GCC unroll 12
      for (int i = 0; i < MR; ++i) {
        const __m512 av = _mm512_set1_ps(a[i][t]);
#pragma GCC unroll 4
        for (int v = 0; v < NV; ++v) acc[i][v] = _mm512_fmadd_ps(av, bv[v], acc[i][v]);
      }
    }
  }
  const __m512 zero = _mm512_setzero_ps();
#pragma GCC unroll 12
  for (int i = 0; i < MR; ++i) {
    float* c_row = p.c + i * p.ldc;
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) {
      const __mmask16 lanes = v + 1 < NV ? static_cast<__mmask16>(0xFFFF) : p.tail;
      __m512 x = acc[i][v];
      if (p.load_c) x = _mm512_add_ps(x, _mm512_maskz_loadu_ps(lanes, c_row + v * kLanes));
      if (p.bias != nullptr) x = _mm512_add_ps(x, _mm512_maskz_loadu_ps(lanes, p.bias + v * kLanes));
      if (p.relu) x = _mm512_max_ps(x, zero);
      _mm512_mask_storeu_ps(c_row + v * kLanes, lanes, x);
    }
  }
}

struct AtBTileArgs {
  int k;
  const float* const* a_rows;  // [k] pointers; MR values at a_rows[r] + a_offset
  std::ptrdiff_t a_offset;
  const float* const* b_rows;  // [k] pointers; NV*16 values at b_rows[r] + b_offset
  std::ptrdiff_t b_offset;
  float* c;
  std::ptrdiff_t ldc;
  __mmask16 tail;
  bool load_c;
};

template <int MR, int NV>
void at_b_tile(const AtBTileArgs& p) {
  __m512 acc[to_size(MR)][to_size(NV)];
#pragma GCC unroll 12
  for (int i = 0; i < MR; ++i)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) acc[i][v] = _mm512_setzero_ps();
  for (int r = 0; r < p.k; ++r) {
    const float* pa = p.a_rows[r] + p.a_offset;
    const float* pb = p.b_rows[r] + p.b_offset;
    __m512 bv[to_size(NV)];
#pragma GCC unroll 4
    for (int v = 0; v + 1 < NV; ++v) bv[v] = _mm512_loadu_ps(pb + v * kLanes);
    bv[NV - 1] = _mm512_maskz_loadu_ps(p.tail, pb + (NV - 1) * kLanes);
#pragma GCC unroll 12
    for (int i = 0; i < MR; ++i) {
      const __m512 av = _mm512_set1_ps(pa[i]);
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v) acc[i][v] = _mm512_fmadd_ps(av, bv[v], acc[i][v]);
    }
  }
#pragma GCC unroll 12
  for (int i = 0; i < MR; ++i) {
    float* c_row = p.c + i * p.ldc;
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) {
      const __mmask16 lanes = v + 1 < NV ? static_cast<__mmask16>(0xFFFF) : p.tail;
      __m512 x = acc[i][v];
      if (p.load_c) x = _mm512_add_ps(x, _mm512_maskz_loadu_ps(lanes, c_row + v * kLanes));
      _mm512_mask_storeu_ps(c_row + v * kLanes, lanes, x);
    }
  }
}

// Dispatch tables [NV - 1][MR - 1] so that edge tiles (fewer rows or vectors) run exact-size kernels.
using RowsKernel = void (*)(const KRange&, const RowsTileArgs&);
using AtBKernel = void (*)(const AtBTileArgs&);

template <int NV, std::size_t... R>
constexpr std::array<RowsKernel, 12> rows_kernels_for(std::index_sequence<R...>) {
  return {(static_cast<int>(R) < kMaxRows[NV - 1] ? &rows_tile<static_cast<int>(R) + 1, NV> : nullptr)...};
}
template <int NV, std::size_t... R>
constexpr std::array<AtBKernel, 12> at_b_kernels_for(std::index_sequence<R...>) {
  return {(static_cast<int>(R) < kMaxRows[NV - 1] ? &at_b_tile<static_cast<int>(R) + 1, NV> : nullptr)...};
}
constexpr auto kRows = std::make_index_sequence<12>{};
const std::array<std::array<RowsKernel, 12>, 4> kRowsKernels{rows_kernels_for<1>(kRows), rows_kernels_for<2>(kRows),
                                                             rows_kernels_for<3>(kRows), rows_kernels_for<4>(kRows)};
const std::array<std::array<AtBKernel, 12>, 4> kAtBKernels{at_b_kernels_for<1>(kRows), at_b_kernels_for<2>(kRows),
                                                           at_b_kernels_for<3>(kRows), at_b_kernels_for<4>(kRows)};

// Columns [n0, n0 + 16 * nv) of the next tile strip: nv vectors, the last one masked to what is left.
struct ColumnStrip {
  int nv;
  __mmask16 tail;
};
ColumnStrip column_strip(int remaining, int max_vectors) {
  const int nv = std::min(max_vectors, (remaining + kLanes - 1) / kLanes);
  const int last = remaining - (nv - 1) * kLanes;
  const int lanes = std::min(last, kLanes);
  return {nv, static_cast<__mmask16>(lanes == kLanes ? 0xFFFF : (1u << lanes) - 1u)};
}

// Calls fn(range, first, last) for consecutive k passes: whole segments grouped up to kBlockK, long
// segments split into kBlockK slices.
template <class Fn>
void for_each_k_pass(const SegmentedRows& a, Fn&& fn) {
  const int k = a.k();
  int s = 0;
  int t = 0;
  while (s < a.segments) {
    KRange r{};
    if (t == 0 && a.seg_len <= kBlockK) {
      const int count = std::max(1, std::min(a.segments - s, kBlockK / a.seg_len));
      r = KRange{s, count, 0, a.seg_len, s * a.seg_len};
      s += count;
    } else {
      const int len = std::min(kBlockK, a.seg_len - t);
      r = KRange{s, 1, t, len, s * a.seg_len + t};
      t += len;
      if (t == a.seg_len) {
        ++s;
        t = 0;
      }
    }
    fn(r, r.k_begin == 0, r.k_begin + r.s_count * r.t_len == k);
  }
}

}  // namespace

void gemm_rows(int m, int n, const SegmentedRows& a, StridedMatrix b, float* c, std::ptrdiff_t ldc,
               const Epilogue& epilogue) {
  if (m <= 0 || n <= 0) return;
  if (a.k() == 0) {  // an empty product: only the epilogue remains
    portable::gemm_rows(m, n, a, b, c, ldc, epilogue);
    return;
  }
  for_each_k_pass(a, [&](const KRange& kr, bool first, bool last) {
    for (int m0 = 0; m0 < m; m0 += kBlockM) {
      const int m_end = std::min(m, m0 + kBlockM);
      for (int n0 = 0; n0 < n; n0 += kLanes * kRowsTileVectors) {
        const ColumnStrip strip = column_strip(n - n0, kRowsTileVectors);
        const int max_rows = kMaxRows[static_cast<std::size_t>(strip.nv - 1)];
        RowsTileArgs args{nullptr,
                          a.seg_stride,
                          b.data + n0,
                          b.ld,
                          nullptr,
                          ldc,
                          strip.tail,
                          last && epilogue.bias ? epilogue.bias + n0 : nullptr,
                          !first || epilogue.accumulate,
                          last && epilogue.relu};
        for (int i0 = m0; i0 < m_end; i0 += max_rows) {
          const int rows = std::min(max_rows, m_end - i0);
          args.a_rows = a.rows + i0;
          args.c = c + i0 * ldc + n0;
          kRowsKernels[static_cast<std::size_t>(strip.nv - 1)][static_cast<std::size_t>(rows - 1)](kr, args);
        }
      }
    }
  });
}

void gemm_at_b(int m, int n, int k, IndirectRows a, IndirectRows b, float* c, std::ptrdiff_t ldc, bool accumulate) {
  if (m <= 0 || n <= 0) return;
  if (k <= 0) {
    portable::gemm_at_b(m, n, k, a, b, c, ldc, accumulate);
    return;
  }
  for (int k0 = 0; k0 < k; k0 += kBlockKAtB) {
    const int klen = std::min(kBlockKAtB, k - k0);
    for (int n0 = 0; n0 < n; n0 += kLanes * kAtBTileVectors) {
      const ColumnStrip strip = column_strip(n - n0, kAtBTileVectors);
      const int max_rows = kMaxRows[static_cast<std::size_t>(strip.nv - 1)];
      for (int i0 = 0; i0 < m; i0 += max_rows) {
        const int rows = std::min(max_rows, m - i0);
        const AtBTileArgs args{klen, a.rows + k0, a.offset + i0,       b.rows + k0, b.offset + n0, c + i0 * ldc + n0,
                               ldc,  strip.tail,  k0 > 0 || accumulate};
        kAtBKernels[static_cast<std::size_t>(strip.nv - 1)][static_cast<std::size_t>(rows - 1)](args);
      }
    }
  }
}

bool using_avx512() { return true; }

}  // namespace surveyor::nn::kernels

#else  // no AVX-512: the portable loops are the implementation

namespace surveyor::nn::kernels {
void gemm_rows(int m, int n, const SegmentedRows& a, StridedMatrix b, float* c, std::ptrdiff_t ldc,
               const Epilogue& epilogue) {
  portable::gemm_rows(m, n, a, b, c, ldc, epilogue);
}
void gemm_at_b(int m, int n, int k, IndirectRows a, IndirectRows b, float* c, std::ptrdiff_t ldc, bool accumulate) {
  portable::gemm_at_b(m, n, k, a, b, c, ldc, accumulate);
}
bool using_avx512() { return false; }
}  // namespace surveyor::nn::kernels

#endif

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace surveyor::nn::kernels {
namespace {

// The scalar transpose of the block [r0, r1) x [c0, c1).
void transpose_scalar(const float* src, int r0, int r1, int c0, int c1, std::ptrdiff_t ld_src, float* dst,
                      std::ptrdiff_t ld_dst) {
  for (int r = r0; r < r1; ++r)
    for (int col = c0; col < c1; ++col) dst[col * ld_dst + r] = src[r * ld_src + col];
}

#if defined(__AVX2__)
// dst[j][i] = src[i][j] for an 8 x 8 block, in registers: pairs of rows interleave (unpack), then pairs of
// pairs (shuffle), then the 128-bit halves swap (permute2f128).
void transpose_8x8(const float* src, std::ptrdiff_t ld_src, float* dst, std::ptrdiff_t ld_dst) {
  __m256 r[8];
  for (int i = 0; i < 8; ++i) r[i] = _mm256_loadu_ps(src + i * ld_src);
  __m256 t[8];
  for (int i = 0; i < 8; i += 2) {
    t[i] = _mm256_unpacklo_ps(r[i], r[i + 1]);      // a0 b0 a1 b1 | a4 b4 a5 b5
    t[i + 1] = _mm256_unpackhi_ps(r[i], r[i + 1]);  // a2 b2 a3 b3 | a6 b6 a7 b7
  }
  __m256 u[8];
  for (int i = 0; i < 8; i += 4) {
    u[i] = _mm256_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(1, 0, 1, 0));          // a0 b0 c0 d0 | a4 b4 c4 d4
    u[i + 1] = _mm256_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(3, 2, 3, 2));      // a1 b1 c1 d1 | a5 ...
    u[i + 2] = _mm256_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(1, 0, 1, 0));  // a2 ... | a6 ...
    u[i + 3] = _mm256_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(3, 2, 3, 2));  // a3 ... | a7 ...
  }
  for (int j = 0; j < 4; ++j) {
    _mm256_storeu_ps(dst + j * ld_dst, _mm256_permute2f128_ps(u[j], u[j + 4], 0x20));        // column j
    _mm256_storeu_ps(dst + (j + 4) * ld_dst, _mm256_permute2f128_ps(u[j], u[j + 4], 0x31));  // column j + 4
  }
}
#endif

}  // namespace

void transpose(const float* src, int rows, int cols, std::ptrdiff_t ld_src, float* dst, std::ptrdiff_t ld_dst) {
  constexpr int kTile = 32;  // square tiles keep both the reads and the writes within a few cache lines
  for (int r0 = 0; r0 < rows; r0 += kTile) {
    for (int c0 = 0; c0 < cols; c0 += kTile) {
      const int r1 = std::min(rows, r0 + kTile);
      const int c1 = std::min(cols, c0 + kTile);
#if defined(__AVX2__)
      const int r8 = r0 + (r1 - r0) / 8 * 8;  // the part of the tile covered by whole 8 x 8 blocks
      const int c8 = c0 + (c1 - c0) / 8 * 8;
      for (int r = r0; r < r8; r += 8)
        for (int col = c0; col < c8; col += 8)
          transpose_8x8(src + r * ld_src + col, ld_src, dst + col * ld_dst + r, ld_dst);
      transpose_scalar(src, r0, r8, c8, c1, ld_src, dst, ld_dst);
      transpose_scalar(src, r8, r1, c0, c1, ld_src, dst, ld_dst);
#else
      transpose_scalar(src, r0, r1, c0, c1, ld_src, dst, ld_dst);
#endif
    }
  }
}

}  // namespace surveyor::nn::kernels
