"""python3 -m validation SUBCOMMAND ...  (from the repository root)

  list                                  the pages, their runs and how long they take
  report RUN_DIR                        figures + verdict.txt for any sph_client run directory
  run PAGE [--only NAME,...]            a page's runs (kept in RUNS/PAGE/NAME, reused when finished)
  regenerate [PAGE ...] [--report-only] every page (or those named): runs, then docs/results/PAGE.md

Common options: --runs DIR (default build/validation; build/validation-quick with --quick),
--jobs N (runs at a time; default the scenario's), --quick (every scenario shortened: a smoke
check, not the claim), --out DIR (pages; default docs/results, RUNS/pages with --quick),
--force (rerun finished runs). The executables: $WAVEBROKER_BUILD (default build/).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from validation import paths, report, runner, scenario
from validation.pages import PAGES, common, module


def _options(p: argparse.ArgumentParser, pages) -> None:
    p.add_argument("pages", nargs=pages, metavar="PAGE", help=f"one of: {', '.join(PAGES)}")
    p.add_argument("--runs", type=Path, help="where the runs go (one folder per page)")
    p.add_argument("--jobs", type=int, help="runs at a time (default: the scenario's)")
    p.add_argument("--quick", action="store_true", help="shortened scenarios (a smoke check)")
    p.add_argument("--force", action="store_true", help="rerun runs that have finished")


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python3 -m validation", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="the pages and their runs")
    p = sub.add_parser("report", help="figures and a verdict for a run directory")
    p.add_argument("run_dir", type=Path)
    p = sub.add_parser("run", help="a page's runs, without writing the page")
    _options(p, 1)
    p.add_argument("--only", help="comma-separated run names")
    p = sub.add_parser("regenerate", help="runs and writes every page (or those named)")
    _options(p, "*")
    p.add_argument("--report-only", action="store_true", help="write the pages from the runs already there")
    p.add_argument("--out", type=Path, help="where the pages go (default docs/results)")
    return ap


def _runs_root(a) -> Path:
    return a.runs or (paths.ROOT / "build" / ("validation-quick" if a.quick else "validation"))


def cmd_list() -> int:
    for page in PAGES:
        s = scenario.load(page)
        print(f"{page}: {s.title}\n    {s.extra.get('estimate', '')}")
        for r in s.runs:
            print(f"    - {r.name}" + (f": {r.note}" if r.note else ""))
    return 0


def cmd_run(a) -> int:
    page = a.pages[0]
    module(page)  # refuses an unknown page
    s = scenario.load(page, a.quick)
    only = a.only.split(",") if a.only else None
    runner.run_all(s, _runs_root(a) / page, a.jobs, only, a.force)
    return 0


def cmd_regenerate(a) -> int:
    pages = a.pages or PAGES
    for page in pages:
        module(page)
    root = _runs_root(a)
    out = a.out or (root / "pages" if a.quick else common.DEFAULT_OUT)
    out.mkdir(parents=True, exist_ok=True)
    for page in pages:
        s = scenario.load(page, a.quick)
        ctx = common.Context(s, root / page, out, a.report_only, a.quick)
        if not a.report_only:
            runner.run_all(s, ctx.runs, a.jobs, None, a.force)
        text = "\n".join(module(page).render(ctx)) + "\n"
        (out / f"{page}.md").write_text(text)
        print(f"wrote {out / (page + '.md')}", flush=True)
    return 0


def main(argv=None) -> int:
    a = parser().parse_args(argv)
    try:
        if a.command == "list":
            return cmd_list()
        if a.command == "report":
            return report.main(a.run_dir)
        if a.command == "run":
            return cmd_run(a)
        return cmd_regenerate(a)
    except (scenario.ScenarioError, runner.RunError, FileNotFoundError) as e:
        print(f"validation: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
