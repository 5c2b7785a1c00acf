/* wavebroker.h: the C API of the wavebroker coupling client, for SPH solvers written in C, C++ or
 * Fortran (through ISO_C_BINDING). It wraps the C++ client (client/coupling_client.hpp) and speaks
 * the wire protocol of protocol/PROTOCOL.md; link wavebroker::client (CMake: find_package
 * (wavebroker)). Units are SI; z points up from the still-water level.
 *
 * Call order:
 *
 *   wb_scene s;  wb_scene_init(&s);            s.depth = 0.4; s.dp = 0.02; s.dt_coupling = 0.01;
 *                                             s.inlet = (wb_line){0.0, z_in, n_in}; ...
 *                                             s.wg_in_x = 0.16; s.wg_out_x = 3.84;
 *   wb_client* c = wb_connect("127.0.0.1", 50007, 30.0, "my_solver", &s, NULL);
 *   if (!c) { fprintf(stderr, "%s\n", wb_last_error()); return 1; }
 *   wb_values v;  wb_initial(c, &v);           // the values at s.t_start
 *   for (each coupling step) {
 *     // measure eta at WG_in and WG_out (and at s.gauges_x), then:
 *     if (wb_step(c, eta_wg_in, eta_wg_out, eta_gauges, eta_two_way, &v) != 0) { wb_error(c); ... }
 *     // v holds u_in, u_out, eta_in at v.t = t + dt_coupling: interpolate across the sub-steps
 *   }
 *   wb_bye(c);                                 // ends the session and frees c
 *
 * Every function but wb_connect returns 0 on success, else the broker's error code (>= 1;
 * PROTOCOL.md section 7 lists 1-17) when the broker sent an error frame, or -1 for any other
 * failure (a NULL argument among them); the
 * text is wb_error(c). The arrays a wb_values points to belong to the client and stay valid until
 * its next call. Not thread-safe: one client per thread.
 */
#ifndef WAVEBROKER_H
#define WAVEBROKER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A vertical line of buffer particles: its x [m] and its n_z levels z [m], strictly increasing. */
typedef struct wb_line {
  double x;
  const double* z;
  size_t n_z;
} wb_line;

/* The SPH side of a coupled run, sent once at connect (PROTOCOL.md 5.1.1). */
typedef struct wb_scene {
  double g;            /* gravity [m/s^2] (wb_scene_init: 9.81) */
  double depth;        /* still-water depth d at the SPH domain [m] */
  double dp;           /* particle spacing [m] */
  double dt_coupling;  /* coupling step [s] */
  double t_start;      /* time of step 0 [s] (wb_scene_init: 0) */
  wb_line inlet;       /* u_in and eta_in are imposed here */
  wb_line outlet;      /* u_out is imposed here */
  double wg_in_x;      /* WG_in [m]: the gauge inside the inlet that active absorption reads */
  double wg_out_x;     /* WG_out [m]: the gauge inside the outlet */
  const double* gauges_x;  /* further gauges G1, G2, ... [m] (checks and record only) */
  size_t n_gauges;
  int absorption;      /* active absorption, eqs. 15-16 (wb_scene_init: 1); 0: u as the source gives it */
  /* Two-way coupling (eqs. 17-18, the broker's FNPF source only): eta_SPH at n_two_way positions,
   * blended into the FNPF surface over relax_width B [m] at each end, except in [mask_begin,
   * mask_end] (none when equal). n_two_way = 0: one-way. */
  const double* two_way_x;
  size_t n_two_way;
  double two_way_relax_width;
  double two_way_mask_begin, two_way_mask_end;
} wb_scene;

/* Boundary values at time t, a reply of the broker (PROTOCOL.md 6.2). */
typedef struct wb_values {
  double t;                  /* [s] the time they hold for */
  double eta_in;             /* [m] surface elevation at the inlet */
  const double* u_in;        /* [m/s] one per inlet level */
  size_t n_in;
  const double* u_out;       /* [m/s] one per outlet level */
  size_t n_out;
  double eta_target_wg_in;   /* [m] the source's own eta at WG_in and WG_out (eta_AWAS) */
  double eta_target_wg_out;
  const double* eta_target;  /* [m] the source's eta at gauges_x, n_gauges of them */
  uint32_t flags;            /* PROTOCOL.md 6.3: 1 ramp, 2 cross-fade, 4 absorption, 8 clamped */
} wb_values;

typedef struct wb_client wb_client;

/* The defaults: g 9.81, absorption on, everything else 0 / NULL. */
void wb_scene_init(wb_scene* scene);

/* Connects to the broker at host:port, sends the hello and waits for the welcome (timeout_s for
 * the connection and for every reply; 0 for 30 s, else in (0, 86400]). source_json: a wave-source spec as JSON text
 * (docs/wave_sources.md), or NULL for the broker's default. NULL on failure: wb_last_error(). */
wb_client* wb_connect(const char* host, uint16_t port, double timeout_s, const char* client_name,
                      const wb_scene* scene, const char* source_json);

/* The text of the last wb_connect failure of the calling thread. */
const char* wb_last_error(void);

/* The values at scene.t_start, from the welcome: the first point of the time interpolation. */
int wb_initial(const wb_client* client, wb_values* out);

/* One coupling step from the current time: eta measured at WG_in, WG_out, at the n_gauges
 * gauges_x (NULL when none) and, two-way, at the n_two_way positions (NULL when none) [m], at the
 * step's start time. NaN marks a gauge that found no water. out: the values at t + dt_coupling. */
int wb_step(wb_client* client, double eta_wg_in, double eta_wg_out, const double* eta_gauges,
            const double* eta_two_way, wb_values* out);

/* The current time [s] (t_start + steps answered times dt_coupling) and the session id. */
double wb_time(const wb_client* client);
uint64_t wb_session_id(const wb_client* client);

/* From now on a step that finds the broker gone waits up to `seconds` for it to come back (restarted
 * with --resume), takes the session up again and goes on (PROTOCOL.md section 8, "Resuming");
 * 0 (the default) fails at once. Returns -1 for NULL or seconds outside [0, 86400]. */
int wb_set_reconnect(wb_client* client, double seconds);

/* The text of the client's last failure ("" when none). */
const char* wb_error(const wb_client* client);

/* Ends the session (bye, and the broker's bye) and frees the client. Returns as the others (-1
 * for NULL, which it otherwise ignores); the client is freed either way. */
int wb_bye(wb_client* client);

/* Frees the client without a bye (after a failure). NULL is ignored. */
void wb_free(wb_client* client);

#ifdef __cplusplus
}
#endif

#endif /* WAVEBROKER_H */
