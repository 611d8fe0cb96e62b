#pragma once
// Threads of the per-vertex and per-element stages (OpenMP when the core is built with it).
// Every parallel loop of the core cuts its range into fixed chunks and combines partial
// results in chunk order, so results do not depend on the number of threads.
// set_thread_count(0) = all cores; throws std::invalid_argument for n < 0.
// for_each_chunk rethrows the exception of the first failing chunk (in index order), so a
// parallel loop reports the same element as the serial loop would.
#include <algorithm>
#include <cstddef>
#include <exception>
#include <vector>

namespace anisometric {

void set_thread_count(int n);
int thread_count();  // the number of threads parallel stages use

// The chunk length of the parallel loops: below it a loop runs on one thread.
inline constexpr std::size_t kParallelChunk = 4096;

// body(begin, end) for the chunks [c chunk, min(n, (c+1) chunk)) of [0, n), in parallel
// when `parallel` and there are several chunks. Each chunk runs whole on one thread and in
// index order within; an exception leaves its chunk, and the one of the lowest chunk is
// rethrown after the loop.
template <class Body>
void for_each_chunk(std::size_t n, Body&& body, bool parallel = true, std::size_t chunk = kParallelChunk) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  if (chunks <= 1 || !parallel) {
    if (n > 0) body(std::size_t{0}, n);
    return;
  }
  std::vector<std::exception_ptr> failure(chunks);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t c = 0; c < static_cast<std::ptrdiff_t>(chunks); ++c) {
    const std::size_t b = static_cast<std::size_t>(c) * chunk;
    try {
      body(b, std::min(n, b + chunk));
    } catch (...) {
      failure[static_cast<std::size_t>(c)] = std::current_exception();
    }
  }
  for (const std::exception_ptr& f : failure)
    if (f) std::rethrow_exception(f);
}

// sum_i term(i) over 0..n-1: fixed chunks whose partial sums are added in chunk order, the
// same bits for any number of threads.
template <class Term>
double chunked_sum(std::size_t n, Term&& term) {
  const std::size_t chunks = (n + kParallelChunk - 1) / kParallelChunk;
  std::vector<double> partial(chunks, 0.0);
  for_each_chunk(n, [&](std::size_t b, std::size_t e) {
    double s = 0;
    for (std::size_t i = b; i < e; ++i) s += term(i);
    partial[b / kParallelChunk] = s;
  });
  double sum = 0;
  for (double p : partial) sum += p;
  return sum;
}

}  // namespace anisometric
