"""The validation scripts' shared command line: RUN_DIR first, `--only NAME,...` to run some of
their configurations (an unknown name is refused, naming the known ones), `--report-only` to
run none."""
import sys


def selected(names, argv=None):
    """The names to run, in their order: [] with --report-only, those of --only, else all."""
    argv = sys.argv if argv is None else argv
    if len(argv) < 2 or argv[1].startswith("--"):
        sys.exit("usage: RUN_DIR [--only NAME,...] [--report-only] (see the script's header)")
    if "--report-only" in argv:
        return []
    if "--only" not in argv:
        return list(names)
    k = argv.index("--only")
    wanted = argv[k + 1].split(",") if k + 1 < len(argv) else []
    unknown = sorted(set(wanted) - set(names))
    if unknown or not wanted:
        sys.exit(f"--only: unknown or missing names {unknown}; known: {', '.join(names)}")
    return [n for n in names if n in wanted]
