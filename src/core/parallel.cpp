#include "core/parallel.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace mixsph {

int resolvedThreadCount(const ExecutionPolicy& policy) {
  if (policy.threads > 0) return policy.threads;
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

int teamThread() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

int teamSize() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

}  // namespace mixsph
