#!/usr/bin/python3
"""The DBC checked against the encoder by independent decoders: python-can reads the candump -L
log the project's encoders wrote (can_vectors), canmatrix decodes each frame with
docs/rwtacho.dbc, and every signal must equal the value the encoder was given.
Usage: check_dbc.py CAN_VECTORS DBC WORKDIR"""
import os
import subprocess
import sys

try:
    import can
    import canmatrix.formats
except ImportError as e:  # a loud failure, not a skip: setup.sh --tests installs both
    sys.exit(f"check_dbc: error: {e}: install python3-can and python3-canmatrix (scripts/setup.sh --tests)")

vectors, dbc, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
log, expected = os.path.join(work, "vectors.log"), os.path.join(work, "expected.txt")
subprocess.run([vectors, log, expected], check=True)

db = canmatrix.formats.loadp_flat(dbc)
frames = list(can.CanutilsLogReader(log))
lines = [l.split() for l in open(expected) if l.strip()]
if len(frames) != len(lines):
    sys.exit(f"check_dbc: {len(frames)} frames in the log, {len(lines)} expected")
bad = 0
for msg, exp in zip(frames, lines):
    fid = int(exp[0])
    if msg.arbitration_id != fid or msg.is_extended_id:
        sys.exit(f"check_dbc: python-can read id {msg.arbitration_id:#x}, expected {fid:#x}")
    frame = db.frame_by_id(canmatrix.ArbitrationId(fid, extended=False))
    if frame is None:
        sys.exit(f"check_dbc: the DBC has no message {fid:#x}")
    if frame.size != len(msg.data):
        print(f"{frame.name}: DBC length {frame.size}, frame {len(msg.data)}")
        bad += 1
    decoded = frame.decode(bytes(msg.data))
    for pair in exp[1:]:
        name, value = pair.split("=")
        if name not in decoded:
            print(f"{frame.name}: signal {name} missing from the DBC")
            bad += 1
            continue
        got = float(decoded[name].phys_value)
        want = float(value)
        if abs(got - want) > 1e-9 * max(1.0, abs(want)):
            print(f"{frame.name}.{name}: DBC decodes {got!r}, encoder was given {want!r} (data {msg.data.hex()})")
            bad += 1
print(f"check_dbc: {len(frames)} frames, {sum(len(l) - 1 for l in lines)} signals decoded by canmatrix, {bad} mismatches")
sys.exit(1 if bad else 0)
