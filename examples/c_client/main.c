/* A minimal coupled "solver" in C over the wavebroker C API (wavebroker.h): it sends a flume
 * scene like examples/flume_2d's (d = 0.4 m, dp = 0.02 m, inlet at x = 0, outlet at 4 m), steps
 * the broker --steps times with still water at its gauges, and checks that the replies hold
 * finite velocities for the right times. It measures nothing physical: a solver puts its own
 * eta at WG_in / WG_out in and its buffer particles' velocities out.
 * Usage: c_client [--port P] [--steps N] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wavebroker.h"

#define N_LEVELS 20

int main(int argc, char** argv) {
  unsigned port = 50007, steps = 100;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (strcmp(argv[i], "--port") == 0) port = (unsigned)strtoul(argv[i + 1], NULL, 10);
    else if (strcmp(argv[i], "--steps") == 0) steps = (unsigned)strtoul(argv[i + 1], NULL, 10);
  }
  const double depth = 0.4, dp = 0.02;
  double z[N_LEVELS];
  for (int k = 0; k < N_LEVELS; ++k) z[k] = -depth + (k + 0.5) * dp; /* buffer particle rows */
  const double gauges[1] = {2.0};

  wb_scene s;
  wb_scene_init(&s);
  s.depth = depth;
  s.dp = dp;
  s.dt_coupling = 0.01;
  s.inlet = (wb_line){-4 * dp, z, N_LEVELS};
  s.outlet = (wb_line){4.0 + 4 * dp, z, N_LEVELS};
  s.wg_in_x = 0.16;
  s.wg_out_x = 3.84;
  s.gauges_x = gauges;
  s.n_gauges = 1;

  wb_client* c = wb_connect("127.0.0.1", (uint16_t)port, 30.0, "c_client", &s, NULL);
  if (!c) {
    fprintf(stderr, "c_client: %s\n", wb_last_error());
    return 1;
  }
  wb_values v;
  if (wb_initial(c, &v) != 0 || v.n_in != N_LEVELS || v.n_out != N_LEVELS) {
    fprintf(stderr, "c_client: bad welcome: %s\n", wb_error(c));
    wb_free(c);
    return 1;
  }
  const double eta_g[1] = {0.0};
  for (unsigned k = 0; k < steps; ++k) {
    const int rc = wb_step(c, 0.0, 0.0, eta_g, NULL, &v);
    if (rc != 0) {
      fprintf(stderr, "c_client: step %u: %s (code %d)\n", k, wb_error(c), rc);
      wb_free(c);
      return 1;
    }
    const double t_expected = (k + 1) * s.dt_coupling;
    if (fabs(v.t - t_expected) > 1e-9 || !isfinite(v.u_in[0]) || !isfinite(v.eta_in)) {
      fprintf(stderr, "c_client: step %u: t = %.17g (expected %.17g), u_in[0] = %g\n", k, v.t,
              t_expected, v.u_in[0]);
      wb_free(c);
      return 1;
    }
  }
  printf("c_client: session %llu, %u steps to t = %.3f s, u_in at the top level %.4f m/s, "
         "eta_in %.4f m\n", (unsigned long long)wb_session_id(c), steps, wb_time(c),
         v.u_in[N_LEVELS - 1], v.eta_in);
  return wb_bye(c) == 0 ? 0 : 1;
}
