#include "wave_sources/replay_wave.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/FFT>

#include "common/format.hpp"
#include "wave_sources/spec_keys.hpp"
#include "wave_theory/dispersion.hpp"
#include "wave_theory/ramp.hpp"

namespace wavebroker::waves {
namespace {

constexpr double kPi = std::numbers::pi;

/// Smallest 2^a 3^b 5^c >= n: sizes kissfft (Eigen's default FFT backend) factors quickly.
std::size_t fast_fft_size(std::size_t n) {
  for (std::size_t m = std::max<std::size_t>(n, 1);; ++m) {
    std::size_t r = m;
    for (std::size_t p : {2u, 3u, 5u}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

/// Cosine taper weight of sample time tau [s] from the nearer end of a span of length D [s]:
/// 0.5 (1 - cos(pi tau / T_tp)) within T_tp of an end, 1 elsewhere (Tukey window).
double taper_weight(double tau, double taper) {
  if (taper <= 0.0 || tau >= taper) return 1.0;
  if (tau <= 0.0) return 0.0;
  return 0.5 * (1.0 - std::cos(kPi * tau / taper));
}

}  // namespace

double ReplayWave::default_f_max(double depth, double g, double f_peak, double nyquist) {
  // omega^2 = g k tanh(kd) at k d = pi.
  const double k = kPi / depth;
  const double f_deep = std::sqrt(g * k * std::tanh(kPi)) / (2.0 * kPi);
  return std::min(nyquist, std::max(f_deep, 1.5 * f_peak));
}

ReplayWave::ReplayWave(const TimeSeries& measured, const ReplayParams& p)
    : p_(p), problems_(measured.problems), location_word_(measured.location_word) {
  if (!(p_.depth > 0.0) || !(p_.g > 0.0)) throw std::invalid_argument("replay: depth and g > 0");
  if (p_.direction != 1 && p_.direction != -1) throw std::invalid_argument("replay: direction");
  if (measured.t.size() < 4) throw std::invalid_argument("replay: fewer than 4 samples");
  record_ = resample_uniform(measured);
  const std::size_t n = record_.v.size();
  const double dt = record_.dt;

  if (p_.input == ReplayInput::paddle) {
    // dX/dt: centred (X_{i+1} - X_{i-1}) / (2 dt) inside, one-sided at the two ends.
    const auto& x = record_.v;
    velocity_.resize(n);
    velocity_.front() = (x[1] - x[0]) / dt;
    velocity_.back() = (x[n - 1] - x[n - 2]) / dt;
    for (std::size_t i = 1; i + 1 < n; ++i) velocity_[i] = (x[i + 1] - x[i - 1]) / (2.0 * dt);
    return;
  }

  mean_ = std::accumulate(record_.v.begin(), record_.v.end(), 0.0) / static_cast<double>(n);
  std::vector<double> demeaned(n);
  for (std::size_t i = 0; i < n; ++i) demeaned[i] = record_.v[i] - mean_;
  build_components(demeaned);
}

void ReplayWave::build_components(const std::vector<double>& demeaned) {
  const std::size_t n = demeaned.size();
  const double dt = record_.dt;
  const double duration = record_.t_end() - record_.t0;
  fft_size_ = fast_fft_size(2 * n);
  df_ = 1.0 / (static_cast<double>(fft_size_) * dt);
  const double nyquist = 0.5 / dt;
  f_min_ = p_.f_min.value_or(1.0 / duration);

  // The peak is looked for in the untapered, unpadded spectrum's band above f_min, and sets the
  // defaults of f_max and the taper; the spectrum used for the components comes after the taper.
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  auto transform = [&](const std::vector<double>& samples) {
    std::vector<double> padded(fft_size_, 0.0);
    std::copy(samples.begin(), samples.end(), padded.begin());
    fft.fwd(spectrum, padded);  // X_m = sum_j x_j e^{-2 pi i m j / M}, unscaled
  };
  transform(demeaned);
  const std::size_t first = static_cast<std::size_t>(std::max(1.0, std::ceil(f_min_ / df_ - 1e-9)));
  // The last bin below Nyquist (the Nyquist bin itself, phase-ambiguous, is dropped).
  const std::size_t half = (fft_size_ - 1) / 2;
  double largest = -1.0;
  for (std::size_t m = first; m <= half; ++m) {
    if (std::abs(spectrum[m]) > largest) {
      largest = std::abs(spectrum[m]);
      f_peak_ = static_cast<double>(m) * df_;
    }
  }
  f_max_ = p_.f_max.value_or(default_f_max(p_.depth, p_.g, f_peak_, nyquist));
  taper_ =
      p_.taper.value_or(std::min(f_peak_ > 0.0 ? 1.0 / f_peak_ : 0.05 * duration, 0.05 * duration));
  if (!(f_max_ > f_min_)) {
    throw std::invalid_argument("the band [f_min, f_max] = [" + number_text(f_min_) + ", " +
                                number_text(f_max_) + "] Hz is empty");
  }
  if (taper_ < 0.0 || 2.0 * taper_ > duration) {
    throw std::invalid_argument("the taper " + number_text(taper_) +
                                " s is negative or longer than half the record");
  }

  std::vector<double> tapered(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = std::min(static_cast<double>(i), static_cast<double>(n - 1 - i)) * dt;
    tapered[i] = demeaned[i] * taper_weight(tau, taper_);
  }
  transform(tapered);

  const double scale = 2.0 / static_cast<double>(fft_size_);
  for (std::size_t m = first; m <= half; ++m) {
    const double f = static_cast<double>(m) * df_;
    if (f > f_max_ * (1.0 + 1e-12)) break;
    const double omega = 2.0 * kPi * f;
    const double k = solve_dispersion(omega, p_.depth, p_.g);
    // x_j = (1/M) sum_m X_m e^{2 pi i m j / M} = sum_m a_m cos(omega_m (t_j - t0) + arg X_m) for
    // the real signal, i.e. cos(-omega_m t + phi_m) with phi_m = omega_m t0 - arg X_m.
    k_.push_back(k);
    sk_.push_back(p_.direction * k);
    omega_.push_back(omega);
    a_.push_back(scale * std::abs(spectrum[m]));
    a_omega_.push_back(a_.back() * omega);
    phase_.push_back(omega * record_.t0 - std::arg(spectrum[m]));
    inv_denominator_.push_back(1.0 / -std::expm1(-2.0 * k * p_.depth));  // 1 / (1 - e^{-2kd})
  }
}

double ReplayWave::envelope(double t) const {
  const double t0 = t_start(), t1 = t_end();
  if (t < t0 || t > t1) return 0.0;
  const Ramp rise{t0, taper_};
  // Rise after t0 and the mirror image before t1; Ramp with duration 0 is 1 everywhere.
  return rise(t) * rise(t0 + t1 - t);
}

bool ReplayWave::ramping(double t) const {
  return p_.input == ReplayInput::eta && t < t_start() + taper_;
}

double ReplayWave::theta(std::size_t n, double x, double t) const {
  return sk_[n] * (x - p_.x_gauge) - omega_[n] * t + phase_[n];
}

double ReplayWave::stretched(double z, double eta) const {
  const double d = p_.depth;
  return std::min((z + d) * d / (d + eta), d);  // z~ = (z + d) d / (d + eta), Wheeler (1970)
}

double ReplayWave::paddle_velocity(double t) const {
  if (p_.input != ReplayInput::paddle || t < t_start() || t > t_end()) return 0.0;
  const double s = (t - record_.t0) / record_.dt;
  const auto i = std::min(static_cast<std::size_t>(s), velocity_.size() - 2);
  const double w = s - static_cast<double>(i);
  return velocity_[i] + w * (velocity_[i + 1] - velocity_[i]);
}

double ReplayWave::eta(double x, double t) const {
  if (p_.input == ReplayInput::paddle) return 0.0;
  const double r = envelope(t);
  if (r == 0.0) return 0.0;
  double sum = 0.0;
  for (std::size_t n = 0; n < a_.size(); ++n) sum += a_[n] * std::cos(theta(n, x, t));
  return r * sum;
}

double ReplayWave::u(double x, double z, double t) const {
  const double surface = eta(x, t);
  require_in_water(z, surface, p_.depth, "replay u");
  if (p_.input == ReplayInput::paddle) return paddle_velocity(t);
  const double r = envelope(t);
  if (r == 0.0) return 0.0;
  const double zs = stretched(z, surface), d = p_.depth;
  double sum = 0.0;
  for (std::size_t n = 0; n < a_.size(); ++n) {
    const double p = std::exp(k_[n] * (zs - d)), q = std::exp(-k_[n] * (zs + d));
    sum += a_omega_[n] * (p + q) * inv_denominator_[n] * std::cos(theta(n, x, t));
  }
  return r * p_.direction * sum;
}

double ReplayWave::w(double x, double z, double t) const {
  const double surface = eta(x, t);
  require_in_water(z, surface, p_.depth, "replay w");
  if (p_.input == ReplayInput::paddle) return 0.0;
  const double r = envelope(t);
  if (r == 0.0) return 0.0;
  const double zs = stretched(z, surface), d = p_.depth;
  double sum = 0.0;
  for (std::size_t n = 0; n < a_.size(); ++n) {
    const double p = std::exp(k_[n] * (zs - d)), q = std::exp(-k_[n] * (zs + d));
    sum += a_omega_[n] * (p - q) * inv_denominator_[n] * std::sin(theta(n, x, t));
  }
  return r * sum;
}

std::size_t ReplayWave::u_profile(double x, std::span<const double> z, double t,
                                  std::span<double> out) const {
  const double d = p_.depth;
  const double r = envelope(t);
  std::vector<double> cos_theta(a_.size());
  double surface = 0.0;
  if (p_.input == ReplayInput::eta && r != 0.0) {
    for (std::size_t n = 0; n < a_.size(); ++n) {
      cos_theta[n] = std::cos(theta(n, x, t));
      surface += a_[n] * cos_theta[n];
    }
    surface *= r;
  }
  const double paddle = paddle_velocity(t);
  std::size_t above = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    double zi = z[i];
    if (zi > surface) {
      zi = surface;
      ++above;
    }
    if (zi < -d) require_in_water(zi, surface, d, "replay u_profile");  // throws
    if (p_.input == ReplayInput::paddle) {
      out[i] = paddle;
      continue;
    }
    if (r == 0.0) {
      out[i] = 0.0;
      continue;
    }
    const double zs = stretched(zi, surface);
    double sum = 0.0;
    for (std::size_t n = 0; n < a_.size(); ++n) {
      const double p = std::exp(k_[n] * (zs - d)), q = std::exp(-k_[n] * (zs + d));
      sum += a_omega_[n] * (p + q) * inv_denominator_[n] * cos_theta[n];
    }
    out[i] = r * p_.direction * sum;
  }
  return above;
}

nlohmann::json ReplayWave::describe() const {
  nlohmann::json problems = {{"missing_cells", problems_.missing_cells.size()},
                             {"repeated_times", problems_.repeated_times.size()},
                             {"gaps", problems_.gaps.size()}};
  if (!problems_.empty()) problems["detail"] = problems_.summary(5, location_word_);
  nlohmann::json j = {{"kind", "replay"},
                      {"file", p_.file},
                      {"column", p_.column},
                      {"depth", p_.depth},
                      {"g", p_.g},
                      {"t_start", t_start()},
                      {"t_end", t_end()},
                      {"duration", t_end() - t_start()},
                      {"sample_step", record_.dt},
                      {"samples", record_.v.size()},
                      {"problems", problems}};
  if (p_.input == ReplayInput::paddle) {
    double v_max = 0.0;
    for (double v : velocity_) v_max = std::max(v_max, std::abs(v));
    j["input"] = "paddle";
    j["max_velocity"] = v_max;
    j["note"] =
        "paddle mode: u(z,t) = dX/dt of the paddle displacement (centred differences), uniform "
        "over the depth at every x; eta = 0 and w = 0; zero outside [t_start, t_end]";
    return j;
  }
  j["input"] = "eta";
  j["x_gauge"] = p_.x_gauge;
  j["direction"] = p_.direction;
  j["f_min"] = f_min_;
  j["f_max"] = f_max_;
  j["f_peak"] = f_peak_;
  j["frequency_step"] = df_;
  j["components"] = a_.size();
  j["taper"] = taper_;
  j["mean_removed"] = mean_;
  j["note"] =
      "linear transfer of the record's components in [f_min, f_max] from x_gauge, Wheeler "
      "stretching; zero outside [t_start, t_end], tapered over `taper` s at both ends";
  return j;
}

// ---------------------------------------------------------------------------------------------
// Spec

namespace {

ColumnRef column_ref(const JsonFields& f, std::string_view key) {
  const auto& v = f.any(key);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer() && v.get<std::int64_t>() >= 0) {
    return static_cast<std::size_t>(v.get<std::int64_t>());
  }
  f.fail(key, "expected a column name (string) or a 0-based column index");
}

void refuse_in_paddle_mode(const JsonFields& f, std::initializer_list<std::string_view> keys) {
  for (auto key : keys) {
    if (f.has(key)) f.fail(key, "has no meaning in paddle mode (paddle_column is given)");
  }
}

// The record the spec names (text or HDF5), with its columns, scale and offset.
TimeSeries read_record(const JsonFields& f, ReplayParams& p, const char* value_key,
                       const FileAccess& files) {
  std::string format = f.string_or("format", "auto");
  if (format != "auto" && format != "text" && format != "hdf5") {
    f.fail("format", excerpt(format) + " is not \"auto\", \"text\" or \"hdf5\"");
  }
  // Opened once, checked (regular, not too large, beneath --data-dir for a client's name), and
  // read through that descriptor: nothing can block or swap the file in between.
  const OpenedFile file = open_for_reading(files, p.file, f.path("file"), kMaxFileBytes);
  if (format == "auto") format = looks_like_hdf5(file.path()) ? "hdf5" : "text";
  SeriesColumns columns;
  if (f.has("time_column")) columns.time = column_ref(f, "time_column");
  if (f.has(value_key)) {
    columns.value = column_ref(f, value_key);
  } else if (format == "text") {
    f.fail("column", "missing: name the surface-elevation column (or give paddle_column)");
  } else {
    columns.value = std::size_t{0};  // a 1-D HDF5 dataset is its own column 0
  }
  p.column = to_string(columns.value);
  columns.scale = f.number_or("scale", 1.0);
  if (columns.scale == 0.0) f.fail("scale", "must not be zero");
  columns.time_offset = f.number_or("time_offset", 0.0);
  if (format == "hdf5" && !f.has("dataset")) {
    f.fail("dataset", "missing: name the HDF5 dataset holding the signal (or the table)");
  }
  TimeSeries series;
  try {
    if (format == "hdf5") {
      series = read_hdf5_series(file.path(), {f.string("dataset"), f.string_or("time_dataset", "")},
                                columns, p.file);
    } else {
      for (const char* key : {"dataset", "time_dataset"}) {
        if (f.has(key)) f.fail(key, "is for HDF5 files only; " + excerpt(p.file, 256) + " is read as text");
      }
      series = read_text_series(file.path(), columns, nullptr, p.file);
    }
  } catch (const InputError& e) {
    f.fail("file", e.what());
  }
  if (series.t.size() < 4) {
    f.fail("file", series.origin + " has only " + std::to_string(series.t.size()) +
                       " usable samples; at least 4 are needed");
  }
  return series;
}

// eta mode's keys: the gauge's place, the direction, the band [f_min, f_max] and the taper.
void read_transfer(const JsonFields& f, ReplayParams& p, const TimeSeries& series) {
  const double duration = series.duration();
  const double dt = series.median_step();
  p.x_gauge = f.number("x_gauge");
  p.direction = direction_key(f);
  const double nyquist = 0.5 / dt;
  if (f.has("f_min")) {
    p.f_min = f.number("f_min");
    if (*p.f_min < 0.0) f.fail("f_min", "must not be negative");
  }
  if (f.has("f_max")) {
    p.f_max = f.number("f_max");
    if (!(*p.f_max > p.f_min.value_or(0.0))) f.fail("f_max", "must exceed f_min");
    if (*p.f_max > nyquist * (1.0 + 1e-9)) {
      f.fail("f_max", "is " + number_text(*p.f_max) + " Hz, above the Nyquist frequency " +
                          number_text(nyquist) + " Hz of the " + number_text(dt) + " s sampling");
    }
  }
  if (p.f_min && *p.f_min >= nyquist) {
    f.fail("f_min", "is at or above the Nyquist frequency " + number_text(nyquist) + " Hz");
  }
  if (f.has("taper")) {
    p.taper = f.number("taper");
    if (*p.taper < 0.0 || 2.0 * *p.taper > duration) {
      f.fail("taper", "must be between 0 and half the record (" + number_text(duration) + " s)");
    }
  }
}

WaveSourcePtr make_eta_replay(const JsonFields& f, const ReplayParams& p, const TimeSeries& series,
                              const char* value_key) {
  // A trough below the bed leaves no water column (and breaks the stretching d + eta > 0).
  const double mean =
      std::accumulate(series.v.begin(), series.v.end(), 0.0) / static_cast<double>(series.v.size());
  const double lowest = *std::min_element(series.v.begin(), series.v.end()) - mean;
  if (!(lowest > -p.depth)) {
    f.fail(value_key, "the record reaches eta = " + number_text(lowest) +
                          " m about its mean, at or below the bed (-" + number_text(p.depth) +
                          " m): check scale (units)");
  }
  std::unique_ptr<ReplayWave> wave;
  try {
    wave = std::make_unique<ReplayWave>(series, p);
  } catch (const std::invalid_argument& e) {
    f.fail(p.f_max ? "f_max" : "f_min", e.what());
  }
  // Each component costs two exponentials per level per step: bound the per-step work.
  constexpr std::size_t kMaxComponents = 4096;
  if (wave->component_count() > kMaxComponents) {
    f.fail("f_max", "the band keeps " + std::to_string(wave->component_count()) +
                        " components of the record, at most " + std::to_string(kMaxComponents) +
                        " are served: narrow [f_min, f_max] or replay a shorter record");
  }
  if (wave->component_count() == 0) {
    f.fail("f_max", "the band [" + number_text(wave->f_min()) + ", " +
                        number_text(wave->f_max()) + "] Hz holds no component of the record");
  }
  return wave;
}

}  // namespace

WaveSourcePtr make_replay(const JsonFields& f, double depth, double g, const FileAccess& files) {
  f.only({"kind", "file", "format", "time_column", "column", "paddle_column", "scale",
          "time_offset", "x_gauge", "f_min", "f_max", "direction", "depth", "taper", "time_dataset",
          "dataset"});
  check_scene_depth(f, depth);
  ReplayParams p;
  p.depth = depth;
  p.g = g;
  p.file = f.string("file");
  const bool paddle = f.has("paddle_column");
  if (paddle && f.has("column")) {
    f.fail("paddle_column",
           "give either column (surface elevation) or paddle_column (paddle displacement), "
           "not both");
  }
  p.input = paddle ? ReplayInput::paddle : ReplayInput::eta;
  const char* value_key = paddle ? "paddle_column" : "column";
  const TimeSeries series = read_record(f, p, value_key, files);
  if (paddle) {
    refuse_in_paddle_mode(f, {"x_gauge", "f_min", "f_max", "direction", "taper"});
    return std::make_unique<ReplayWave>(series, p);
  }
  read_transfer(f, p, series);
  return make_eta_replay(f, p, series, value_key);
}

}  // namespace wavebroker::waves
