#include "fem/huge_pages.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>

namespace halewing::fem {

void advise_huge_pages(void* p, std::size_t bytes) {
  if (!p || bytes < kHugePageAdviceBytes) return;
  constexpr std::uintptr_t page = 4096;
  const std::uintptr_t b = (reinterpret_cast<std::uintptr_t>(p) + page - 1) & ~(page - 1);
  const std::uintptr_t e = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(page - 1);
  if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);  // a refusal changes nothing
}

void copy_with_huge_pages(const Eigen::SparseMatrix<double>& src, Eigen::SparseMatrix<double>& dst) {
  if (!src.isCompressed()) {
    dst = src;
    return;
  }
  const Eigen::Index n = src.outerSize(), nnz = src.nonZeros();
  dst.resize(src.rows(), src.cols());
  dst.data().clear();
  dst.data().resize(nnz);  // fresh, untouched arrays (Eigen's storage does not initialise them)
  advise_huge_pages(dst.valuePtr(), std::size_t(nnz) * sizeof(double));
  advise_huge_pages(dst.innerIndexPtr(), std::size_t(nnz) * sizeof(int));
  std::copy(src.outerIndexPtr(), src.outerIndexPtr() + n + 1, dst.outerIndexPtr());
  std::copy(src.innerIndexPtr(), src.innerIndexPtr() + nnz, dst.innerIndexPtr());
  std::copy(src.valuePtr(), src.valuePtr() + nnz, dst.valuePtr());
}

}  // namespace halewing::fem
