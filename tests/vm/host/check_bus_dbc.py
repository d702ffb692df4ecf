#!/usr/bin/python3
"""Telemetry recorded on real vcan, decoded by independent decoders: python-can reads the guest's
candump -L log, canmatrix decodes every frame with docs/rwtacho.dbc, and each telemetry set's
sample index, count and averaged speed must equal the row rwtacho decoded from the same log.
Usage: check_bus_dbc.py CANDUMP_LOG DBC RWTACHO_CSV (rwtacho record --decode --boundaries received)"""
import sys

try:
    import can
    import canmatrix.formats
except ImportError as e:  # a loud failure, not a skip: setup.sh --tests installs both
    sys.exit(f"check_bus_dbc: error: {e}: install python3-can and python3-canmatrix (scripts/setup.sh --tests)")

log, dbc, csv = sys.argv[1:4]
db = canmatrix.formats.loadp_flat(dbc)
frames = {}
unknown = 0
sets = {}  # seq -> {message: decoded}, completed sets keyed by sample index
by_index = {}
n = 0
for msg in can.CanutilsLogReader(log):
    n += 1
    f = frames.get(msg.arbitration_id)
    if f is None:
        f = db.frame_by_id(canmatrix.ArbitrationId(msg.arbitration_id, extended=False))
        frames[msg.arbitration_id] = f
    if f is None or msg.is_extended_id or f.size != len(msg.data):
        unknown += 1
        continue
    if f.name not in ("TEL_SAMPLE", "TEL_SPEED"):
        continue
    d = {k: v.phys_value for k, v in f.decode(bytes(msg.data)).items()}
    part = sets.setdefault(int(d["seq"]), {})
    part[f.name] = d
    if f.name == "TEL_SPEED" and "TEL_SAMPLE" in part:  # TEL_SPEED follows TEL_SAMPLE in a set
        s = part.pop("TEL_SAMPLE")
        by_index[int(s["sample_index"])] = (int(s["count"]), float(d["avg_speed"]), int(d["periods"]))
        sets.pop(int(d["seq"]))
if unknown:
    sys.exit(f"check_bus_dbc: {unknown} of {n} frames have no message of that id and length in the DBC")
meta, rows, col = {}, [], {}
for line in open(csv):
    if line.startswith("#"):
        k, _, v = line[2:].partition(": ")
        meta[k] = v.strip()
    elif line.startswith("t,"):
        col = {name: i for i, name in enumerate(line.rstrip("\n").split(","))}
    else:
        rows.append(line.rstrip("\n").split(","))
ts = float(meta["ts"])
bad = 0
for r in rows:
    t_nominal, node_count, avg = float(r[col["t_nominal"]]), int(float(r[col["node_count"]])), float(r[col["avg_rpm"]])
    index = round(t_nominal / ts)
    got = by_index.get(index)
    if got is None:
        print(f"sample {index}: no TEL_SAMPLE + TEL_SPEED in the log")
        bad += 1
    elif got[0] != node_count or abs(got[1] - avg) > 1e-6 * max(1.0, abs(avg)) or got[2] != 1:
        print(f"sample {index}: canmatrix count {got[0]} speed {got[1]!r} periods {got[2]}, rwtacho {node_count} {avg!r}")
        bad += 1
print(f"check_bus_dbc: {n} frames read by python-can, {len(by_index)} sets decoded by canmatrix, "
      f"{len(rows)} rwtacho rows compared, {bad} mismatches")
sys.exit(1 if bad or len(rows) < 100 else 0)
