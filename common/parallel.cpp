#include "parallel.hpp"

#include <omp.h>

#include <algorithm>

namespace fsiv {

namespace {
int threads = 1;
std::ptrdiff_t min_cells = default_min_parallel_cells;
}  // namespace

int available_cores() { return std::max(1, omp_get_num_procs()); }

int kernel_threads() { return threads; }

bool in_parallel_region() { return omp_in_parallel() != 0; }

std::ptrdiff_t min_parallel_cells() { return min_cells; }

void set_kernel_threads(int n, std::ptrdiff_t min_loop_cells) {
  threads = n < 1 ? available_cores() : n;
  min_cells = std::max<std::ptrdiff_t>(1, min_loop_cells);
}

}  // namespace fsiv
