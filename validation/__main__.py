"""python3 -m validation SUBCOMMAND ...  (from the repository root)

  list                                  the pages, their runs and how long they take
  report RUN_DIR                        figures + verdict.txt for any sph_client run directory
  box RUN_DIR [RUN_DIR ...]             floating-box runs against Ren et al. (2015): table + PNG
  run PAGE [--only NAME,...]            a page's runs (kept in RUNS/PAGE/NAME, reused when finished)
  regenerate [PAGE ...] [--report-only] every page (or those named): runs, then docs/results/PAGE.md
             [PAGE --only NAME,...]     (one page, only those runs first; --only '' none)

Common options: --runs DIR (default build/validation; build/validation-quick with --quick),
--jobs N (runs at a time; default the scenario's), --quick (every scenario shortened: a smoke
check, not the claim), --out DIR (pages; default docs/results, RUNS/pages with --quick),
--force (rerun finished runs), --threads N (every run's SPH threads (sph_client --threads); 1 with --quick).
The executables: $WAVEBROKER_BUILD (default build/).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from validation import paths, report, runner, scenario
from validation.box_motion import ShortRun
from validation.pages import PAGES, common, module


def _options(p: argparse.ArgumentParser, pages) -> None:
    p.add_argument("pages", nargs=pages, metavar="PAGE", help=f"one of: {', '.join(PAGES)}")
    p.add_argument("--runs", type=Path, help="where the runs go (one folder per page)")
    p.add_argument("--jobs", type=int, help="runs at a time (default: the scenario's)")
    p.add_argument("--quick", action="store_true", help="shortened scenarios (a smoke check)")
    p.add_argument("--force", action="store_true", help="rerun runs that have finished")
    p.add_argument("--threads", type=int, help="SPH threads (sph_client --threads) of every run (default: each run's own; 1 with --quick)")


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python3 -m validation", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="the pages and their runs")
    p = sub.add_parser("report", help="figures and a verdict for a run directory")
    p.add_argument("run_dir", type=Path)
    p = sub.add_parser("box", help="floating-box runs against Ren et al. (2015)'s measured motion")
    p.add_argument("run_dirs", nargs="+", type=Path)
    p = sub.add_parser("run", help="a page's runs, without writing the page")
    _options(p, 1)
    p.add_argument("--only", help="comma-separated run names")
    p = sub.add_parser("regenerate", help="runs and writes every page (or those named)")
    _options(p, "*")
    p.add_argument("--report-only", action="store_true", help="write the pages from the runs already there")
    p.add_argument("--only", help="with one PAGE: run only these runs first (comma-separated; '' for none: "
                                  "a page's own sampling, e.g. the stability map's sources, still runs)")
    p.add_argument("--out", type=Path, help="where the pages go (default docs/results)")
    return ap


def _runs_root(a) -> Path:
    return a.runs or (paths.ROOT / "build" / ("validation-quick" if a.quick else "validation"))


def _load(page: str, a) -> scenario.Scenario:
    """The page's scenario, its runs' threads set by --threads (1 with --quick: a smoke check
    shares the machine)."""
    s = scenario.load(page, a.quick)
    threads = a.threads or (1 if a.quick else None)
    if threads:
        for r in s.runs:
            r.threads = threads
    return s


def cmd_box(run_dirs) -> int:
    """The paper's box in each run directory against the measurement; the figure goes into the
    first run directory as box_vs_ren2015.png."""
    from validation import box_motion, rundata
    from validation.pages import floating_box
    rows, results = [], []
    for d in run_dirs:
        c = box_motion.compare(d, d.name)
        results.append(c)
        rows.append(floating_box.row(d.name, rundata.load(d), c))
    print("\n".join(common.table(floating_box.HEAD, rows)))
    floating_box.figure(results, run_dirs[0] / "box_vs_ren2015.png")
    print(f"figure: {run_dirs[0] / 'box_vs_ren2015.png'}")
    return 0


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
    s = _load(page, a)
    runner.run_all(s, _runs_root(a) / page, a.jobs, _only(a), a.force)
    return 0


def _only(a) -> list[str] | None:
    """--only as a list of run names ([] for --only ''), None without it."""
    return None if a.only is None else [n for n in a.only.split(",") if n]


def cmd_regenerate(a) -> int:
    pages = a.pages or PAGES
    for page in pages:
        module(page)
    if a.only is not None and len(pages) != 1:
        raise scenario.ScenarioError("--only goes with one PAGE")
    root = _runs_root(a)
    out = a.out or (root / "pages" if a.quick else common.DEFAULT_OUT)
    out.mkdir(parents=True, exist_ok=True)
    for page in pages:
        s = _load(page, a)
        ctx = common.Context(s, root / page, out, a.report_only, a.quick)
        if not a.report_only:
            runner.run_all(s, ctx.runs, a.jobs, _only(a), a.force)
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
        if a.command == "box":
            return cmd_box(a.run_dirs)
        if a.command == "run":
            return cmd_run(a)
        return cmd_regenerate(a)
    except (scenario.ScenarioError, runner.RunError, FileNotFoundError, ShortRun) as e:
        print(f"validation: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
