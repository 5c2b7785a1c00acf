// sph_client: the SPH side of a coupled run.
//   sph_client --case FILE.json --out DIR   runs a case file: the SPH solver, gauges, diagnostics,
//                                           VTK (case/case_run.hpp); stand-alone, or coupled to
//                                           the broker through open boundaries when the case has
//                                           a "coupling" section (case/coupled_boundaries.hpp)
//   sph_client [--host ... --steps ...]     without --case: the protocol stand-in (stand_in.hpp),
//                                           which measures nothing physical.

#include <filesystem>
#include <csignal>

#include <CLI/CLI.hpp>

#include "common/log.hpp"
#include "sph_client/case/case_run.hpp"
#include "sph_client/stand_in.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  using namespace wavebroker;
  CLI::App app{
      "sph_client: SPH side of a wavebroker coupling.\n"
      "With --case FILE.json --out DIR it runs that SPH case stand-alone (no broker).\n"
      "Without --case it runs a protocol stand-in: it connects to the broker, sends a flume scene,\n"
      "runs N coupling steps and says bye. The stand-in MEASURES NOTHING PHYSICAL: its gauge\n"
      "values echo the broker's targets (the coupled SPH run is a later version)."};
  std::string case_path, out_dir;
  double t_end_override = 0.0, dp_override = 0.0;
  app.add_option("--case", case_path,
                 "SPH case file (JSON): runs it stand-alone, or coupled to the broker at --host "
                 "--port when the case has a \"coupling\" section")
      ->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output folder of the stand-alone run (created)");
  app.add_option("--t-end", t_end_override, "override the case's time.t_end [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--case-dp", dp_override, "override the case's dp [m] (h keeps its h/dp, or its value when given in m)")
      ->check(CLI::PositiveNumber);
  client::StandInOptions opt;
  double depth = 0.4, dp = 0.01, length = 2.4, dt = 0.01;
  std::string source_text, log_level = "info";
  app.add_option("--host", opt.client.host, "broker address")->capture_default_str();
  app.add_option("--port", opt.client.port, "broker port")->capture_default_str();
  app.add_option("--timeout", opt.client.timeout, "seconds to wait for each broker reply")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--steps", opt.steps, "coupling steps to run")->capture_default_str();
  app.add_option("--dt", dt, "coupling step Δt_c [s]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--depth", depth, "still water depth d [m]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--dp", dp, "particle spacing dp [m] (sets the buffer levels)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--length", length, "SPH domain length between inlet and outlet [m]")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--source", source_text, "wave-source spec as JSON (default: the broker's)");
  app.add_option("--progress-every", opt.progress_every, "log progress every N steps (0: never)")
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    spdlog::set_level(parse_log_level(log_level));
    if (!case_path.empty()) {
      if (out_dir.empty()) throw InputError("--case needs --out DIR");
      nlohmann::json j = sph::load_case_json(case_path);
      if (dp_override > 0.0 && j.is_object()) j["dp"] = dp_override;
      if (t_end_override > 0.0 && j.is_object() && j.contains("time") && j["time"].is_object()) {
        j["time"]["t_end"] = t_end_override;
      }
      sph::CaseSpec spec;
      try {
        spec = sph::read_case(j, "case", std::filesystem::path(case_path).parent_path().string());
      } catch (const InputError& e) {
        throw InputError(case_path + ": " + e.what());
      }
      spec.coupling.client = opt.client;  // --host, --port, --timeout
      if (!source_text.empty()) {
        spec.coupling.source = nlohmann::json::parse(source_text, nullptr, false);
        if (!spec.coupling.source.is_object()) throw InputError("--source: not a JSON object");
      }
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      sph::RunSummary s;
      try {
        s = sph::run_case(std::move(spec), out_dir, &g_stop);
      } catch (const InputError& e) {
        throw InputError(case_path + ": " + e.what());
      }
      if (s.stopped_early) return g_stop.load() ? 130 : 2;  // signal, or stop_on_lost
      return 0;
    }
    if (!out_dir.empty()) throw InputError("--out is for --case runs");
    if (dp >= depth) throw InputError("--dp must be smaller than --depth");
    if (!source_text.empty()) {
      opt.source = nlohmann::json::parse(source_text, nullptr, false);
      if (opt.source.is_discarded() || !opt.source.is_object()) {
        throw InputError("--source: not a JSON object: " + source_text);
      }
    }
    opt.scene = client::flume_scene(depth, dp, length, dt);
    const auto s = client::run_stand_in(opt);
    logger("client")->info("done: session {}, {} steps to t = {:.3f} s in {:.3f} s wall, mean round "
                           "trip {:.1f} µs, max |eta_in| = {:.4f} m, max |u_in| = {:.4f} m/s",
                           s.session_id, s.steps, s.t_end, s.wall_seconds, s.mean_rtt_us,
                           s.max_abs_eta_in, s.max_abs_u_in);
    return 0;
  } catch (const std::exception& e) {
    logger("client")->critical("{}", e.what());
    return 1;
  }
}
