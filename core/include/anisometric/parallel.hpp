#pragma once
// Threads of the per-vertex and per-element stages (OpenMP when the core is built with it).
// Every parallel loop of the core cuts its range into fixed chunks and combines partial
// results in chunk order, so results do not depend on the number of threads.
// set_thread_count(0) = all cores; throws std::invalid_argument for n < 0.
namespace anisometric {

void set_thread_count(int n);
int thread_count();  // the number of threads parallel stages use

}  // namespace anisometric
