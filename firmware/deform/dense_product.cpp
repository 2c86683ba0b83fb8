#include "firmware/deform/dense_product.hpp"

#include <cstring>

#include "firmware/core/error.hpp"

namespace mimic::deform {
namespace {

// As in blend.cpp: x86-64 also gets an AVX2+FMA clone picked at load time; aarch64 gets NEON from
// the plain build (two 4-lane registers per 8-lane vector).
// Not under a sanitizer: the clones' resolver is instrumented and runs while the loader relocates
// the program, before the sanitizer's runtime is up (under TSan, test_mimicd crashed there).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define MIMIC_PRODUCT_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define MIMIC_PRODUCT_CLONES
#endif

typedef float Lanes8 __attribute__((vector_size(32)));

inline Lanes8 load8(const float* p) {
  Lanes8 v;
  std::memcpy(&v, p, sizeof v);  // unaligned
  return v;
}

inline float sum8(Lanes8 v) {
  return ((v[0] + v[4]) + (v[1] + v[5])) + ((v[2] + v[6]) + (v[3] + v[7]));
}

// Two rows at a time: each 8-lane chunk of b's three columns is loaded once for both. An odd last
// row is paired with itself (its second result is dropped).
MIMIC_PRODUCT_CLONES
void kernel(int rows, int n, const float* __restrict A, const float* __restrict b0,
            const float* __restrict b1, const float* __restrict b2, float* __restrict o0,
            float* __restrict o1, float* __restrict o2) {
  const int n8 = n - n % 8;
  for (int i = 0; i < rows; i += 2) {
    const bool pair = i + 1 < rows;
    const float* a = A + static_cast<std::ptrdiff_t>(i) * n;
    const float* c = pair ? a + n : a;
    Lanes8 s0 = {}, s1 = {}, s2 = {}, t0 = {}, t1 = {}, t2 = {};
    for (int j = 0; j < n8; j += 8) {
      const Lanes8 x0 = load8(b0 + j), x1 = load8(b1 + j), x2 = load8(b2 + j);
      const Lanes8 p = load8(a + j), q = load8(c + j);
      s0 += p * x0;
      s1 += p * x1;
      s2 += p * x2;
      t0 += q * x0;
      t1 += q * x1;
      t2 += q * x2;
    }
    float r0 = sum8(s0), r1 = sum8(s1), r2 = sum8(s2);
    float u0 = sum8(t0), u1 = sum8(t1), u2 = sum8(t2);
    for (int j = n8; j < n; ++j) {
      r0 += a[j] * b0[j];
      r1 += a[j] * b1[j];
      r2 += a[j] * b2[j];
      u0 += c[j] * b0[j];
      u1 += c[j] * b1[j];
      u2 += c[j] * b2[j];
    }
    o0[i] = r0;
    o1[i] = r1;
    o2[i] = r2;
    if (pair) {
      o0[i + 1] = u0;
      o1[i + 1] = u1;
      o2[i + 1] = u2;
    }
  }
}

}  // namespace

void multiply_three_columns(const RowMatrixXfD& A, const MatrixX3fD& b, MatrixX3fD& out) {
  if (A.cols() != b.rows()) {
    throw Error("multiply_three_columns: " + std::to_string(A.rows()) + " by " +
                std::to_string(A.cols()) + " times " + std::to_string(b.rows()) + " by 3");
  }
  out.resize(A.rows(), 3);
  const auto rows = static_cast<int>(A.rows()), n = static_cast<int>(A.cols());
  kernel(rows, n, A.data(), b.col(0).data(), b.col(1).data(), b.col(2).data(), out.col(0).data(),
         out.col(1).data(), out.col(2).data());
}

}  // namespace mimic::deform
