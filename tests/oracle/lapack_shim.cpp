// GHMM (Debian 0.9~rc3) is built against ATLAS's clapack interface and leaves these three
// symbols undefined; thin wrappers over LAPACKE supply them. The enum arguments arrive as ints
// with ATLAS's values (row major 101, column major 102; upper 121, lower 122), which are also
// LAPACKE's layout constants.
#include <lapacke.h>

#include <vector>

extern "C" {

// ATLAS's pivot indices are 0-based, LAPACK's 1-based; GHMM reads them (the determinant's sign)
// and hands them back to clapack_dgetri, so convert both ways.
int clapack_dgetrf(int order, int m, int n, double* a, int lda, int* ipiv) {
  const int info = LAPACKE_dgetrf(order, m, n, a, lda, ipiv);
  for (int i = 0; i < (m < n ? m : n); ++i) --ipiv[i];
  return info;
}

int clapack_dgetri(int order, int n, double* a, int lda, const int* ipiv) {
  std::vector<lapack_int> one(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) one[static_cast<std::size_t>(i)] = ipiv[i] + 1;
  return LAPACKE_dgetri(order, n, a, lda, one.data());
}

int clapack_dpotrf(int order, int uplo, int n, double* a, int lda) {
  return LAPACKE_dpotrf(order, uplo == 121 ? 'U' : 'L', n, a, lda);
}

}  // extern "C"
