#pragma once
// Parallel loops of the CPU back end (OpenMP when the compiler has it, else serial).
#include <algorithm>
#include <cstdint>
#include <thread>

namespace disc
{
  // Threads when no count is given: the hardware's, at least one.
  inline int HardwareThreads()
  {
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }

  template <typename Body>
  void ParallelFor(int64_t count, int threads, const Body& body)
  {
#if defined(_OPENMP)
#  pragma omp parallel for schedule(static) num_threads(threads)
#endif
    for (int64_t i = 0; i < count; i++)
    {
      body(i);
    }
    (void) threads;
  }

  // The same with chunks of `chunk` items handed out as threads become free, for bodies of
  // uneven cost (chunk 1: a few large tasks of different sizes).
  template <typename Body>
  void ParallelForDynamic(int64_t count, int threads, const Body& body, int chunk = 1024)
  {
#if defined(_OPENMP)
#  pragma omp parallel for schedule(dynamic, chunk) num_threads(threads)
#endif
    for (int64_t i = 0; i < count; i++)
    {
      body(i);
    }
    (void) threads;
    (void) chunk;
  }

  // Sums body(i) in double, with a fixed split so the result does not depend on scheduling.
  template <typename Body>
  double ParallelSum(int64_t count, int threads, const Body& body)
  {
    double total = 0;
#if defined(_OPENMP)
#  pragma omp parallel for schedule(static) reduction(+ : total) num_threads(threads)
#endif
    for (int64_t i = 0; i < count; i++)
    {
      total += body(i);
    }
    (void) threads;
    return total;
  }
}
