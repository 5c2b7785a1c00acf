#pragma once
// The threads the SPH loops share their work among: one team per process, sized by
// set_thread_count (the programs' --threads; by default the CPUs this process may run on).
//
// Why not OpenMP: a step meets at about a dozen barriers, and an OpenMP team spins at each one
// (libgomp's default spin count). With another busy process on the cores, the spinning thread
// holds the core that the thread it waits for needs (docs/decisions.md P-4). These members wait
// on futexes after a short spin (std::atomic::wait), so a waiting thread gives its core back.
//
// Call order:
//
//   set_thread_count(n);                              // once, before the first loop (0: default)
//   parallel_for(n, [&](std::size_t i) { ... });      // static split of [0, n) over the team
//   std::atomic<std::size_t> next{0};
//   thread_team().run([&](const TeamMember& m) {      // a region: several loops, barriers
//     m.for_static(n, f); m.barrier(); m.for_dynamic(next, blocks, g); m.barrier(); ...
//   });
//
// Loops of fewer than min_parallel_particles() items run on the calling thread only: for a few
// hundred particles waking the team costs as much as the work. The results never depend on the
// thread count: each loop's iterations write disjoint data, and the pair loop's order of addition
// is fixed by its cell blocks (interaction.hpp).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

namespace wavebroker::sph {

class ThreadTeam;

/// One member's view of a running region (ThreadTeam::run).
class TeamMember {
 public:
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Every member waits here until all have arrived.
  void barrier() const;
  /// f(i) for this member's contiguous share of [0, n).
  template <class F>
  void for_static(std::size_t n, F&& f) const {
    const std::size_t begin = n * rank_ / size_, end = n * (rank_ + 1) / size_;
    for (std::size_t i = begin; i < end; ++i) f(i);
  }
  /// f(i) for the items of [0, n) this member takes one at a time from the shared counter next
  /// (for items of uneven cost); next must be 0 when the loop starts (one counter per loop).
  template <class F>
  void for_dynamic(std::atomic<std::size_t>& next, std::size_t n, F&& f) const {
    for (std::size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) f(i);
  }

 private:
  friend class ThreadTeam;
  TeamMember(ThreadTeam& team, int rank, int size) : team_(team), rank_(rank), size_(size) {}
  ThreadTeam& team_;
  int rank_, size_;
};

/// Whether the team pays: the wall time of a recurring region (the pair loop, ThreadTeam::
/// run_timed) with the team and on one thread, window by window, keeping the faster. With another
/// busy process on the cores the team is slower than one thread (its members wait at every
/// barrier for a member that is not running); the loops then run on the calling thread until a
/// probe finds the team faster again. The results do not depend on the choice.
class TeamGovernor {
 public:
  static constexpr int kWindow = 16;     ///< regions timed per mode before a decision
  static constexpr double kStale = 5.0;  ///< [s] a mode's time older than this is probed again
  static constexpr double kMargin = 0.95;  ///< switch only to a mode this much faster

  /// The mode of the next region: true with the team, false on the calling thread.
  bool parallel() const { return !adaptive_ || parallel_; }
  /// One timed region [s] in the mode parallel() gave; now [s] on a steady clock.
  void record(double seconds, double now);
  /// false: always the team (tests of the team itself); true (the default): measured.
  void set_adaptive(bool on) { adaptive_ = on; }
  /// Mean region time of the last window in each mode [s] (0: not measured yet).
  double mean(bool parallel_mode) const { return mean_[parallel_mode ? 1 : 0]; }
  /// Times the mode changed.
  std::size_t switches() const { return switches_; }

 private:
  bool adaptive_ = true;
  bool parallel_ = true;
  int count_ = 0;
  double sum_ = 0.0;
  double mean_[2] = {0.0, 0.0};   // [serial, parallel]
  double when_[2] = {-1e300, -1e300};
  std::size_t switches_ = 0;
};

class ThreadTeam {
 public:
  /// size >= 1 members: the calling thread and size - 1 workers.
  explicit ThreadTeam(int size);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return size_; }
  /// body(member) on every member, the caller as rank 0, or on the caller alone as a team of one
  /// when the governor says the team does not pay; returns when every member has returned. One
  /// region at a time (not reentrant). The body must not throw: a region cannot be left half done
  /// (the others would wait at its barriers), so a throw from a team's body ends the program.
  void run(const std::function<void(const TeamMember&)>& body);
  /// run(), timed for the governor: for the one region that recurs and dominates (the pair loop).
  void run_timed(const std::function<void(const TeamMember&)>& body);
  TeamGovernor& governor() { return governor_; }

 private:
  friend class TeamMember;
  void work(int rank);

  int size_;
  std::vector<std::thread> workers_;
  TeamGovernor governor_;
  std::atomic<int> barrier_count_{0};         // members arrived at the current barrier
  std::atomic<std::uint64_t> barrier_phase_{0};  // bumped when the last one arrives
  std::atomic<std::uint64_t> generation_{0};  // bumped to start a region
  std::atomic<int> running_{0};               // workers still in the region
  const std::function<void(const TeamMember&)>* body_ = nullptr;
  bool stop_ = false;
};

/// The CPUs this process may run on (its affinity mask).
int available_cpus();
/// Sets the process's team size; n = 0: available_cpus(). Call before the first loop, or between
/// runs (not while a region runs). Throws InputError for n < 0 or n > 256.
void set_thread_count(int n);
/// The process's team (created on first use with the size set, or available_cpus()).
ThreadTeam& thread_team();

/// The team for a loop over n items: the process's team when use_threads(n), else a team of one
/// (the calling thread).
ThreadTeam& team_for(std::size_t n);

/// Fewest items for which the loops use the team (2048 by default; tests set 0 to exercise the
/// threads on small cases).
inline std::atomic<std::size_t>& min_parallel_particles() {
  static std::atomic<std::size_t> n{2048};
  return n;
}

/// True when a loop over `n` particles should use the team.
inline bool use_threads(std::size_t n) {
  return n >= min_parallel_particles().load() && thread_team().size() > 1;
}

/// f(i) for every i in [0, n), split statically over the team when use_threads(n).
template <class F>
void parallel_for(std::size_t n, F&& f) {
  if (!use_threads(n)) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  thread_team().run([&](const TeamMember& m) { m.for_static(n, f); });
}

/// Like parallel_for with one accumulator per member: f(i, acc) for every i, the members'
/// accumulators (each starting at init) then folded in rank order with combine(a, b). For
/// counts and maxima, whose result does not depend on the split.
template <class T, class F, class C>
T parallel_reduce(std::size_t n, T init, F&& f, C&& combine) {
  if (!use_threads(n)) {
    T acc = init;
    for (std::size_t i = 0; i < n; ++i) f(i, acc);
    return acc;
  }
  ThreadTeam& team = thread_team();
  std::vector<T> part(static_cast<std::size_t>(team.size()), init);
  team.run([&](const TeamMember& m) {
    T acc = init;
    m.for_static(n, [&](std::size_t i) { f(i, acc); });
    part[static_cast<std::size_t>(m.rank())] = acc;
  });
  T acc = init;
  for (const T& p : part) acc = combine(acc, p);
  return acc;
}

}  // namespace wavebroker::sph
