#include "wave_sources/validity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/json_fields.hpp"

namespace wavebroker::waves {
namespace {

std::string fmt(const char* format, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

}  // namespace

double highest_wave(double wavelength, double depth) {
  const double L = wavelength / depth;
  const double num = 0.141063 * L + 0.0095721 * L * L + 0.0077829 * L * L * L;
  const double den = 1.0 + 0.078834 * L + 0.0317567 * L * L + 0.0093407 * L * L * L;
  return depth * num / den;
}

void refuse_breaking(const JsonFields& f, double H, double wavelength, double depth) {
  const double kd = 2.0 * std::numbers::pi / wavelength * depth;
  if (H / depth > 0.78) {
    f.fail("H", fmt("H/d = %.3f exceeds the depth-limited breaking criterion H/d <= 0.78", H / depth));
  }
  const double miche = 0.142 * std::tanh(kd);
  if (H / wavelength > miche) {
    f.fail("H", fmt("H/L = %.4f exceeds the Miche breaking limit 0.142 tanh(kd) = %.4f",
                    H / wavelength, miche));
  }
  const double h_max = highest_wave(wavelength, depth);
  if (H > h_max) {
    f.fail("H", fmt("H = %.4f m exceeds the highest steady wave H_max = %.4f m (Fenton 1990)", H, h_max));
  }
}

std::vector<std::string> validity_warnings(const nlohmann::json& d) {
  std::vector<std::string> out;
  if (d.value("kind", "") == "replay" && d.contains("problems") && d["problems"].contains("detail")) {
    // What the reader dropped or bridged, with its counts and first places (DataProblems).
    std::string detail = d["problems"]["detail"].get<std::string>();
    std::replace(detail.begin(), detail.end(), '\n', ';');
    out.push_back("the replayed record is not clean, the source bridges it by interpolation: " + detail);
    return out;
  }
  if (!d.contains("kind") || !d.contains("H") || !d.contains("wavelength") || !d.contains("depth")) {
    return out;
  }
  const std::string kind = d["kind"];
  const double H = d["H"], L = d["wavelength"], depth = d["depth"];
  const double ratio = H / highest_wave(L, depth);
  const bool stokes = kind.rfind("stokes", 0) == 0;
  const double ursell = H * L * L / (depth * depth * depth);
  if ((stokes || kind == "airy") && ursell > 26.0) {
    out.push_back(fmt("Ursell number H L^2/d^3 = %.0f > 26: past the usual Stokes/cnoidal "
                      "boundary, where Stokes expansions degrade; use \"streamfunction\"", ursell));
  }
  if (kind == "airy" && ratio > 0.1) {
    out.push_back(fmt("H/H_max = %.2f: the wave is nonlinear; \"stokes5\" (or \"streamfunction\") "
                      "fits it better than linear theory", ratio));
  } else if ((kind == "stokes2" || kind == "stokes3") && ratio > 0.4) {
    out.push_back(fmt("H/H_max = %.2f: beyond what ", ratio) + kind +
                  " carries well; use \"stokes5\" or \"streamfunction\"");
  } else if (kind == "stokes5" && ratio > 0.8) {
    out.push_back(fmt("H/H_max = %.2f: close to the highest wave, where Stokes-5 loses accuracy; "
                      "use \"streamfunction\"", ratio));
  }
  return out;
}

}  // namespace wavebroker::waves
