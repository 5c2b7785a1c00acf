"""The targets a run is judged against, in one place, each with where it comes from.

`report` checks every run directory against these; the results pages quote them.
"""
from __future__ import annotations

from typing import NamedTuple


class Target(NamedTuple):
    name: str
    low: float | None   # None: no lower bound
    high: float | None  # None: no upper bound
    unit: str
    text: str           # how the page and the verdict word it
    source: str

    def holds(self, value: float) -> bool:
        """True when value lies within the bounds (a NaN never does)."""
        if value != value:
            return False
        return (self.low is None or value >= self.low) and (self.high is None or value <= self.high)


K_D = Target("K_D", 0.95, 1.05, "-", "0.95-1.05",
             "open-boundary issue (5): K_D within 0.95-1.05 along two wavelengths, at every "
             "gauge, once the wave has arrived")
RMS_ETA = Target("RMS eta error / H", None, 0.10, "-", "<= 0.10 H",
                 "issue 23 item 10; the stability map's line between 'degrades' and 'fails'")
K_R = Target("K_R", None, 0.05, "-", "<= 5 %",
             "open-boundary issue (5): reflection under 5 %, the published figure for these "
             "open boundaries (Verbrugghe et al. 2019)")
FLUID_COUNT = Target("fluid count change", -0.01, 0.01, "-", "within 1 % of the start",
                     "open-boundary issue (5): fluid particle count stable within 1 % over 30 periods")
LOST = Target("fluid lost from the domain", None, 0.0, "particles", "none",
              "open-boundary issue (5): no particles lost except through the outlet")
DRIFT_DP = Target("mean-level drift / dp", None, 0.5, "-", "under dp/2",
                  "open-boundary issue (5): mean water level drift under dp/2 over 30 periods")

# The floating box of the paper's section 5 (Verbrugghe et al. 2019, fig. 9 and text): the
# paper's own errors, the bar the coupled box is compared with (issue 27 sets tighter ones).
BOX_HEAVE_MAX = Target("heave error max", None, 0.02, "m", "below h_SPH = 0.02 m",
                       "Verbrugghe et al. 2019, section 5: heave error below h = 0.02 m")
BOX_PITCH_MAX = Target("pitch error max", None, 3.5, "deg", "below 3.5 deg",
                       "Verbrugghe et al. 2019, section 5: pitch error below 3.5 deg")

# FNPF model in its 20 m flume (issue 6's targets).
FNPF_HEIGHT = Target("height / target", 0.99, 1.01, "-", "within 1 %", "FNPF issue (6)")
FNPF_PHASE = Target("phase error", -1.0, 1.0, "% of T", "under 1 % of T", "FNPF issue (6)")
FNPF_U_CREST = Target("u under the crest / target", 0.98, 1.02, "-", "within 2 %", "FNPF issue (6)")
FNPF_REFLECTION = Target("reflection", None, 0.02, "-", "under 2 %", "FNPF issue (6)")
FNPF_DRIFT = Target("mean-level drift", -1.0, 1.0, "mm", "under 1 mm", "FNPF issue (6)")

# Stability map states (scripts' classification, kept): e = RMS(eta - reference) / H.
MAP_OK = 0.02
MAP_DEGRADES = 0.10

ALL = [K_D, RMS_ETA, K_R, FLUID_COUNT, LOST, DRIFT_DP, BOX_HEAVE_MAX, BOX_PITCH_MAX,
       FNPF_HEIGHT, FNPF_PHASE, FNPF_U_CREST, FNPF_REFLECTION, FNPF_DRIFT]
