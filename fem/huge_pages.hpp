#pragma once
#include <Eigen/SparseCore>
#include <cstddef>

// Transparent huge pages for the large arrays of a solve (K and M, the factor, the Krylov basis).
// Linux kernels configured with transparent_hugepage = madvise (Debian's default) back memory with
// 2 MB pages only where a program asks; otherwise a 291 600-DOF solid model touches its ~2 GB in
// 4 kB pages: 490 000 page faults, and the assembly alone took 2.05 s instead of 0.9-1.1 s on the
// 2-core benchmark machine of issue #20 (docs/performance.md). The advice must come before the first write: glibc returns
// blocks this large fresh from mmap, untouched.
namespace halewing::fem {

// Blocks below this size are left alone (a huge page is 2 MB; small blocks live in malloc's heap).
inline constexpr std::size_t kHugePageAdviceBytes = std::size_t(8) << 20;

// Advises [p, p + bytes) for huge pages when it is at least kHugePageAdviceBytes; advice only: a
// kernel without transparent huge pages ignores it, and nothing else changes.
void advise_huge_pages(void* p, std::size_t bytes);

// dst = src (pattern and values), with dst's arrays advised before they are written.
void copy_with_huge_pages(const Eigen::SparseMatrix<double>& src, Eigen::SparseMatrix<double>& dst);

}  // namespace halewing::fem
