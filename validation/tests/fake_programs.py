"""Stand-ins for the two executables, for testing the runner without a build: a broker that
writes its port file and waits for SIGTERM, and a client that writes a tiny run and logs its
command line. The client fails (exit 3) when the case's name contains "fail"."""
from pathlib import Path

BROKER = '''#!/usr/bin/python3
import signal, sys
args = sys.argv[1:]
open(args[args.index("--port-file") + 1], "w").write("12345")
signal.signal(signal.SIGTERM, lambda *a: sys.exit(0))
signal.pause()
'''

CLIENT = '''#!/usr/bin/python3
import json, os, sys
args = sys.argv[1:]
out = args[args.index("--out") + 1]
case = json.load(open(args[args.index("--case") + 1]))
with open(os.path.join(os.path.dirname(out), "calls.txt"), "a") as f:
    f.write(" ".join(args) + "\\n")
open(os.path.join(out, "diagnostics.csv"), "w").write("t,fluid,excluded\\n0,10,0\\n1,10,0\\n")
print("[sph] [info] done: t = 1.0000 s in 10 steps, 0.1 s wall")
sys.exit(3 if "fail" in case["name"] else 0)
'''


def install(build: Path) -> Path:
    for rel, text in (("server/wavebroker", BROKER), ("sph_client/sph_client", CLIENT)):
        p = build / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
        p.chmod(0o755)
    return build
