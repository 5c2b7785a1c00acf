#pragma once
// Run-time swap of sources without a jump: from t0 to t0 + T_f the served field is
//   q = (1 - s(t)) q_old + s(t) q_new,   s(t) = (1 - cos(pi (t - t0) / T_f)) / 2
// for q in {eta, u, w}. Levels above one constituent's own surface take that constituent's value
// at its surface, so a query anywhere below the blended surface is defined.

#include <vector>

#include "wave_theory/ramp.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::waves {

class CrossFade final : public WaveSource {
 public:
  CrossFade(WaveSourcePtr from, WaveSourcePtr to, double t0, double fade_time);

  double eta(double x, double t) const override;
  double u(double x, double z, double t) const override;
  double w(double x, double z, double t) const override;
  /// The two sources' own profiles, blended: as cheap as both profiles together.
  std::size_t u_profile(double x, std::span<const double> z, double t,
                        std::span<double> out) const override;
  void advance_to(double t) override;
  bool ramping(double t) const override { return to_->ramping(t); }
  nlohmann::json describe() const override;
  double depth() const override { return to_->depth(); }
  std::optional<double> period() const override { return to_->period(); }  ///< the new source's

  /// True once t is past the end of the fade: the caller may then serve `release()` alone.
  bool finished(double t) const { return !weight_.active(t); }
  WaveSourcePtr release() { return std::move(to_); }
  /// How many fades are nested in this one, itself included (a swap during a swap nests).
  int nesting() const;

 private:
  WaveSourcePtr from_, to_;
  Ramp weight_;
};

}  // namespace wavebroker::waves
