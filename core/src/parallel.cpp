#include "anisometric/parallel.hpp"

#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace anisometric {

void set_thread_count(int n) {
  if (n < 0) throw std::invalid_argument("threads must be >= 0 (0 = all cores), got " + std::to_string(n));
#ifdef _OPENMP
  omp_set_num_threads(n == 0 ? omp_get_num_procs() : n);
#endif
}

int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

}  // namespace anisometric
