// sph_client: the SPH side of a coupled run.
//   sph_client --case FILE.json --out DIR   runs a case file: the SPH solver, gauges, diagnostics,
//                                           VTK (case/case_run.hpp); stand-alone, or coupled to
//                                           the broker through open boundaries when the case has
//                                           a "coupling" section (case/coupled_boundaries.hpp)
//   sph_client [--host ... --steps ...]     without --case: the protocol stand-in (stand_in.hpp),
//                                           which measures nothing physical.

#include <csignal>
#include <filesystem>
#include <fstream>
#include <new>

#include <CLI/CLI.hpp>

#include "common/cli_checks.hpp"
#include "common/input_error.hpp"
#include "common/format.hpp"
#include "common/json_argument.hpp"
#include "common/log.hpp"
#include "sph_client/case/case_run.hpp"
#include "sph_client/sph/parallel.hpp"
#include "sph_client/stand_in.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

struct Args {
  std::string case_path, out_dir, source_text, log_level = "info";
  double t_end = 0.0, case_dp = 0.0;
  int threads = 0;
  double depth = 0.4, dp = 0.01, length = 2.4, dt = 0.01;  // the stand-in's scene
  wavebroker::client::StandInOptions stand_in;
};

// The options; returns the stand-in's group (its options are owned by it, not by app).
CLI::Option_group* add_options(CLI::App& app, Args& a) {
  using wavebroker::cli::positive;
  app.add_option("--case", a.case_path,
                 "SPH case file (JSON): runs it stand-alone, or coupled to the broker at --host "
                 "--port when the case has a \"coupling\" section")
      ->check(CLI::ExistingFile);
  app.add_option("--out", a.out_dir, "output folder of the case run (created; it gets the case as "
                                     "run, case.json, and the log, client.log, too)");
  app.add_option("--t-end", a.t_end, "override the case's time.t_end [s]")->check(positive());
  app.add_option("--case-dp", a.case_dp,
                 "override the case's dp [m] (h keeps its h/dp, or its value when given in m)")
      ->check(positive());
  app.add_option("--threads", a.threads,
                 "threads of the SPH loops (0: the CPUs this process may use; with another busy "
                 "process they fall back to one thread while that is faster)")
      ->check(CLI::Range(0, 256))->capture_default_str();
  auto& c = a.stand_in.client;
  app.add_option("--host", c.host, "broker address")->capture_default_str();
  app.add_option("--port", c.port, "broker port")->capture_default_str();
  app.add_option("--timeout", c.timeout, "seconds to wait for each broker reply")
      ->check(positive())->capture_default_str();
  c.reconnect_for = 300.0;
  app.add_option("--reconnect-for", c.reconnect_for,
                 "seconds to wait for a lost broker to come back (restarted with --resume) and "
                 "take the session up again; 0: stop at once")
      ->check(CLI::Range(0.0, 86400.0))->capture_default_str();
  c.on_reconnect = [](const std::string& what) { wavebroker::logger("client")->warn("{}", what); };
  app.add_option("--source", a.source_text,
                 "wave-source spec for the broker: JSON text or a file (FILE.json or @FILE.json; "
                 "default: the case's, else the broker's)");
  app.add_option("--log-level", a.log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  auto* g = app.add_option_group("stand-in", "without --case: the protocol stand-in's scene");
  g->add_option("--steps", a.stand_in.steps, "coupling steps to run")->capture_default_str();
  g->add_option("--dt", a.dt, "coupling step [s]")->check(positive())->capture_default_str();
  g->add_option("--depth", a.depth, "still water depth d [m]")->check(positive())->capture_default_str();
  g->add_option("--dp", a.dp, "particle spacing dp [m] (sets the buffer levels)")
      ->check(positive())->capture_default_str();
  g->add_option("--length", a.length, "SPH domain length between inlet and outlet [m]")
      ->check(positive())->capture_default_str();
  g->add_option("--progress-every", a.stand_in.progress_every, "log progress every N steps (0: never)")
      ->capture_default_str();
  return g;
}

int run_case_file(const Args& a) {
  using namespace wavebroker;
  if (a.out_dir.empty()) throw InputError("--case needs --out DIR");
  nlohmann::json j = sph::load_case_json(a.case_path);
  if (a.case_dp > 0.0 && j.is_object()) j["dp"] = a.case_dp;
  if (a.t_end > 0.0 && j.is_object() && j.contains("time") && j["time"].is_object()) {
    j["time"]["t_end"] = a.t_end;
  }
  if (!a.source_text.empty()) {
    if (!j.is_object() || !j.contains("coupling") || !j["coupling"].is_object()) {
      throw InputError("--source: " + a.case_path + " has no \"coupling\" section (a stand-alone case has no wave source)");
    }
    j["coupling"]["source"] = json_argument(a.source_text, "--source");
  }
  sph::CaseSpec spec;
  try {
    spec = sph::read_case(j, "case", std::filesystem::path(a.case_path).parent_path().string());
  } catch (const InputError& e) {
    throw InputError(a.case_path + ": " + e.what());
  }
  spec.coupling.client = a.stand_in.client;  // --host, --port, --timeout
  std::filesystem::create_directories(a.out_dir);
  log_also_to_file(a.out_dir + "/client.log");
  std::ofstream(a.out_dir + "/case.json") << j.dump(2) << '\n';  // what ran, overrides applied
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  sph::RunSummary s;
  try {
    s = sph::run_case(std::move(spec), a.out_dir, &g_stop);
  } catch (const InputError& e) {
    throw InputError(a.case_path + ": " + e.what());
  }
  if (s.stopped_early) return g_stop.load() ? 130 : 2;  // signal, or stop_on_lost
  return 0;
}

int run_stand_in(Args a) {
  using namespace wavebroker;
  if (a.dp >= a.depth) throw InputError("--dp must be smaller than --depth");
  if (!a.source_text.empty()) a.stand_in.source = json_argument(a.source_text, "--source");
  a.stand_in.scene = client::flume_scene(a.depth, a.dp, a.length, a.dt);
  const auto s = client::run_stand_in(a.stand_in);
  logger("client")->info("done: session {}, {} steps to t = {:.3f} s in {:.3f} s wall, mean round "
                         "trip {:.1f} µs, max |eta_in| = {:.4f} m, max |u_in| = {:.4f} m/s",
                         s.session_id, s.steps, s.t_end, s.wall_seconds, s.mean_rtt_us,
                         s.max_abs_eta_in, s.max_abs_u_in);
  return 0;
}

// Flags that only one mode reads are refused in the other, rather than ignored.
void check_mode_flags(const CLI::App& app, const CLI::Option_group& stand_in, const Args& a) {
  if (!a.case_path.empty()) {
    for (const CLI::Option* o : stand_in.get_options()) {
      if (o->count() == 0) continue;
      throw wavebroker::InputError(o->get_name() + " is for the protocol stand-in (without --case); "
                                   "a case run takes its scene from the case file");
    }
    return;
  }
  for (const char* name : {"--t-end", "--case-dp", "--out"}) {
    if (app.count(name) > 0) throw wavebroker::InputError(std::string(name) + " is for --case runs");
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wavebroker;
  CLI::App app{
      "sph_client: the SPH side of a wavebroker coupling.\n"
      "With --case FILE.json --out DIR it runs that SPH case: stand-alone, or coupled to the\n"
      "broker when the case has a \"coupling\" section.\n"
      "Without --case it runs a protocol stand-in: it connects to the broker, sends a flume scene,\n"
      "runs N coupling steps and says bye. The stand-in MEASURES NOTHING PHYSICAL: its gauge\n"
      "values echo the broker's targets."};
  Args a;
  const CLI::Option_group* stand_in = add_options(app, a);
  CLI11_PARSE(app, argc, argv);
  try {
    spdlog::set_level(parse_log_level(a.log_level));
    check_mode_flags(app, *stand_in, a);
    sph::set_thread_count(a.threads);
    return a.case_path.empty() ? run_stand_in(a) : run_case_file(a);
  } catch (const std::exception& e) {
    logger("client")->critical("{}", user_message(e, a.case_path.empty() ? "the stand-in" : "the case run"));
    return 1;
  }
}
