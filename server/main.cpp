// wavebroker: serves wave boundary values to SPH clients over TCP (PROTOCOL.md).
//   wavebroker [options]          serve until SIGINT/SIGTERM
//   wavebroker sample ...         print a wave source as CSV
//   wavebroker plan --spec S      propose a coupled run for a scene (server/scene_plan.hpp)
//   wavebroker ctl status|swap|shutdown ...   control a running broker
// Only wiring: command line -> library calls.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <utility>  // before Asio (Boost 1.74 needs std::exchange declared)

#include <CLI/CLI.hpp>
#include <boost/asio.hpp>

#include "common/cli_checks.hpp"
#include "common/format.hpp"
#include "common/input_error.hpp"
#include "common/log.hpp"
#include "server/broker.hpp"
#include "server/cli_input.hpp"
#include "server/control_client.hpp"
#include "server/control_secret.hpp"
#include "wave_sources/sample_table.hpp"
#include "server/scene_plan.hpp"
#include "wave_sources/source_factory.hpp"
#include "wave_sources/validity.hpp"

namespace {

using namespace wavebroker;

std::vector<double> numbers(const std::string& text, char sep, const char* flag) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(std::string(flag) + ": " + excerpt(item) + " is not a number (in " + excerpt(text) + ")");
    }
  }
  return out;
}

bool loopback(const std::string& bind) {
  boost::system::error_code ec;
  const auto a = boost::asio::ip::make_address(bind, ec);
  return !ec && a.is_loopback();
}

int serve(server::BrokerOptions opt, const std::string& source_text, const std::string& port_file,
          std::string secret_file) {
  if (!source_text.empty()) opt.default_source = server::json_argument(source_text, "--source");
  server::check_default_source(opt.default_source,
                               {{false, opt.data_dirs, opt.output_dir}, opt.max_catch_up, opt.max_model_nodes});
  for (const auto& dir : opt.data_dirs) {
    if (!std::filesystem::is_directory(dir)) throw InputError("--data-dir: " + excerpt(dir, 256) + " is not a directory");
  }
  if (!opt.output_dir.empty() && !std::filesystem::is_directory(opt.output_dir)) {
    throw InputError("--output-dir: " + excerpt(opt.output_dir, 256) + " is not a directory");
  }
  opt.control_secret = server::new_control_secret();
  boost::asio::io_context io;
  server::Broker broker(io, opt);
  // The secret is in force from the start, whatever the address: a broker reachable beyond
  // loopback is never open to an unauthenticated shutdown or swap.
  if (secret_file.empty()) secret_file = server::default_secret_path(broker.port());
  server::write_secret_file(secret_file, opt.control_secret);
  logger("broker")->info("control secret in {} (wavebroker ctl reads it from there)", secret_file);
  if (!loopback(opt.bind)) {
    logger("broker")->warn("--bind {}: reachable beyond this machine. Sessions need no secret and "
                           "nothing is encrypted: bind 127.0.0.1 and tunnel (ssh -L) where others "
                           "share the network", opt.bind);
  }
  if (!port_file.empty()) {
    std::ofstream out(port_file + ".tmp");
    out << broker.port() << "\n";
    out.close();
    if (!out || std::rename((port_file + ".tmp").c_str(), port_file.c_str()) != 0) {
      throw InputError("--port-file: cannot write " + port_file);
    }
  }
  broker.start();
  io.run();
  server::remove_secret_file(secret_file, opt.control_secret);
  logger("broker")->info("stopped");
  return 0;
}

constexpr double kMaxSampleRows = 1e7;  // rows of `sample` (--t); --x takes at most 100000

struct SampleArgs {
  std::string spec, t = "0:10:0.1", z, x = "0";
  double depth = 0.0, g = 9.81;
};

int sample(const SampleArgs& a) {
  const nlohmann::json spec = server::json_argument(a.spec, "--spec");
  double depth = a.depth;
  if (depth <= 0.0) {
    if (!spec.contains("depth") || !spec["depth"].is_number()) {
      throw InputError("--depth: give the water depth, here or as \"depth\" in the spec");
    }
    depth = spec["depth"].get<double>();
  }
  auto source = waves::make_source(spec, depth, a.g, "--spec");
  const auto t = numbers(a.t, ':', "--t");
  if (t.size() != 3 || !std::isfinite(t[0] + t[1] + t[2]) || !(t[2] > 0.0) || t[1] < t[0]) {
    throw InputError("--t: expected T0:T1:DT, finite, with T1 >= T0 and DT > 0, got " + excerpt(a.t));
  }
  if ((t[1] - t[0]) / t[2] > kMaxSampleRows) {
    throw InputError("--t: " + excerpt(a.t) + " gives more than " +
                     std::to_string(static_cast<long>(kMaxSampleRows)) + " rows (a larger DT or a shorter span)");
  }
  waves::SampleGrid grid{numbers(a.x, ',', "--x"), t[0], t[1], t[2],
                         a.z.empty() ? std::vector<double>{} : numbers(a.z, ',', "--z")};
  if (grid.x.empty() || grid.x.size() > 100000) throw InputError("--x: give 1 to 100000 positions");
  for (const auto& w : waves::validity_warnings(source->describe())) std::cerr << "warning: " << w << "\n";
  waves::write_sample_csv(*source, grid, std::cout);
  const nlohmann::json d = source->describe();
  if (d.value("kind", "") == "fnpf") {  // what the model did to get there
    std::cerr << "fnpf: " << d.value("steps", 0) << " steps, " << d.value("laplace_solves", 0)
              << " Laplace solves, GMRES iterations " << d.value("iterations_per_solve", 0.0)
              << " a solve on average, at most " << d.value("max_iterations", 0) << "\n";
  }
  return 0;
}

struct CtlArgs {
  std::string host = "127.0.0.1", spec, secret_file;
  std::uint16_t port = 50007;
  long long session = -1;
  double fade_time = -1.0, timeout = 10.0;
};

int control(const std::string& command, const CtlArgs& a) {
  nlohmann::json body = {{"command", command}};
  if (a.session >= 0) body["session"] = static_cast<std::uint64_t>(a.session);
  body["auth"] = server::read_secret_file(a.secret_file.empty() ? server::default_secret_path(a.port) : a.secret_file);
  if (command == "swap_source") {
    if (a.session < 0) throw InputError("ctl swap: --session N is required (see ctl status)");
    body["source"] = server::json_argument(a.spec, "--spec");
    if (a.fade_time >= 0.0) body["fade_time"] = a.fade_time;
  }
  const nlohmann::json reply = server::send_control(a.host, a.port, body, a.timeout);
  std::cout << reply.dump(2) << "\n";
  return reply.value("ok", false) ? 0 : 2;
}

struct ServeArgs {
  server::BrokerOptions opt;
  std::string source_text, log_level = "info", port_file, secret_file;
};

void add_serve_options(CLI::App& app, ServeArgs& a) {
  server::BrokerOptions& opt = a.opt;
  app.add_option("--port", opt.port, "TCP port to listen on (0: any free port)")->capture_default_str();
  app.add_option("--bind", opt.bind, "address to bind; 127.0.0.1 keeps it local")->capture_default_str();
  app.add_option("--record", opt.record_path, "HDF5 file for everything exchanged (truncated at start)");
  app.add_option("--flush-interval", opt.flush_interval, "seconds between record flushes to disk")
      ->check(wavebroker::cli::positive())->capture_default_str();
  app.add_option("--source", a.source_text,
                 "default wave-source spec, JSON text or a file (FILE.json or @FILE.json), used when a "
                 "client's hello names none; checked at start (default: {\"kind\":\"stokes5\",\"H\":0.1,"
                 "\"T\":1.2,\"ramp_periods\":2})");
  app.add_option("--fade-time", opt.default_fade_time,
                 "cross-fade seconds of a swap_source that gives none, when neither source has a "
                 "period (default: one period of the new source)")
      ->check(wavebroker::cli::in_range(0.0, 3600.0))->capture_default_str();
  app.add_option("--hello-timeout", opt.limits.hello_timeout,
                 "seconds a new connection has to say hello, counted from connecting")
      ->check(wavebroker::cli::positive())->capture_default_str();
  app.add_option("--idle-timeout", opt.limits.idle_timeout, "seconds a session may stay silent between frames")
      ->check(wavebroker::cli::positive())->capture_default_str();
  app.add_option("--max-payload", opt.limits.max_payload, "largest frame payload accepted, bytes")
      ->check(CLI::Range(1024u, 64u << 20))->capture_default_str();
  app.add_option("--max-sessions", opt.max_sessions, "sessions served at once; more get error busy")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--check-window", opt.check_window,
                 "seconds per live accuracy check (0: one period of the source)")
      ->check(wavebroker::cli::non_negative())->capture_default_str();
  app.add_option("--check-h-over-dp", opt.check_h_over_dp,
                 "the record keeps the checks' errors against h = this x the client's dp")
      ->check(wavebroker::cli::positive())->capture_default_str();
  app.add_option("--port-file", a.port_file, "write the port actually bound to this file (for --port 0)");
  app.add_option("--data-dir", opt.data_dirs,
                 "directory whose files clients may replay (repeatable; names are relative to it; "
                 "none: clients' replay sources are refused)")->type_size(1)->expected(1);
  app.add_option("--output-dir", opt.output_dir,
                 "directory where clients may have records written (an fnpf source's record); "
                 "never replacing a file; none: refused");
  app.add_option("--max-catch-up", opt.max_catch_up,
                 "seconds of simulated time one request may step a model (an fnpf source at a late "
                 "t_start or swapped in late); it runs off the I/O thread")
      ->check(wavebroker::cli::in_range(0.0, 86400.0))->capture_default_str();
  app.add_option("--max-model-nodes", opt.max_model_nodes,
                 "nodes (columns x levels) of a client's fnpf grid: each of its steps holds every "
                 "session's step (12 ms a step at 18000 nodes, 116 ms at 100000)")
      ->check(CLI::Range(std::size_t{100}, std::size_t{500000}))->capture_default_str();
  app.add_option("--max-control", opt.max_control, "control connections held at once (their own slots)")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--max-pending", opt.max_pending,
                 "new connections that have not yet sent hello or control; more get error busy")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--record-max-bytes", opt.record_max_bytes,
                 "bytes of step rows the whole record may take; past it sessions go on unrecorded")
      ->check(CLI::Range(std::uint64_t{1} << 20, std::uint64_t{1} << 50))->capture_default_str();
  app.add_option("--session-record-max-bytes", opt.session_record_max_bytes,
                 "bytes of step rows one session may take in the record")
      ->check(CLI::Range(std::uint64_t{1} << 20, std::uint64_t{1} << 50))->capture_default_str();
  app.add_option("--resume", opt.resume_path,
                 "the record of a broker that was killed: its clients may take their sessions up "
                 "again (hello.resume), continuing where the record ends; needs another --record");
  app.add_option("--secret-file", a.secret_file,
                 "where to write the control secret (default: $XDG_RUNTIME_DIR/wavebroker/port-PORT.secret, "
                 "else ~/.wavebroker/port-PORT.secret)");
  app.add_option("--log-level", a.log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
}

CLI::App* add_sample_command(CLI::App& app, SampleArgs& sa) {
  auto* cmd = app.add_subcommand(
      "sample", "print a wave source as CSV (t,eta,u@z...,w@z...) at one x; empty cells above the surface");
  cmd->add_option("--spec", sa.spec, "wave-source spec: JSON text or a file (FILE.json or @FILE.json)")->required();
  cmd->add_option("--x", sa.x, "position(s) along the flume [m], X or X1,X2,... (several: a column x follows t)")->capture_default_str();
  cmd->add_option("--t", sa.t, "times T0:T1:DT [s]")->capture_default_str();
  cmd->add_option("--z", sa.z, "levels z1,z2,... [m] up from still water (negatives: --z=-0.2,-0.1 or --z -0.2,-0.1)");
  cmd->add_option("--depth", sa.depth, "water depth [m] (or \"depth\" in the spec)");
  cmd->add_option("--g", sa.g, "gravity [m/s^2]")->capture_default_str();
  return cmd;
}

struct CtlCommands {
  CLI::App *status = nullptr, *swap = nullptr, *shutdown = nullptr;
};

CtlCommands add_ctl_commands(CLI::App& app, CtlArgs& ca) {
  auto* ctl = app.add_subcommand("ctl", "control a running broker");
  ctl->require_subcommand(1);
  auto common = [&ca](CLI::App* c) {
    c->add_option("--host", ca.host, "broker address")->capture_default_str();
    c->add_option("--port", ca.port, "broker port")->capture_default_str();
    c->add_option("--secret-file", ca.secret_file,
                  "the broker's control secret (default: the file a broker on --port writes)");
    c->add_option("--timeout", ca.timeout, "seconds to wait for the answer")
        ->check(wavebroker::cli::in_range(0.001, 3600.0))
        ->capture_default_str();
  };
  CtlCommands c;
  c.status = ctl->add_subcommand("status", "list the open sessions, or one with --session");
  common(c.status);
  c.status->add_option("--session", ca.session, "session id");
  c.swap = ctl->add_subcommand("swap", "swap a session's wave source, cross-faded");
  common(c.swap);
  c.swap->add_option("--session", ca.session, "session id (see ctl status)")->required();
  c.swap->add_option("--spec", ca.spec, "new wave-source spec: JSON text or a file (FILE.json or @FILE.json)")->required();
  c.swap->add_option("--fade-time", ca.fade_time, "cross-fade seconds in [0, 3600] (default: one period)")
      ->check(wavebroker::cli::in_range(0.0, 3600.0));
  c.shutdown = ctl->add_subcommand("shutdown", "stop the broker (every session gets bye)");
  common(c.shutdown);
  return c;
}

int plan(const std::string& spec) {
  const nlohmann::json plan = server::plan_scene(server::json_argument(spec, "--spec"));
  std::cout << plan.dump(2) << "\n";
  std::cerr << server::plan_summary(plan);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "wavebroker: coupling broker between wave sources and an SPH solver.\n"
      "Without a subcommand it serves each client session (hello, steps, bye) with boundary values\n"
      "from its wave source, records every exchanged value to HDF5, and stops cleanly on\n"
      "SIGINT/SIGTERM."};
  app.require_subcommand(0, 1);
  ServeArgs serve_args;
  add_serve_options(app, serve_args);
  SampleArgs sa;
  CLI::App* sample_cmd = add_sample_command(app, sa);
  std::string plan_spec;
  auto* plan_cmd = app.add_subcommand(
      "plan", "propose an SPH domain, dp, buffers, gauges, wave theory, FNPF grid and coupling step for a "
              "scene, with the estimated particles and run time (JSON on stdout, a summary on stderr)");
  plan_cmd->add_option("--spec", plan_spec, "scene: JSON text or a file (FILE.json or @FILE.json; docs/planning.md)")->required();
  CtlArgs ca;
  const CtlCommands ctl = add_ctl_commands(app, ca);

  CLI11_PARSE(app, argc, argv);
  try {
    spdlog::set_level(parse_log_level(serve_args.log_level));
    if (*sample_cmd) return sample(sa);
    if (*plan_cmd) return plan(plan_spec);
    if (*ctl.status) return control("status", ca);
    if (*ctl.swap) return control("swap_source", ca);
    if (*ctl.shutdown) return control("shutdown", ca);
    return serve(serve_args.opt, serve_args.source_text, serve_args.port_file, serve_args.secret_file);
  } catch (const std::exception& e) {
    logger("broker")->critical("{}", user_message(e, "starting up"));
    return 1;
  }
}
