#include "sph_client/sph/parallel.hpp"

#include <sched.h>

#include <cassert>
#include <chrono>
#include <exception>
#include <mutex>
#include <string>

#include "common/input_error.hpp"

namespace wavebroker::sph {

namespace {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// How long a waiting member spins before it sleeps on a futex [s]: long enough that a member
// whose partner runs gets on without a futex wake-up, short enough to give the core back soon
// when the partner is not running.
constexpr double kSpin = 200e-6;

// Waits until v != old: spins for kSpin, then sleeps on the futex.
template <class T>
void wait_changed(const std::atomic<T>& v, T old) {
  using clock = std::chrono::steady_clock;
  const auto until = clock::now() + std::chrono::duration<double>(kSpin);
  for (int k = 0;; ++k) {
    if (v.load(std::memory_order_acquire) != old) return;
    cpu_relax();
    if ((k & 63) == 63 && clock::now() > until) break;
  }
  while (v.load(std::memory_order_acquire) == old) v.wait(old, std::memory_order_acquire);
}

// A throw inside a region ends the program (noexcept), rather than leaving members at a barrier.
void call(const std::function<void(const TeamMember&)>& body, const TeamMember& m) noexcept { body(m); }

}  // namespace

void TeamMember::barrier() const {
  if (size_ == 1) return;
  ThreadTeam& t = team_;
  const std::uint64_t phase = t.barrier_phase_.load(std::memory_order_acquire);
  if (t.barrier_count_.fetch_add(1, std::memory_order_acq_rel) == size_ - 1) {
    t.barrier_count_.store(0, std::memory_order_relaxed);
    t.barrier_phase_.store(phase + 1, std::memory_order_release);
    t.barrier_phase_.notify_all();
    return;
  }
  wait_changed(t.barrier_phase_, phase);
}

ThreadTeam::ThreadTeam(int size) : size_(size) {
  assert(size >= 1);
  for (int rank = 1; rank < size; ++rank) workers_.emplace_back([this, rank] { work(rank); });
}

ThreadTeam::~ThreadTeam() {
  stop_ = true;
  generation_.fetch_add(1);
  generation_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadTeam::work(int rank) {
  std::uint64_t seen = 0;
  for (;;) {
    wait_changed(generation_, seen);
    seen = generation_.load(std::memory_order_acquire);
    if (stop_) return;
    call(*body_, TeamMember(*this, rank, size_));
    if (running_.fetch_sub(1, std::memory_order_acq_rel) == 1) running_.notify_one();
  }
}

void ThreadTeam::run(const std::function<void(const TeamMember&)>& body) {
  if (size_ == 1 || !governor_.parallel()) {
    body(TeamMember(*this, 0, 1));
    return;
  }
  body_ = &body;
  running_.store(size_ - 1, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_acq_rel);
  generation_.notify_all();
  call(body, TeamMember(*this, 0, size_));
  for (int r = running_.load(std::memory_order_acquire); r != 0;
       r = running_.load(std::memory_order_acquire)) {
    wait_changed(running_, r);
  }
}

void ThreadTeam::run_timed(const std::function<void(const TeamMember&)>& body) {
  if (size_ == 1) {
    body(TeamMember(*this, 0, 1));
    return;
  }
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  run(body);
  const auto t1 = clock::now();
  governor_.record(std::chrono::duration<double>(t1 - t0).count(),
                   std::chrono::duration<double>(t1.time_since_epoch()).count());
}

void TeamGovernor::record(double seconds, double now) {
  if (!adaptive_) return;
  sum_ += seconds;
  if (++count_ < kWindow) return;
  const int mode = parallel_ ? 1 : 0, other = 1 - mode;
  mean_[mode] = sum_ / count_;
  when_[mode] = now;
  count_ = 0;
  sum_ = 0.0;
  // Probe the other mode when its time is unknown or stale, else keep the faster.
  const bool probe = now - when_[other] > kStale;
  const bool faster = mean_[other] < kMargin * mean_[mode];
  if (probe || faster) {
    parallel_ = !parallel_;
    ++switches_;
  }
}

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  const int n = CPU_COUNT(&set);
  return n > 0 ? n : 1;
}

namespace {
std::mutex g_team_mutex;
std::unique_ptr<ThreadTeam> g_team;
int g_requested = 0;
}  // namespace

void set_thread_count(int n) {
  if (n < 0 || n > 256) {
    throw InputError("threads: expected 0 (the CPUs this process may use) to 256, got " +
                     std::to_string(n));
  }
  const std::lock_guard<std::mutex> lock(g_team_mutex);
  g_requested = n;
  const int size = n > 0 ? n : available_cpus();
  if (!g_team || g_team->size() != size) g_team = std::make_unique<ThreadTeam>(size);
}

ThreadTeam& thread_team() {
  const std::lock_guard<std::mutex> lock(g_team_mutex);
  if (!g_team) g_team = std::make_unique<ThreadTeam>(g_requested > 0 ? g_requested : available_cpus());
  return *g_team;
}

ThreadTeam& team_for(std::size_t n) {
  static ThreadTeam one(1);
  return use_threads(n) ? thread_team() : one;
}

}  // namespace wavebroker::sph
