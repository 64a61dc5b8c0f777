// Reference loop nests for the two product shapes: correct on any CPU, no blocking, no intrinsics.
// Builds without AVX-512 run these; the tests hold the fast kernels to them.
#include <algorithm>

#include "common/nn/kernels/gemm.hpp"

namespace surveyor::nn::kernels::portable {

void gemm_rows(int m, int n, const SegmentedRows& a, StridedMatrix b, float* c, std::ptrdiff_t ldc,
               const Epilogue& epilogue) {
  for (int i = 0; i < m; ++i) {
    float* c_row = c + i * ldc;
    for (int j = 0; j < n; ++j) {
      float sum = 0.0f;
      int k = 0;
      for (int s = 0; s < a.segments; ++s) {
        const float* a_seg = a.rows[i] + s * a.seg_stride;
        for (int t = 0; t < a.seg_len; ++t, ++k) sum += a_seg[t] * b.data[k * b.ld + j];
      }
      if (epilogue.accumulate) sum += c_row[j];
      if (epilogue.bias != nullptr) sum += epilogue.bias[j];
      if (epilogue.relu) sum = std::max(sum, 0.0f);
      c_row[j] = sum;
    }
  }
}

void gemm_at_b(int m, int n, int k, IndirectRows a, IndirectRows b, float* c, std::ptrdiff_t ldc, bool accumulate) {
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      float sum = 0.0f;
      for (int r = 0; r < k; ++r) sum += a.rows[r][a.offset + i] * b.rows[r][b.offset + j];
      c[i * ldc + j] = accumulate ? c[i * ldc + j] + sum : sum;
    }
  }
}

}  // namespace surveyor::nn::kernels::portable
