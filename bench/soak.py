#!/usr/bin/env python3
"""Soak: N paced sessions against one broker for a long time with random faults, and what the
broker and its records look like at the end (issue: "a fault costs a run nothing").

Faults, one every --fault-every seconds at random: a client SIGKILLed (its session ends, a new
client takes its place), a client stopped past the broker's idle timeout and let go again (the
broker closes it; the client's resume is refused, a new client takes its place), a raw connection
reset mid-frame (SO_LINGER 0), a garbage frame; and every --restart-every seconds the broker
itself SIGKILLed and restarted with --resume on the same port (its clients take their sessions up
again). Measured: the broker's RSS every 10 s per incarnation, every record opened, and along each
chain of records every session's steps counted (none lost, none twice).

    python3 bench/soak.py [--minutes 60] [--sessions 16] [--out docs/results/soak.md]
"""
import argparse
import json
import os
import random
import shutil
import signal
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path

import h5py

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build"


def git(*args):
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout.strip()


def rss_kib(pid):
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        pass
    return None


class Soak:
    def __init__(self, a):
        self.a = a
        self.work = Path(a.work).resolve()
        self.work.mkdir(parents=True, exist_ok=True)
        for f in self.work.glob("*"):
            if f.is_file():
                f.unlink()
        self.rng = random.Random(a.seed)
        self.port = 0
        self.records = []
        self.broker = None
        self.clients = {}  # slot -> Popen
        self.seed = 0
        self.rss = []  # (incarnation, t, kib)
        self.faults = {}
        self.finished = []  # client summaries
        self.t0 = time.monotonic()
        # The programs and the commit as they are now: a rebuild during the run changes neither.
        self.commit = git("rev-parse", "--short", "HEAD")
        self.dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
        for exe in ("server/wavebroker", "bench/soak_client"):
            shutil.copy2(BUILD / exe, self.work / Path(exe).name)

    def log(self, text):
        print(f"[{time.monotonic() - self.t0:7.1f} s] {text}", flush=True)

    def start_broker(self):
        record = self.work / f"r{len(self.records)}.h5"
        port_file = self.work / "port"
        port_file.unlink(missing_ok=True)
        args = [str(self.work / "wavebroker"), "--port", str(self.port), "--port-file", str(port_file),
                "--record", str(record), "--idle-timeout", str(self.a.idle_timeout), "--log-level", "warn",
                "--secret-file", str(self.work / "secret")]
        if self.records:
            args += ["--resume", str(self.records[-1])]
        self.broker = subprocess.Popen(args, stderr=open(self.work / f"broker{len(self.records)}.log", "w"))
        for _ in range(500):
            if port_file.exists() and port_file.read_text().strip():
                break
            time.sleep(0.01)
        self.port = int(port_file.read_text())
        self.records.append(record)
        self.log(f"broker {len(self.records) - 1} up on port {self.port}" +
                 (f", resuming {self.records[-2].name}" if len(self.records) > 1 else ""))

    def start_client(self, slot):
        self.seed += 1
        out = open(self.work / f"client{self.seed}.json", "w")
        self.clients[slot] = (subprocess.Popen(
            [str(self.work / "soak_client"), "--port", str(self.port), "--rate", str(self.a.rate),
             "--seed", str(self.seed), "--reconnect-for", "60"], stdout=out, stderr=subprocess.DEVNULL), self.seed)

    def reap(self):
        for slot, (p, seed) in list(self.clients.items()):
            if p.poll() is not None:
                self.collect(seed, p.returncode)
                self.start_client(slot)

    def collect(self, seed, rc):
        text = (self.work / f"client{seed}.json").read_text().strip()
        summary = json.loads(text) if text else {"steps": None, "resumes": None, "error": f"exit {rc}"}
        summary["seed"] = seed
        self.finished.append(summary)

    def fault(self):
        kind = self.rng.choice(["kill_client", "stall_client", "reset", "garbage"])
        self.faults[kind] = self.faults.get(kind, 0) + 1
        slot = self.rng.randrange(self.a.sessions)
        p, seed = self.clients[slot]
        if kind == "kill_client":
            p.kill()
        elif kind == "stall_client":
            p.send_signal(signal.SIGSTOP)
            time.sleep(self.a.idle_timeout + 3)
            p.send_signal(signal.SIGCONT)
        elif kind == "reset":
            s = socket.create_connection(("127.0.0.1", self.port))
            s.sendall(b"WVBK" + struct.pack("<HHII", 2, 1, 5000, 0) + b"{\"proto")
            s.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
            s.close()
        else:
            s = socket.create_connection(("127.0.0.1", self.port))
            s.sendall(os.urandom(200))
            s.close()
        self.log(f"fault {kind} (client {seed})")

    def run(self):
        self.start_broker()
        for slot in range(self.a.sessions):
            self.start_client(slot)
        end = self.t0 + 60 * self.a.minutes
        next_fault = time.monotonic() + self.a.fault_every
        next_restart = time.monotonic() + self.a.restart_every
        next_rss = time.monotonic()
        while time.monotonic() < end:
            now = time.monotonic()
            if now >= next_rss:
                self.rss.append((len(self.records) - 1, now - self.t0, rss_kib(self.broker.pid)))
                next_rss = now + 10
            if now >= next_restart:
                self.broker.kill()
                self.broker.wait()
                self.log("broker SIGKILLed")
                time.sleep(self.rng.uniform(0.5, 3.0))
                self.start_broker()
                next_restart = time.monotonic() + self.a.restart_every
            if now >= next_fault:
                self.fault()
                next_fault = time.monotonic() + self.rng.uniform(0.5, 1.5) * self.a.fault_every
            self.reap()
            time.sleep(0.2)
        for p, seed in self.clients.values():
            p.send_signal(signal.SIGTERM)
        for p, seed in self.clients.values():
            p.wait()
            self.collect(seed, p.returncode)
        self.broker.send_signal(signal.SIGTERM)
        self.broker.wait()

    def check_records(self):
        groups = {}  # (record, id) -> {"steps": [...], "from": (record, id) or None, "client": name}
        unreadable = []
        for r in self.records:
            try:
                with h5py.File(r, "r") as f:
                    for name, g in f.items():
                        if not name.startswith("session_"):
                            continue
                        frm = g.attrs.get("resumed_from")
                        frm = json.loads(frm) if frm else None
                        groups[(str(r), int(name[8:]))] = {
                            "steps": list(g["step"][:]) if "step" in g else [],
                            "from": (frm["record"], int(frm["session"])) if frm else None}
            except OSError as e:
                unreadable.append(f"{r.name}: {e}")
        successors = {v["from"] for v in groups.values() if v["from"]}
        chains, bad = 0, []
        for key, v in groups.items():
            if key in successors:
                continue  # not the chain's last record
            steps, k = [], key
            while k:
                steps = groups[k]["steps"] + steps if k in groups else steps
                k = groups[k]["from"] if k in groups else None
            # Steps of a chain: 0, 1, 2, ... with none missing and none twice.
            if steps != list(range(len(steps))):
                bad.append(f"{Path(key[0]).name} session {key[1]}: {len(steps)} steps, not 0..n-1 once each")
            chains += 1
        resumed = sum(1 for v in groups.values() if v["from"])
        return {"groups": len(groups), "chains": chains, "resumed_groups": resumed, "bad": bad,
                "unreadable": unreadable, "steps": sum(len(v["steps"]) for v in groups.values())}

    def report(self, checks, out):
        commit, dirty = self.commit, self.dirty
        lines = [f"# Soak: {self.a.sessions} sessions, {self.a.minutes} min, random faults",
                 "",
                 f"Made at commit `{commit}`{' (with uncommitted changes)' if dirty else ''} by "
                 f"`python3 bench/soak.py --minutes {self.a.minutes} --sessions {self.a.sessions} "
                 f"--fault-every {self.a.fault_every} --restart-every {self.a.restart_every}` "
                 f"on {os.cpu_count()} cores.",
                 "",
                 f"Each session steps a coupled flume scene (Stokes 5, absorption, 2 gauges, 15 levels a "
                 f"buffer) at {self.a.rate} steps/s. Faults, one every ~{self.a.fault_every} s: "
                 + ", ".join(f"{k} {n}" for k, n in sorted(self.faults.items()))
                 + f"; the broker SIGKILLed and restarted with `--resume` every {self.a.restart_every} s "
                 f"({len(self.records) - 1} times).",
                 "",
                 "## Broker memory (VmRSS) per incarnation", "",
                 "| Broker | samples | first [MiB] | last [MiB] | max [MiB] | last − first at 2nd sample [MiB] |",
                 "|---|---|---|---|---|---|"]
        for inc in sorted({i for i, _, _ in self.rss}):
            v = [k for i, _, k in self.rss if i == inc and k]
            if not v:
                continue
            second = v[1] if len(v) > 1 else v[0]
            lines.append(f"| {inc} | {len(v)} | {v[0] / 1024:.1f} | {v[-1] / 1024:.1f} | {max(v) / 1024:.1f} | "
                         f"{(v[-1] - second) / 1024:+.1f} |")
        ok = [c for c in self.finished if not c["error"]]
        resumes = sum(c["resumes"] or 0 for c in self.finished)
        lines += ["", "## Sessions and records", "",
                  f"- clients run: {len(self.finished)}; ended by the soak's SIGTERM with bye: {len(ok)}; "
                  f"ended by a fault: {len(self.finished) - len(ok)}",
                  f"- resumes after a broker restart (all clients): {resumes}",
                  f"- records: {len(self.records)}, unreadable: {len(checks['unreadable'])}"
                  + (f" ({'; '.join(checks['unreadable'])})" if checks['unreadable'] else ""),
                  f"- session groups: {checks['groups']} ({checks['resumed_groups']} taken up from an "
                  f"earlier record), chains: {checks['chains']}, steps recorded: {checks['steps']}",
                  f"- chains whose steps are not 0..n-1 exactly once: {len(checks['bad'])}"
                  + (f" ({'; '.join(checks['bad'][:10])})" if checks['bad'] else "")]
        errors = {}
        for c in self.finished:
            if c["error"]:
                key = c["error"][:90]
                errors[key] = errors.get(key, 0) + 1
        if errors:
            lines += ["", "How the clients that did not end with the soak ended (first 90 characters):", ""]
            lines += [f"- {n} × {k}" for k, n in sorted(errors.items(), key=lambda x: -x[1])]
        Path(out).write_text("\n".join(lines) + "\n")
        print("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--minutes", type=float, default=60)
    ap.add_argument("--sessions", type=int, default=16)
    ap.add_argument("--rate", type=float, default=20.0, help="steps per second of each session")
    ap.add_argument("--fault-every", type=float, default=20.0)
    ap.add_argument("--restart-every", type=float, default=600.0)
    ap.add_argument("--idle-timeout", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work", default="/tmp/wavebroker_soak")
    ap.add_argument("--out", default=str(ROOT / "docs/results/soak.md"))
    a = ap.parse_args()
    s = Soak(a)
    try:
        s.run()
    finally:
        for p, _ in s.clients.values():
            if p.poll() is None:
                p.kill()
        if s.broker and s.broker.poll() is None:
            s.broker.kill()
    checks = s.check_records()
    s.report(checks, a.out)
    return 0 if not checks["bad"] and not checks["unreadable"] else 1


if __name__ == "__main__":
    sys.exit(main())
