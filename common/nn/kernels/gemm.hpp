#pragma once
// The two matrix-product shapes every layer reduces to, on operands described by row pointers so that
// convolutions need no im2col copy: a row of "patches" is a list of pointers into the (padded) NHWC input.
//
//   gemm_rows:  C[M][N] = A[M][K] * B[K][N]      forward of conv / linear / transposed conv, input grads
//   gemm_at_b:  C[M][N] = sum_k A[k][M] B[k][N]  weight gradients (the reduction runs over positions)
//
// Both are single-threaded; layers split the work into tasks (see common/nn/thread_pool.hpp). Every output
// element is accumulated in a fixed k order that does not depend on M, N, the tile it falls in or the thread
// that computes it, so a sample's forward result is bit-identical at any batch size and thread count.
//
// On an AVX-512 build (SURVEYOR_NATIVE on this CPU) the products run hand-written 512-bit micro-kernels;
// elsewhere a portable loop nest computes the same sums (tests compare the two).
#include <cstddef>

namespace surveyor::nn::kernels {

// Left operand of gemm_rows. Row m, column k = s * seg_len + t (segment s, offset t) is
// rows[m][s * seg_stride + t]. A plain row-major matrix is one segment of length K; an implicit im2col
// row is one segment per kernel row (seg_len = kernel_w * channels, seg_stride = padded row length).
struct SegmentedRows {
  const float* const* rows = nullptr;  // [M] pointers, one per output row
  int seg_len = 0;                     // contiguous floats per segment
  int segments = 1;                    // segments per row; K = seg_len * segments
  std::ptrdiff_t seg_stride = 0;       // distance in floats between consecutive segments of a row

  [[nodiscard]] int k() const { return seg_len * segments; }
};

// Row-major matrix with leading dimension `ld` (floats between consecutive rows).
struct StridedMatrix {
  const float* data = nullptr;
  std::ptrdiff_t ld = 0;
};

// Rows reached through pointers: row k starts at rows[k] + offset.
struct IndirectRows {
  const float* const* rows = nullptr;
  std::ptrdiff_t offset = 0;
};

// What happens to each output element after the product: c = relu?(product + (accumulate ? c : 0) + bias[n]).
struct Epilogue {
  const float* bias = nullptr;  // [N] or null
  bool relu = false;
  bool accumulate = false;  // add to the existing C instead of overwriting it
};

// C[M][N] (ldc floats per row) from A (M rows, a.k() columns) and B [a.k()][N].
void gemm_rows(int m, int n, const SegmentedRows& a, StridedMatrix b, float* c, std::ptrdiff_t ldc,
               const Epilogue& epilogue);

// C[M][N] (+)= sum over k < K of A[k][0..M) (M contiguous floats at a.rows[k] + a.offset) times
// B[k][0..N) (N contiguous floats at b.rows[k] + b.offset). Used for weight gradients, where k runs over
// the output positions of a batch chunk.
void gemm_at_b(int m, int n, int k, IndirectRows a, IndirectRows b, float* c, std::ptrdiff_t ldc, bool accumulate);

// dst[j][i] = src[i][j] for i < rows, j < cols; src has ld_src floats per row, dst ld_dst.
void transpose(const float* src, int rows, int cols, std::ptrdiff_t ld_src, float* dst, std::ptrdiff_t ld_dst);

// True when this build runs the AVX-512 micro-kernels.
[[nodiscard]] bool using_avx512();

namespace portable {
// The reference loop nests (always compiled; the tests compare the fast kernels against them).
void gemm_rows(int m, int n, const SegmentedRows& a, StridedMatrix b, float* c, std::ptrdiff_t ldc,
               const Epilogue& epilogue);
void gemm_at_b(int m, int n, int k, IndirectRows a, IndirectRows b, float* c, std::ptrdiff_t ldc, bool accumulate);
}  // namespace portable

}  // namespace surveyor::nn::kernels
