#pragma once
// The bundled FNPF model as a wave source (kind "fnpf"): advance_to(t) steps the model forward
// until its stored time levels bracket t, and eta, u, w at any (x, z) come from the nodes by
// Lagrange interpolation of the stencil's width in x and in sigma (z mapped to sigma with the
// interpolated surface at each stored level), then cubic Lagrange interpolation over the four
// newest time levels. The model only steps forward: a time before the stored levels is an error.

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wave_sources/fnpf/fnpf_model.hpp"
#include "wave_sources/fnpf/fnpf_record.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::waves::fnpf {

class FnpfSource final : public WaveSource {
 public:
  /// `target` drives the generation zone (may be null without one); `description` is the spec's
  /// own summary for describe().
  /// advance_to refuses (InputError) to step more than `max_catch_up` [s] of simulated time in
  /// one call.
  FnpfSource(FnpfSettings settings, WaveSourcePtr target, double scene_depth,
             nlohmann::json description, double max_catch_up = 600.0);

  double eta(double x, double t) const override;
  double u(double x, double z, double t) const override;
  double w(double x, double z, double t) const override;
  /// The x- and time-weights once for the whole line (the broker asks for 64+ levels a step).
  std::size_t u_profile(double x, std::span<const double> z, double t,
                        std::span<double> out) const override;
  void advance_to(double t) override;
  bool ramping(double t) const override;
  nlohmann::json describe() const override;
  double depth() const override { return depth_; }
  /// The generation target's period; none without a target.
  std::optional<double> period() const override { return target_ ? target_->period() : std::nullopt; }

  /// Writes eta(x) to `file` every `every` steps from now on (fnpf_record.hpp).
  void record_to(const std::string& file, int every);

  /// The model itself (the two-way hook, tests). A change to its state through it shows in the
  /// source's answers after refresh_newest() (the newest stored level) or the next step.
  FnpfModel& model() { return model_; }
  /// Re-reads the newest stored level from the model's current state (same time).
  void refresh_newest();
  /// Called with the model before each of its steps in advance_to (the two-way coupling's
  /// blend, server/two_way_coupling.hpp); the newest stored level is re-read after it. Empty:
  /// none.
  void set_before_step(std::function<void(FnpfModel&)> hook) { before_step_ = std::move(hook); }
  const FnpfModel& model() const { return model_; }

 private:
  struct Level {
    double t = 0.0;
    std::vector<double> eta, u, w;
  };
  struct Weights {
    int n = 0;
    std::array<int, 4> level{};
    std::array<double, 4> w{};
  };
  /// What every level of one vertical line at (x, t) shares.
  struct Line {
    double surface = 0.0, h = 0.0;     // interpolated eta(x, t) and depth h(x) [m]
    Weights tw;
    int start = 0;                     // first column of the x-window
    std::vector<double> wx;            // its Lagrange weights
    std::array<double, 4> eta{};       // eta(x) at each stored level
  };
  void record();
  Weights time_weights(double t) const;
  Line line(double x, double t) const;
  void require_inside(double x) const;  ///< std::domain_error outside the model's flume
  double at(const Line& l, double z, bool horizontal) const;

  double max_catch_up_;
  WaveSourcePtr target_;  // before model_: the model keeps a pointer to it
  FnpfModel model_;
  double depth_;
  nlohmann::json description_;
  std::unique_ptr<FnpfRecord> record_;
  std::function<void(FnpfModel&)> before_step_;
  int record_every_ = 1;
  std::array<Level, 4> ring_;
  int count_ = 0, newest_ = -1;
};

}  // namespace wavebroker::waves::fnpf
