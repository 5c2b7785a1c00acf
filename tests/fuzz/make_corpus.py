#!/usr/bin/env python3
"""Writes the seed corpus of frame_decoder_fuzz (one valid frame of each message type, a two-frame
stream, and a few near-misses) into tests/fuzz/corpus/. Run once; the corpus is committed."""
import json
import os
import struct
import sys
import zlib

VERSION = 2
TYPES = {"hello": 1, "welcome": 2, "step_request": 3, "step_reply": 4, "control": 5,
         "control_reply": 6, "error": 7, "bye": 8}


def frame(msg_type, payload):
    return b"WVBK" + struct.pack("<HHII", VERSION, msg_type, len(payload), zlib.crc32(payload)) + payload


def js(obj):
    return json.dumps(obj, separators=(",", ":")).encode()


def main(out):
    os.makedirs(out, exist_ok=True)
    scene = {"g": 9.81, "depth": 0.4, "dp": 0.02, "dt_coupling": 0.02, "t_start": 0.0,
             "inlet": {"x": 0.0, "z": [-0.39, -0.2, 0.0, 0.05]},
             "outlet": {"x": 2.0, "z": [-0.39, -0.1]}, "gauge_x": [0.16, 1.84], "two_way_x": [1.0, 1.5],
             "absorption": True, "two_way": {"relax_width": 0.2, "mask": [1.1, 1.2]}}
    values = {"t": 0.0, "eta_in": 0.0, "u_in": [0.1, 0.2, 0.3, 0.3], "u_out": [0.0, 0.1],
              "eta_target": [0.01, 0.02]}
    step_req = struct.pack("<QddII", 3, 0.06, 0.02, 2, 2) + struct.pack("<4d", 0.01, -0.02, 0.03, 0.0)
    step_rep = (struct.pack("<QdIIII", 3, 0.08, 1, 4, 2, 2) + struct.pack("<d", 0.04)
                + struct.pack("<8d", *range(8)))
    seeds = {
        "hello": frame(1, js({"protocol_version": VERSION, "client_name": "seed", "scene": scene,
                              "source": {"kind": "airy", "H": 0.1, "T": 1.2}})),
        "welcome": frame(2, js({"protocol_version": VERSION, "session_id": 1, "broker": "wavebroker",
                                "source": {"kind": "airy"}, "initial": values, "period": 1.2})),
        "step_request": frame(3, step_req),
        "step_reply": frame(4, step_rep),
        "control_status": frame(5, js({"command": "status"})),
        "control_swap": frame(5, js({"command": "swap_source", "fade_time": 2.0,
                                     "source": {"kind": "airy", "H": 0.05, "T": 2.0}})),
        "control_reply": frame(6, js({"command": "status", "ok": True})),
        "error": frame(7, js({"code": 10, "name": "step_out_of_order", "message": "expected 4"})),
        "bye": frame(8, js({"reason": "done"})),
        "bye_empty": frame(8, b""),
        "stream": frame(3, step_req) + frame(8, js({"reason": "done"})),
        "oversize": b"WVBK" + struct.pack("<HHII", 1, 3, 0xFFFFFFFF, 0),
        "bad_count": frame(3, struct.pack("<QddII", 0, 0.0, 0.02, 0xFFFF, 0)),
        "bom": frame(8, b"\xef\xbb\xbf" + js({"reason": "done"})),
        "duplicate_key": frame(5, b'{"command":"status","command":"shutdown"}'),
        "old_version": b"WVBK" + struct.pack("<HHII", 1, 8, 0, 0),
    }
    for name, data in seeds.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus"))
