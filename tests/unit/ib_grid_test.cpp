// The ib grid's field memory (grid.hpp's FieldAllocator): the same values as a std::vector's, and
// a large array aligned to 2 MiB with its whole 2 MiB pages advised as huge pages, the partial one
// at its end not. And parallel_region: a team only where shared and more than one thread may run.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <vector>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "grid.hpp"

namespace {

using fish::ib::Field;

// The VmFlags of the mapping of /proc/self/smaps that holds address a ("" if none is found).
std::string vm_flags_at(std::uintptr_t a) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = a >= lo && a < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

bool advised(std::uintptr_t a) { return vm_flags_at(a).find(" hg") != std::string::npos; }

TEST(IbGrid, AFieldHoldsWhatAVectorHolds) {
  Field big(1u << 20, 0.0), small(100, 1.5);
  for (double x : big) ASSERT_EQ(x, 0.0);
  for (std::size_t k = 0; k < big.size(); ++k) big[k] = static_cast<double>(k);
  Field copy = big;
  EXPECT_EQ(copy, big);
  copy.swap(small);
  EXPECT_EQ(copy.size(), 100u);
  EXPECT_EQ(small[12345], 12345.0);
  small.resize(3u << 20, -1.0);
  EXPECT_EQ(small[(1u << 20) - 1], static_cast<double>((1u << 20) - 1));
  EXPECT_EQ(small[(3u << 20) - 1], -1.0);
}

// The advice shows as the "hg" flag of the memory's mapping (Linux's smaps, where the kernel has
// transparent huge pages; skipped elsewhere). The partial page at the array's end keeps the
// ordinary pages: no memory is added. (40 MiB is above glibc's largest mmap threshold, so the
// array is a mapping of its own, whatever the tests before it allocated.)
TEST(IbGrid, ALargeFieldIsAdvisedAsHugePagesInside) {
  if (!std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled") || vm_flags_at(reinterpret_cast<std::uintptr_t>(&vm_flags_at)).empty())
    GTEST_SKIP() << "no transparent huge pages or no /proc/self/smaps here";
  constexpr std::uintptr_t page = std::uintptr_t{2} << 20;
  const Field big((5u << 20) + 1000, 0.0);  // 40 MiB and a partial page
  const auto begin = reinterpret_cast<std::uintptr_t>(big.data()), end = begin + big.size() * sizeof(double);
  EXPECT_EQ(begin % page, 0u);
  const std::uintptr_t lo = (begin + page - 1) / page * page, hi = end / page * page;
  ASSERT_GT(hi, lo);
  EXPECT_TRUE(advised(lo));
  EXPECT_TRUE(advised(hi - 1));
  if (begin < lo) {
    EXPECT_FALSE(advised(begin));
  }
  if (hi < end) {
    EXPECT_FALSE(advised(end - 1));
  }
}

// parallel_region runs its loops on a team where asked and threads are allowed, else once on this
// thread, the orphaned loop covering every index exactly once either way; inside a region it
// stays a team of one, as a nested region would be.
TEST(IbGrid, AParallelRegionIsEnteredOnlyWhereItIsShared) {
  const int before = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    for (const bool shared : {false, true}) {
      std::atomic<int> calls{0}, team{0};
      std::vector<int> hits(1000, 0);
      fish::ib::parallel_region(shared, [&] {
        ++calls;
        team = omp_get_num_threads();
#pragma omp for schedule(static) nowait
        for (int i = 0; i < 1000; ++i) ++hits[static_cast<std::size_t>(i)];
      });
      const int expected = shared ? threads : 1;
      EXPECT_EQ(calls, expected) << threads << " threads, shared " << shared;
      EXPECT_EQ(team, expected);
      EXPECT_EQ(omp_in_parallel(), 0);
      for (int h : hits) ASSERT_EQ(h, 1);
    }
  }
  omp_set_num_threads(2);
  std::atomic<int> inner{0};
#pragma omp parallel num_threads(2)
  fish::ib::parallel_region(true, [&] {
    if (omp_get_num_threads() == 1) ++inner;
  });
  EXPECT_EQ(inner, 2);  // each outer thread ran it alone
  omp_set_num_threads(before);
}

TEST(IbGrid, ACellIndexFarOffTheGridDoesNotOverflow) {
  using fish::ib::cell_index;
  EXPECT_EQ(cell_index(-3.0), -3);
  EXPECT_EQ(cell_index(17.0), 17);
  EXPECT_EQ(cell_index(2.2e9 / 0.01), 1 << 30);  // a body 2.2e9 m away on a 1 cm grid
  EXPECT_EQ(cell_index(-1e300), -(1 << 30));
  EXPECT_EQ(cell_index(HUGE_VAL), 1 << 30);
  EXPECT_EQ(cell_index(std::nan("")), -(1 << 30));
  EXPECT_EQ(cell_index(-(1 << 30)) - 1, -(1 << 30) - 1);  // room left for the callers' -1
}

}  // namespace
