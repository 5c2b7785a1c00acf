#!/usr/bin/env python3
"""Minimal wavebroker client: Python 3 standard library only.

It plays the part of an SPH solver. It connects to a running broker, sends a hello with a
simple flume scene, runs N coupling steps, asks for the session status once in the middle of
the run, and then ends the session with bye. The wire format is specified in
protocol/PROTOCOL.md, and the section numbers in the comments below refer to that file.

Usage:
    python3 examples/python_client.py [--host 127.0.0.1] [--port 50007]
                                      [--steps 100] [--dt 0.02] [--timeout 10]
    python3 examples/python_client.py --self-test     (PROTOCOL.md §9, no broker needed)

Exit status: 0 on success, 1 if the connection failed or timed out, 2 for bad command-line
arguments, 3 if the broker sent an error frame or ended the session early, 4 if the broker
sent a malformed frame or a reply that fails validation.
"""

import argparse
import json
import math
import socket
import struct
import sys
import time
import zlib

# ---- wire constants (PROTOCOL.md §3, §4) ---------------------------------------------------

MAGIC = b"WVBK"
PROTOCOL_VERSION = 2
HEADER = struct.Struct("<4sHHII")  # magic, version, type, payload length, CRC-32
MAX_PAYLOAD = 1 << 20

HELLO, WELCOME, STEP_REQUEST, STEP_REPLY = 1, 2, 3, 4
CONTROL, CONTROL_REPLY, ERROR, BYE = 5, 6, 7, 8
TYPE_NAMES = {1: "hello", 2: "welcome", 3: "step_request", 4: "step_reply",
              5: "control", 6: "control_reply", 7: "error", 8: "bye"}

STEP_REQUEST_HEAD = struct.Struct("<QddII")   # step, t, dt, n_gauge, n_two_way (32 bytes)
STEP_REPLY_HEAD = struct.Struct("<QdIIIId")   # step, t, flags, n_in, n_out, n_gauge, eta_in (40)

FLAG_CLAMPED = 1 << 3
TIME_RTOL = 1e-9

# PROTOCOL.md §7, used to name error codes the broker sends.
ERROR_NAMES = {
    1: "bad_magic", 2: "unsupported_version", 3: "oversize", 4: "truncated",
    5: "unknown_type", 6: "bad_checksum", 7: "bad_payload", 8: "wrong_length",
    9: "bad_state", 10: "step_out_of_order", 11: "non_finite", 12: "bad_scene",
    13: "bad_source", 14: "timeout", 15: "shutting_down", 16: "internal", 17: "busy",
}

EXIT_CONNECTION, EXIT_BROKER, EXIT_MALFORMED = 1, 3, 4


class ClientError(Exception):
    """A failure that ends the run; `exit_code` is the process exit status."""

    def __init__(self, message, exit_code):
        super().__init__(message)
        self.exit_code = exit_code


class ConnectionProblem(ClientError):
    def __init__(self, message):
        super().__init__(message, EXIT_CONNECTION)


class BrokerError(ClientError):
    def __init__(self, message):
        super().__init__(message, EXIT_BROKER)


class Malformed(ClientError):
    def __init__(self, message):
        super().__init__(message, EXIT_MALFORMED)


# ---- framing (PROTOCOL.md §3) --------------------------------------------------------------

def send_frame(sock, msg_type, payload):
    """Send header and payload together, in a single write."""
    header = HEADER.pack(MAGIC, PROTOCOL_VERSION, msg_type, len(payload), zlib.crc32(payload))
    try:
        sock.sendall(header + payload)
    except socket.timeout:
        raise ConnectionProblem("timed out sending %s" % TYPE_NAMES[msg_type])
    except OSError as e:
        raise ConnectionProblem("sending %s failed: %s" % (TYPE_NAMES[msg_type], e))


def recv_exact(sock, n, what):
    """Read exactly n bytes or raise."""
    chunks, got = [], 0
    while got < n:
        try:
            chunk = sock.recv(min(n - got, 65536))
        except socket.timeout:
            raise ConnectionProblem("timed out waiting for %s" % what)
        except OSError as e:
            raise ConnectionProblem("receiving %s failed: %s" % (what, e))
        if not chunk:
            raise ConnectionProblem("broker closed the connection while %s was expected "
                                    "(%d of %d bytes received)" % (what, got, n))
        chunks.append(chunk)
        got += len(chunk)
    return b"".join(chunks)


def recv_frame(sock, what):
    """Read one frame and check its header and CRC-32. Returns (type, payload)."""
    raw = recv_exact(sock, HEADER.size, what)
    magic, version, msg_type, length, crc = HEADER.unpack(raw)
    if magic != MAGIC:
        raise Malformed("bad magic %r in frame header (expected b'WVBK')" % magic)
    if version != PROTOCOL_VERSION:
        raise Malformed("frame header has protocol version %d, this client speaks %d"
                        % (version, PROTOCOL_VERSION))
    if msg_type not in TYPE_NAMES:
        raise Malformed("unknown message type %d in frame header" % msg_type)
    if length > MAX_PAYLOAD:
        raise Malformed("%s payload of %d bytes exceeds the %d-byte limit"
                        % (TYPE_NAMES[msg_type], length, MAX_PAYLOAD))
    payload = recv_exact(sock, length, what)
    if zlib.crc32(payload) != crc:
        raise Malformed("%s payload CRC-32 0x%08x does not match header 0x%08x"
                        % (TYPE_NAMES[msg_type], zlib.crc32(payload), crc))
    return msg_type, payload


def parse_json(payload, what):
    try:
        obj = json.loads(payload.decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as e:
        raise Malformed("%s payload is not valid JSON: %s" % (what, e))
    if not isinstance(obj, dict):
        raise Malformed("%s payload is not a JSON object" % what)
    return obj


def send_json(sock, msg_type, obj):
    payload = json.dumps(obj, allow_nan=False, separators=(",", ":")).encode("utf-8")
    send_frame(sock, msg_type, payload)


def describe_error(payload):
    """Text for an error frame from the broker (PROTOCOL.md §5.5)."""
    try:
        body = parse_json(payload, "error")
    except Malformed as e:
        return "broker sent an unreadable error frame (%s)" % e
    code = body.get("code")
    name = body.get("name") or ERROR_NAMES.get(code, "unknown")
    return "broker error %s (%s): %s" % (code, name, body.get("message", ""))


def expect(sock, wanted, what):
    """Read one frame of type `wanted`. Raises if the broker sends error, bye, or another type."""
    msg_type, payload = recv_frame(sock, what)
    if msg_type == wanted:
        return payload
    if msg_type == ERROR:
        raise BrokerError(describe_error(payload))
    if msg_type == BYE:
        reason = parse_json(payload, "bye").get("reason", "") if payload else ""
        raise BrokerError("broker ended the session while %s was expected (bye, reason %r)"
                          % (what, reason))
    raise Malformed("expected %s, got a %s frame" % (what, TYPE_NAMES[msg_type]))


# ---- validation helpers --------------------------------------------------------------------

def times_equal(a, b):
    return abs(a - b) <= TIME_RTOL * max(1.0, abs(b))


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check_numbers(values, n, what):
    if not isinstance(values, list) or len(values) != n:
        got = len(values) if isinstance(values, list) else type(values).__name__
        raise Malformed("%s: expected %d values, got %s" % (what, n, got))
    for i, v in enumerate(values):
        if not is_number(v) or not math.isfinite(v):
            raise Malformed("%s[%d] is not a finite number: %r" % (what, i, v))


def check_values(values, scene, t_expected, what):
    """Check a set of boundary values against the scene (PROTOCOL.md §5.2, §6.2)."""
    for key in ("t", "eta_in"):
        v = values.get(key)
        if not is_number(v) or not math.isfinite(v):
            raise Malformed("%s.%s is not a finite number: %r" % (what, key, v))
    if not times_equal(values["t"], t_expected):
        raise Malformed("%s.t = %.17g, expected %.17g" % (what, values["t"], t_expected))
    check_numbers(values.get("u_in"), len(scene["inlet"]["z"]), what + ".u_in")
    check_numbers(values.get("u_out"), len(scene["outlet"]["z"]), what + ".u_out")
    check_numbers(values.get("eta_target"), len(scene["gauge_x"]), what + ".eta_target")


# ---- messages ------------------------------------------------------------------------------

def flume_scene(dt):
    """A 2 m flume, 0.4 m deep, with buffer levels every 0.02 m from -0.39 to 0.1 m, and the two
    gauges WG_in, WG_out that active absorption needs (PROTOCOL.md §5.1.1, [S6])."""
    levels = []
    k = 0
    while -0.39 + 0.02 * k <= 0.1 + 1e-12:
        levels.append(round(-0.39 + 0.02 * k, 10))
        k += 1
    return {
        "g": 9.81,
        "depth": 0.4,
        "dp": 0.02,
        "dt_coupling": dt,
        "t_start": 0.0,
        "inlet": {"x": 0.0, "z": levels},
        "outlet": {"x": 2.0, "z": list(levels)},
        "gauge_x": [0.16, 1.84],
        "two_way_x": [],
        "absorption": True,
    }


def handshake(sock, scene):
    """hello -> welcome (PROTOCOL.md §5.1, §5.2, §8). Returns the welcome object."""
    send_json(sock, HELLO, {"protocol_version": PROTOCOL_VERSION,
                            "client_name": "python_client.py",
                            "scene": scene})
    welcome = parse_json(expect(sock, WELCOME, "welcome"), "welcome")
    if welcome.get("protocol_version") != PROTOCOL_VERSION:
        raise Malformed("welcome.protocol_version is %r, expected %d"
                        % (welcome.get("protocol_version"), PROTOCOL_VERSION))
    period = welcome.get("period")  # §5.2: a number, or absent for a source without a period
    if period is not None and (not is_number(period) or not math.isfinite(period) or period <= 0):
        raise Malformed("welcome.period is not a positive number: %r" % (period,))
    initial = welcome.get("initial")
    if not isinstance(initial, dict):
        raise Malformed("welcome.initial is missing or not an object")
    check_values(initial, scene, scene["t_start"], "welcome.initial")
    return welcome


def encode_step_request(step, t, dt, eta_gauge, eta_two_way):
    """PROTOCOL.md §6.1: 32 + 8*(ng + nt) bytes."""
    head = STEP_REQUEST_HEAD.pack(step, t, dt, len(eta_gauge), len(eta_two_way))
    return head + struct.pack("<%dd" % len(eta_gauge), *eta_gauge) \
                + struct.pack("<%dd" % len(eta_two_way), *eta_two_way)


def decode_step_reply(payload):
    """PROTOCOL.md §6.2: 40 + 8*(nin + nout + ng) bytes. Returns (step, flags, values)."""
    if len(payload) < STEP_REPLY_HEAD.size:
        raise Malformed("step_reply has %d bytes, shorter than its 40-byte head" % len(payload))
    step, t, flags, n_in, n_out, n_gauge, eta_in = STEP_REPLY_HEAD.unpack_from(payload)
    expected = STEP_REPLY_HEAD.size + 8 * (n_in + n_out + n_gauge)
    if len(payload) != expected:
        raise Malformed("step_reply has %d bytes, its counts (%d, %d, %d) need %d"
                        % (len(payload), n_in, n_out, n_gauge, expected))
    arrays = struct.unpack_from("<%dd" % (n_in + n_out + n_gauge), payload, STEP_REPLY_HEAD.size)
    values = {
        "t": t,
        "eta_in": eta_in,
        "u_in": list(arrays[:n_in]),
        "u_out": list(arrays[n_in:n_in + n_out]),
        "eta_target": list(arrays[n_in + n_out:]),
    }
    return step, flags, values


def run_step(sock, scene, step, t, dt, eta_gauge):
    """One coupling step. Returns (values at t + dt, flags, round trip in seconds)."""
    request = encode_step_request(step, t, dt, eta_gauge, [])
    start = time.perf_counter()
    send_frame(sock, STEP_REQUEST, request)
    payload = expect(sock, STEP_REPLY, "step_reply %d" % step)
    elapsed = time.perf_counter() - start
    echoed, flags, values = decode_step_reply(payload)
    if echoed != step:
        raise Malformed("step_reply echoes step %d, expected %d" % (echoed, step))
    check_values(values, scene, t + dt, "step_reply %d" % step)
    return values, flags, elapsed


def query_status(sock):
    """control status -> control_reply (PROTOCOL.md §8, [C3]). Returns the reply object."""
    send_json(sock, CONTROL, {"command": "status"})
    reply = parse_json(expect(sock, CONTROL_REPLY, "control_reply"), "control_reply")
    if reply.get("command") != "status" or reply.get("ok") is not True:
        raise BrokerError("status request failed: %s" % json.dumps(reply))
    if not isinstance(reply.get("open_sessions"), int) or isinstance(reply.get("open_sessions"), bool):
        raise Malformed("status.open_sessions is not an integer: %r" % (reply.get("open_sessions"),))
    return reply


def say_bye(sock):
    """bye -> bye {"reason": "bye"} (PROTOCOL.md §8, [X1])."""
    send_json(sock, BYE, {"reason": "done"})
    payload = expect(sock, BYE, "bye")
    reason = parse_json(payload, "bye").get("reason", "") if payload else ""
    if reason != "bye":
        raise Malformed("the broker answered bye with reason %r, expected 'bye'" % reason)


# ---- main ----------------------------------------------------------------------------------

def connect(host, port, timeout):
    try:
        sock = socket.create_connection((host, port), timeout=timeout)
    except socket.timeout:
        raise ConnectionProblem("timed out connecting to %s:%d" % (host, port))
    except OSError as e:
        raise ConnectionProblem("cannot connect to %s:%d: %s" % (host, port, e))
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    sock.settimeout(timeout)
    return sock


def run_session(args):
    scene = flume_scene(args.dt)
    sock = connect(args.host, args.port, args.timeout)
    with sock:
        welcome = handshake(sock, scene)
        values = welcome["initial"]
        t = scene["t_start"]
        round_trips = []
        clamped_steps = 0
        status_at = args.steps // 2
        for k in range(args.steps):
            if k == status_at:
                query_status(sock)
            t = scene["t_start"] + k * args.dt
            # Stand-in for the SPH solver: this client measures nothing physical. As the
            # "measured" gauge elevations it sends back the eta_target values of the
            # previous reply (or of welcome.initial for step 0).
            eta_gauge = values["eta_target"]
            values, flags, elapsed = run_step(sock, scene, k, t, args.dt, eta_gauge)
            round_trips.append(elapsed)
            if flags & FLAG_CLAMPED:
                clamped_steps += 1
        if args.steps == 0:
            query_status(sock)
        say_bye(sock)
    mean_us = 1e6 * sum(round_trips) / len(round_trips) if round_trips else 0.0
    print("ok: session %s, %d steps, final t = %.6f s, last eta_in = %.6g m, "
          "mean round trip %.1f us, %d steps clamped"
          % (welcome.get("session_id"), args.steps, values["t"], values["eta_in"],
             mean_us, clamped_steps))


def self_test():
    """The worked examples of PROTOCOL.md §9, byte for byte, from this file's own encoders.
    Returns the exit status: 0 when both match."""
    payload = b'{"reason":"done"}'
    bye = HEADER.pack(MAGIC, PROTOCOL_VERSION, BYE, len(payload), zlib.crc32(payload)) + payload
    step = encode_step_request(0, 0.0, 0.02, [0.0, 0.0], [])
    checks = [
        ("bye header", bye[:16].hex(" ") == "57 56 42 4b 02 00 08 00 11 00 00 00 fe 5b 95 d6"),
        ("step_request size", len(step) == 48),
        ("step_request CRC-32", zlib.crc32(step) == 0x6421B0E4),
        ("step_request dt and counts",
         step[16:32].hex(" ") == "7b 14 ae 47 e1 7a 94 3f 02 00 00 00 00 00 00 00"),
    ]
    failed = [name for name, ok in checks if not ok]
    for name in failed:
        print("python_client: self-test: %s differs from PROTOCOL.md §9" % name, file=sys.stderr)
    if not failed:
        print("ok: the worked examples of PROTOCOL.md §9")
    return 1 if failed else 0


def parse_args(argv):
    p = argparse.ArgumentParser(description="Minimal wavebroker client (see protocol/PROTOCOL.md).")
    p.add_argument("--host", default="127.0.0.1", help="broker address (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=50007, help="broker port (default 50007)")
    p.add_argument("--steps", type=int, default=100, help="coupling steps to run (default 100)")
    p.add_argument("--dt", type=float, default=0.02, help="coupling step in s (default 0.02)")
    p.add_argument("--timeout", type=float, default=10.0,
                   help="seconds to wait for the connection and for each reply (default 10)")
    p.add_argument("--self-test", action="store_true",
                   help="check this client's encoders against PROTOCOL.md §9 and exit (no broker)")
    args = p.parse_args(argv)
    if not 0 < args.port < 65536:
        p.error("--port must be in 1..65535")
    if args.steps < 0:
        p.error("--steps must be >= 0")
    if not (math.isfinite(args.dt) and args.dt > 0):
        p.error("--dt must be positive and finite")
    if not (math.isfinite(args.timeout) and args.timeout > 0):
        p.error("--timeout must be positive and finite")
    return args


def main(argv=None):
    args = parse_args(argv)
    if args.self_test:
        return self_test()
    try:
        run_session(args)
    except ClientError as e:
        print("python_client: %s" % e, file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        print("python_client: interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
