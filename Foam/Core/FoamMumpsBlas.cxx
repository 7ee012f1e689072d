// Single-column dgemm and dtrsm calls of MUMPS (and sgemm and strsm of its single precision),
// routed to the matrix-vector kernels (libfoamvtk_mumps.so only: its link wraps MUMPS's
// references, -Wl,--wrap=dgemm_,--wrap=dtrsm_,--wrap=sgemm_,--wrap=strsm_).
//
// MUMPS's solve with one right-hand side calls dgemm and dtrsm with one column, front by front.
// OpenBLAS 0.3.21 (Debian 12) takes its blocked level-3 path for them: it packs both operands and
// takes a buffer for each call. perf on the warm periodic 10,000-cell frame put 40 % of MUMPS's
// solve there. The same products by dgemv and dtrsv (same library) read each operand once.
// Measured (one core, the same run with and without, load 0.6-1.0; before the workspace's huge
// pages and NEMIN 8 in FoamLinearSolverMumps.cxx): the warm periodic
// 10,000-cell frame's 15 solves 0.344 -> 0.276 s; a warm tiled 10^5-cell frame's 36 solves
// 10.35 -> 8.37 s, its factorizations 57.5 s either way.
#include "FoamLinearSolver.h"

#include <atomic>
#include <cstddef>

namespace
{
std::atomic<long long> Routed{ 0 };

bool Is(const char* c, char upper)
{
  return *c == upper || *c == upper - 'A' + 'a';
}
} // namespace

extern "C"
{
// Fortran BLAS with gfortran's hidden lengths of the character arguments (always 1 here).
void __real_dgemm_(const char* transa, const char* transb, const int* m, const int* n,
  const int* k, const double* alpha, const double* a, const int* lda, const double* b,
  const int* ldb, const double* beta, double* c, const int* ldc, std::size_t, std::size_t);
void __real_dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag,
  const int* m, const int* n, const double* alpha, const double* a, const int* lda, double* b,
  const int* ldb, std::size_t, std::size_t, std::size_t, std::size_t);
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
  const int* lda, const double* x, const int* incx, const double* beta, double* y,
  const int* incy, std::size_t);
void dtrsv_(const char* uplo, const char* trans, const char* diag, const int* n, const double* a,
  const int* lda, double* x, const int* incx, std::size_t, std::size_t, std::size_t);
// The same in single precision (SMUMPS: the mixed-precision back-end's factor).
void __real_sgemm_(const char* transa, const char* transb, const int* m, const int* n,
  const int* k, const float* alpha, const float* a, const int* lda, const float* b,
  const int* ldb, const float* beta, float* c, const int* ldc, std::size_t, std::size_t);
void __real_strsm_(const char* side, const char* uplo, const char* transa, const char* diag,
  const int* m, const int* n, const float* alpha, const float* a, const int* lda, float* b,
  const int* ldb, std::size_t, std::size_t, std::size_t, std::size_t);
void sgemv_(const char* trans, const int* m, const int* n, const float* alpha, const float* a,
  const int* lda, const float* x, const int* incx, const float* beta, float* y,
  const int* incy, std::size_t);
void strsv_(const char* uplo, const char* trans, const char* diag, const int* n, const float* a,
  const int* lda, float* x, const int* incx, std::size_t, std::size_t, std::size_t);
} // extern "C"

namespace
{
template <typename T, typename Gemv, typename Gemm>
void RouteGemm(Gemv gemv, Gemm gemm, const char* transa, const char* transb, const int* m,
  const int* n, const int* k, const T* alpha, const T* a, const int* lda, const T* b,
  const int* ldb, const T* beta, T* c, const int* ldc, std::size_t la, std::size_t lb)
{
  // C = alpha op(A) op(B) + beta C with C one column: y = alpha op(A) x + beta y, x the column
  // of op(B) (B's column, or B's row with the stride ldb). k > 0: gemv would return at once
  // for an empty product where gemm still scales C by beta.
  if (*n == 1 && *m > 0 && *k > 0)
  {
    const int one = 1;
    const int incx = Is(transb, 'N') ? 1 : *ldb;
    if (Is(transa, 'N'))
    {
      gemv("N", m, k, alpha, a, lda, b, &incx, beta, c, &one, 1);
    }
    else
    {
      gemv("T", k, m, alpha, a, lda, b, &incx, beta, c, &one, 1);
    }
    Routed.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  gemm(transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc, la, lb);
}

template <typename T, typename Trsv, typename Trsm>
void RouteTrsm(Trsv trsv, Trsm trsm, const char* side, const char* uplo, const char* transa,
  const char* diag, const int* m, const int* n, const T* alpha, const T* a, const int* lda, T* b,
  const int* ldb, std::size_t ls, std::size_t lu, std::size_t lt, std::size_t ld)
{
  // op(A) X = B (left, B one column) or X op(A) = B (right, B one row: op(A)^T x = b, along
  // B's row with the stride ldb). Only alpha = 1, which is what MUMPS passes: trsm sets B to
  // zero for alpha = 0 without reading it, a scaling would not.
  const int one = 1;
  if (*alpha == T(1) && Is(side, 'L') && *n == 1 && *m > 0)
  {
    trsv(uplo, transa, diag, m, a, lda, b, &one, 1, 1, 1);
    Routed.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (*alpha == T(1) && Is(side, 'R') && *m == 1 && *n > 0)
  {
    trsv(uplo, Is(transa, 'N') ? "T" : "N", diag, n, a, lda, b, ldb, 1, 1, 1);
    Routed.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  trsm(side, uplo, transa, diag, m, n, alpha, a, lda, b, ldb, ls, lu, lt, ld);
}
} // namespace

extern "C"
{
__attribute__((visibility("hidden"))) void __wrap_dgemm_(const char* transa, const char* transb,
  const int* m, const int* n, const int* k, const double* alpha, const double* a, const int* lda,
  const double* b, const int* ldb, const double* beta, double* c, const int* ldc,
  std::size_t la, std::size_t lb)
{
  RouteGemm(dgemv_, __real_dgemm_, transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc,
    la, lb);
}

__attribute__((visibility("hidden"))) void __wrap_dtrsm_(const char* side, const char* uplo,
  const char* transa, const char* diag, const int* m, const int* n, const double* alpha,
  const double* a, const int* lda, double* b, const int* ldb, std::size_t ls, std::size_t lu,
  std::size_t lt, std::size_t ld)
{
  RouteTrsm(dtrsv_, __real_dtrsm_, side, uplo, transa, diag, m, n, alpha, a, lda, b, ldb, ls, lu,
    lt, ld);
}

__attribute__((visibility("hidden"))) void __wrap_sgemm_(const char* transa, const char* transb,
  const int* m, const int* n, const int* k, const float* alpha, const float* a, const int* lda,
  const float* b, const int* ldb, const float* beta, float* c, const int* ldc, std::size_t la,
  std::size_t lb)
{
  RouteGemm(sgemv_, __real_sgemm_, transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc,
    la, lb);
}

__attribute__((visibility("hidden"))) void __wrap_strsm_(const char* side, const char* uplo,
  const char* transa, const char* diag, const int* m, const int* n, const float* alpha,
  const float* a, const int* lda, float* b, const int* ldb, std::size_t ls, std::size_t lu,
  std::size_t lt, std::size_t ld)
{
  RouteTrsm(strsv_, __real_strsm_, side, uplo, transa, diag, m, n, alpha, a, lda, b, ldb, ls, lu,
    lt, ld);
}
} // extern "C"

namespace foam
{
long long MumpsSingleColumnBlasCalls()
{
  return Routed.load(std::memory_order_relaxed);
}
} // namespace foam
