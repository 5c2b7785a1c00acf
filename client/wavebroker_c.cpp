// The C API (wavebroker.h) over the C++ client: a wb_client owns a CouplingClient and keeps the
// last reply's arrays alive for the caller. No exception crosses the C boundary.

#include "client/wavebroker.h"

#include <exception>
#include <memory>
#include <new>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/coupling_client.hpp"

using wavebroker::client::ClientOptions;
using wavebroker::client::CouplingClient;
using wavebroker::client::CouplingError;
namespace protocol = wavebroker::protocol;

struct wb_client {
  std::unique_ptr<CouplingClient> cpp;
  std::size_t n_gauges = 0;      // gauges_x of the scene (the wire's gauge_x holds 2 more)
  std::size_t n_two_way = 0;
  std::vector<double> eta_gauge;  // the request's gauge_x order: WG_in, WG_out, gauges_x
  std::string error;
};

namespace {

thread_local std::string g_last_error;

// The n values at p; NULL is allowed only for n = 0.
std::vector<double> copy_of(const double* p, std::size_t n, const char* what) {
  if (n > 0 && !p) throw std::invalid_argument(std::string("wb_connect: scene.") + what + " is NULL");
  return n > 0 ? std::vector<double>(p, p + n) : std::vector<double>{};
}

// Keeps the text of a failure; never throws (it runs inside handlers on the C boundary).
void keep(std::string& where, const char* what) noexcept {
  try {
    where = what;
  } catch (...) {
    where.clear();
  }
}

protocol::Scene to_scene(const wb_scene& s) {
  protocol::Scene out;
  out.g = s.g;
  out.depth = s.depth;
  out.dp = s.dp;
  out.dt_coupling = s.dt_coupling;
  out.t_start = s.t_start;
  out.inlet = {s.inlet.x, copy_of(s.inlet.z, s.inlet.n_z, "inlet.z")};
  out.outlet = {s.outlet.x, copy_of(s.outlet.z, s.outlet.n_z, "outlet.z")};
  out.gauge_x = {s.wg_in_x, s.wg_out_x};
  const std::vector<double> gauges = copy_of(s.gauges_x, s.n_gauges, "gauges_x");
  out.gauge_x.insert(out.gauge_x.end(), gauges.begin(), gauges.end());
  out.absorption = s.absorption != 0;
  if (s.n_two_way > 0) {
    out.two_way_x = copy_of(s.two_way_x, s.n_two_way, "two_way_x");
    protocol::TwoWaySettings w;
    w.relax_width = s.two_way_relax_width;
    w.mask_begin = s.two_way_mask_begin;
    w.mask_end = s.two_way_mask_end;
    out.two_way = w;
  }
  return out;
}

void fill(const protocol::BoundaryValues& v, std::uint32_t flags, wb_values* out) {
  out->t = v.t;
  out->eta_in = v.eta_in;
  out->u_in = v.u_in.data();
  out->n_in = v.u_in.size();
  out->u_out = v.u_out.data();
  out->n_out = v.u_out.size();
  out->eta_target_wg_in = v.eta_target.size() > 0 ? v.eta_target[0] : 0.0;
  out->eta_target_wg_out = v.eta_target.size() > 1 ? v.eta_target[1] : 0.0;
  out->eta_target = v.eta_target.size() > 2 ? v.eta_target.data() + 2 : nullptr;
  out->flags = flags;
}

// Runs f, turning any exception into the C return convention and the client's error text: the
// broker's error code (>= 1) for an error frame, else -1.
template <class F>
int guarded(wb_client* c, F&& f) noexcept {
  if (!c) return -1;
  try {
    f();
    c->error.clear();
    return 0;
  } catch (const CouplingError& e) {
    keep(c->error, e.what());
    const int code = e.code() ? static_cast<int>(*e.code()) : -1;
    return code >= 1 ? code : -1;
  } catch (const std::exception& e) {
    keep(c->error, e.what());
  } catch (...) {
    keep(c->error, "unknown failure");
  }
  return -1;
}

}  // namespace

extern "C" {

void wb_scene_init(wb_scene* scene) {
  if (!scene) return;
  *scene = wb_scene{};
  scene->g = 9.81;
  scene->absorption = 1;
}

wb_client* wb_connect(const char* host, uint16_t port, double timeout_s, const char* client_name,
                      const wb_scene* scene, const char* source_json) {
  try {
    if (!scene) throw std::invalid_argument("wb_connect: scene is NULL");
    ClientOptions o;
    if (host) o.host = host;
    o.port = port;
    if (timeout_s != 0.0) o.timeout = timeout_s;  // 0: the default; the client checks the range
    if (client_name) o.client_name = client_name;
    auto c = std::make_unique<wb_client>();
    c->cpp = std::make_unique<CouplingClient>(o);
    c->n_gauges = scene->n_gauges;
    c->n_two_way = scene->n_two_way;
    nlohmann::json source = nullptr;
    if (source_json) {
      try {
        source = nlohmann::json::parse(source_json);
      } catch (const nlohmann::json::exception& e) {
        throw std::invalid_argument(std::string("wb_connect: source_json is not JSON: ") + e.what());
      }
    }
    c->cpp->connect(to_scene(*scene), source);
    g_last_error.clear();
    return c.release();
  } catch (const std::exception& e) {
    keep(g_last_error, e.what());
  } catch (...) {
    keep(g_last_error, "wb_connect: unknown failure");
  }
  return nullptr;
}

const char* wb_last_error(void) { return g_last_error.c_str(); }

int wb_initial(const wb_client* client, wb_values* out) {
  auto* c = const_cast<wb_client*>(client);
  return guarded(c, [&] {
    if (!out) throw std::invalid_argument("wb_initial: out is NULL");
    fill(c->cpp->welcome().initial, 0u, out);
  });
}

int wb_step(wb_client* client, double eta_wg_in, double eta_wg_out, const double* eta_gauges,
            const double* eta_two_way, wb_values* out) {
  return guarded(client, [&] {
    if (!out) throw std::invalid_argument("wb_step: out is NULL");
    if (client->n_gauges > 0 && !eta_gauges) throw std::invalid_argument("wb_step: eta_gauges is NULL");
    if (client->n_two_way > 0 && !eta_two_way) {
      throw std::invalid_argument("wb_step: eta_two_way is NULL");
    }
    auto& eta = client->eta_gauge;
    eta.assign({eta_wg_in, eta_wg_out});
    if (client->n_gauges > 0) eta.insert(eta.end(), eta_gauges, eta_gauges + client->n_gauges);
    const std::span<const double> two_way(eta_two_way, eta_two_way ? client->n_two_way : 0);
    const protocol::StepReply& r = client->cpp->step(eta, two_way);
    fill(r.values, r.flags, out);
  });
}

double wb_time(const wb_client* client) { return client ? client->cpp->time() : 0.0; }

uint64_t wb_session_id(const wb_client* client) {
  return client ? client->cpp->welcome().session_id : 0;
}

const char* wb_error(const wb_client* client) { return client ? client->error.c_str() : ""; }

int wb_set_reconnect(wb_client* client, double seconds) {
  return guarded(client, [&] { client->cpp->set_reconnect_for(seconds); });
}

int wb_bye(wb_client* client) {
  const int rc = guarded(client, [&] { client->cpp->bye(); });
  delete client;
  return rc;
}

void wb_free(wb_client* client) { delete client; }

}  // extern "C"
