"""One page builder per claim page under docs/results/: validation.pages.<page>.render(ctx)
returns the page's markdown lines (header included) and writes its figures into ctx.out.
Each page's runs are described by validation/scenarios/<page>.json."""
from __future__ import annotations

import importlib

from validation.scenario import ScenarioError

PAGES = ["flume", "flume_sweep", "floating_box", "fnpf", "dambreak", "speed_vs_accuracy",
         "stability_map", "plan_check", "two_way", "sph_bulk_damping"]


def module(page: str):
    if page not in PAGES:
        raise ScenarioError(f"no page {page!r} (known: {', '.join(PAGES)})")
    return importlib.import_module(f"validation.pages.{page}")
