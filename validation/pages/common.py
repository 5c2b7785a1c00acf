"""What every page builder shares: the context it renders in, the page's header (the command
that regenerates it and the commit it was made at), markdown tables and number cells, and the
runs of its scenario as loaded data."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from validation import paths, rundata, windows
from validation.runner import Done
from validation.scenario import Scenario

DEFAULT_RUNS = paths.ROOT / "build" / "validation"
DEFAULT_OUT = paths.ROOT / "docs" / "results"


@dataclass
class Context:
    scenario: Scenario
    runs: Path          # this page's runs: RUNS/<page>/<run>
    out: Path           # where the page and its figures go
    report_only: bool = False
    quick: bool = False

    def run_dir(self, name: str) -> Path:
        return self.runs / name

    def done(self, name: str) -> Done | None:
        return Done.read(self.run_dir(name))

    def load(self, name: str) -> rundata.Run | None:
        """The run `name` when it finished with rc 0, else None."""
        d = self.done(name)
        return rundata.load(self.run_dir(name)) if d is not None and d.rc == 0 else None

    def state(self, name: str) -> str:
        """'not run', 'ok', or 'failed (rc N: the client's last error line)'."""
        d = self.done(name)
        if d is None:
            return "not run"
        if d.rc == 0:
            return "ok"
        log = self.run_dir(name) / "client.log"
        errors = [ln for ln in (log.read_text(errors="replace").splitlines() if log.exists() else [])
                  if "[critical]" in ln or "[error]" in ln]
        why = errors[-1].split("] ", 3)[-1][:200].replace("|", "/") if errors else ""
        return f"failed (rc {d.rc}{': ' + why if why else ''})"


def header(ctx: Context) -> list[str]:
    s = ctx.scenario
    cmd = f"python3 -m validation regenerate {s.page}" + (" --quick" if ctx.quick else "")
    lines = [f"# {s.title}", "",
             f"Regenerate: `{cmd}` (runs kept in `{_rel(ctx.runs)}`; {s.extra.get('estimate', 'time not estimated')}). "
             f"Made at commit {paths.commit()}. Scenario: `{_rel(s.path)}`."]
    made = run_commits(ctx)
    if made and made != [paths.commit()]:
        lines[-1] += f" Its runs were made at commit {', '.join(made)}."
    if s.extra.get("claim"):
        lines += ["", f"Backs: {s.extra['claim']}."]
    if ctx.quick:
        lines += ["", "**Quick run**: every scenario shortened (coarser dp, fewer periods) to check that "
                      "the runs and this page work end to end. These are not the claim's figures."]
    return lines + [""]


def run_commits(ctx: Context) -> list[str]:
    """The commits the scenario's finished runs were made at, sorted, each once."""
    done = [ctx.done(r.name) for r in ctx.scenario.runs]
    return sorted({d.commit for d in done if d is not None and d.commit})


def _rel(p: Path) -> str:
    try:
        return str(Path(p).resolve().relative_to(paths.ROOT))
    except ValueError:
        return str(p)


def cell(value, spec: str = ".3f") -> str:
    """A table cell: "–" for None or NaN, else value formatted with spec."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    return format(value, spec)


def table(head: list[str], rows: list[list[str]], numeric_from: int = 1, align: str | None = None) -> list[str]:
    """A markdown table; columns from `numeric_from` on are right-aligned, or as `align` says
    ("l" or "r" per column)."""
    align = align or "l" * numeric_from + "r" * (len(head) - numeric_from)
    align = ["---:" if a == "r" else "---" for a in align]
    return ["| " + " | ".join(head) + " |", "|" + "|".join(align) + "|"] + \
        ["| " + " | ".join(r) + " |" for r in rows]


def last_periods(run: rundata.Run, periods: int, gauges=None) -> windows.Window:
    """The figures of the last `periods` wave periods of a coupled run (t_wg >= t_last - n T)."""
    t_last = float(max(t for t in run.gauges["t_wg"] if t == t))
    return windows.window(run, t_last - periods * run.period, t_last + 1e-3, gauges)


def missing_line(ctx: Context) -> list[str]:
    """A line naming the scenario's runs that have not run (empty when all have)."""
    missing = [r.name for r in ctx.scenario.runs if ctx.done(r.name) is None]
    if not missing:
        return []
    return ["", f"Not run yet (so not in the tables): {', '.join(missing)} "
                f"(`python3 -m validation run {ctx.scenario.page}`)."]


def note_lines(ctx: Context) -> list[str]:
    """One line per run that carries a note: what the run is."""
    return [f"- `{r.name}`: {r.note}" for r in ctx.scenario.runs if r.note]
