#pragma once
// When the SPH loops share their work among OpenMP threads.
//
// A step of a few hundred particles costs microseconds; waking a thread team and meeting at the
// barriers of the colour schedule costs about as much, and far more when the cores are shared
// with another busy process (ctest -j, a broker on the same two cores): a spinning thread that
// waits for a descheduled one loses a whole time slice at every barrier. Below the threshold the
// loops therefore run on the calling thread only. The results do not depend on it (the pair loop
// is bit-identical for any thread count, tests/sph/test_interaction.cpp).
#include <atomic>
#include <cstddef>

namespace wavebroker::sph {

/// Fewest particles for which compute_rates, update_pressure and the wall correction use the
/// OpenMP team. 2048 by default: measured on 2 cores, 464 particles (10-s sloshing test) ran as
/// fast on one thread as on two alone, and 7x slower on two threads beside a second such run.
inline std::atomic<std::size_t>& min_parallel_particles() {
  static std::atomic<std::size_t> n{2048};
  return n;
}

/// True when a loop over `n` particles should use the thread team.
inline bool use_threads(std::size_t n) { return n >= min_parallel_particles().load(); }

}  // namespace wavebroker::sph
