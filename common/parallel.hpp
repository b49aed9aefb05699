#pragma once
/// \file parallel.hpp
/// Threads for the cell and element kernels (OpenMP).
///
/// Only loops whose iterations write disjoint cells and read nothing another iteration
/// writes run in parallel, and no loop here reduces: a run gives the same bits on any
/// number of threads (tests/test_threads.cpp). CHOLMOD and BLAS stay on one thread
/// (spd_solver.hpp): their factorizations are small and their threads only wait.
/// The count is the process's: `fsiv run --threads N` sets it (default: every core);
/// the library's default is 1, so that tests and callers that run several simulations
/// at once do not oversubscribe the cores.
///
/// Waiting threads sleep (OMP_WAIT_POLICY=passive, which the fsiv executable sets for
/// itself unless the environment already says; compare/main.cpp). Spinning, two 201^2
/// runs side by side on two threads each on this 2-core machine took 180 ms a step
/// against 49 ms with one thread each: a thread spun at each join for a partner the
/// other run had descheduled. Sleeping, they take 49 ms, and one run alone 42.6 ms
/// (47 on one thread).
#include <cstddef>
#include <exception>

#include "fields.hpp"

namespace fsiv {

/// Below this many cells a loop runs on one thread by default: there a fork and join
/// costs about what the loop does. The elastic-wall cavity at 201^2, solid phase on two
/// threads: 22.2 ms a step with loops of 16384 cells or more split (only a few are),
/// 16.9 with 4096, 16.3 with 1024, 17.5 with 256 (one thread: 22.2).
constexpr std::ptrdiff_t default_min_parallel_cells = 4096;

/// The kernels' thread count (>= 1).
int kernel_threads();
/// The smallest loop, in cells, that is split over them.
std::ptrdiff_t min_parallel_cells();
/// Sets both; n < 1 means every core the process may use.
void set_kernel_threads(int n, std::ptrdiff_t min_cells = default_min_parallel_cells);
/// The cores the process may use.
int available_cores();
/// Whether the caller already runs on one of the kernels' threads: a loop there stays
/// on that thread (no nested teams).
bool in_parallel_region();

/// f(k) for k in [0, n), split into contiguous blocks over the kernels' threads if the
/// loop visits at least min_parallel_cells() cells in all.
template <class F>
void parallel_for(std::ptrdiff_t n, std::ptrdiff_t cells, F&& f) {
  const int threads = kernel_threads();
  if (threads <= 1 || n < 2 || cells < min_parallel_cells() || in_parallel_region()) {
    for (std::ptrdiff_t k = 0; k < n; ++k) f(k);
    return;
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::ptrdiff_t k = 0; k < n; ++k) f(k);
}

/// first() and second() side by side on two of the kernels' threads (in turn on one):
/// for two independent serial jobs, such as the fast sweeps extending a velocity's two
/// components. Each job's own loops then run on its thread alone. An exception thrown
/// by either is rethrown here, the first job's first.
template <class F, class G>
void parallel_invoke(F&& first, G&& second) {
  if (kernel_threads() < 2 || in_parallel_region()) {
    first();
    second();
    return;
  }
  std::exception_ptr failed[2];
#pragma omp parallel sections num_threads(2)
  {
#pragma omp section
    {
      try {
        first();
      } catch (...) {
        failed[0] = std::current_exception();
      }
    }
#pragma omp section
    {
      try {
        second();
      } catch (...) {
        failed[1] = std::current_exception();
      }
    }
  }
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
}

/// f(i, j) for every interior cell, rows split over the kernels' threads.
template <class F>
void parallel_for_each_cell(const Grid& g, F&& f) {
  parallel_for(g.ny, static_cast<std::ptrdiff_t>(g.nx) * g.ny, [&](std::ptrdiff_t j) {
    for (int i = 0; i < g.nx; ++i) f(i, static_cast<int>(j));
  });
}

/// The same over a region's cells, or over every cell if it is null.
template <class F>
void parallel_for_each_cell(const Grid& g, const CellRegion* region, F&& f) {
  if (region) region->parallel_for_each(f);
  else parallel_for_each_cell(g, f);
}

template <class F>
void CellRegion::parallel_for_each(F&& f) const {
  parallel_for(static_cast<std::ptrdiff_t>(runs_.size()), static_cast<std::ptrdiff_t>(cells_), [&](std::ptrdiff_t k) {
    const Run& run = runs_[static_cast<size_t>(k)];
    for (int i = run.i_begin; i < run.i_end; ++i) f(i, run.j);
  });
}

}  // namespace fsiv
