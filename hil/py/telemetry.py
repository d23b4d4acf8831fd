"""A session's bus.log decoded with the DBC (hil/py/icd.py): per message the times and every
signal, vectorised, and flight-tlm.csv, the flight telemetry of each cycle.
"""

from __future__ import annotations

import os
import re
from collections import defaultdict

import icd


def decode_log(path: str, names: list) -> dict:
    """{message name: (t_s array, {signal: array})} for the named messages of a candump -L
    log, decoded with the DBC's signal definitions (start bit, length, sign, scale, offset:
    every signal of this ICD is little-endian), vectorised: a day of bus traffic in seconds."""
    import numpy as np
    msgs = {icd.frame_id(n): icd.message(n) for n in names}
    want = "|".join(f"{i:03X}" for i in msgs)
    with open(path, encoding="ascii") as f:
        text = f.read()
    rows = defaultdict(lambda: ([], []))
    for t, ident, data in re.findall(r"^\(([0-9.]+)\) \S+ (" + want + r")#([0-9A-F]*)$", text, re.M):
        r = rows[ident]
        r[0].append(t)
        r[1].append(data.ljust(16, "0"))
    out = {}
    for ident, (ts, data) in rows.items():
        msg = msgs[int(ident, 16)]
        raw = np.frombuffer(bytes.fromhex("".join(data)), dtype="<u8").astype(np.uint64)
        sig = {}
        for s_ in msg.signals:
            if s_.byte_order != "little_endian":
                raise ValueError(f"{msg.name}.{s_.name}: big-endian signals are not in this ICD")
            v = (raw >> np.uint64(s_.start)) & np.uint64((1 << s_.length) - 1)
            v = v.astype(np.int64)
            if s_.is_signed:
                v = np.where(v >= (1 << (s_.length - 1)), v - (1 << s_.length), v)
            sig[s_.name] = v * s_.scale + s_.offset if (s_.scale != 1 or s_.offset != 0) else v
        out[msg.name] = (np.array(ts, dtype=float), sig)
    return out


def decode_flight(out: str) -> None:
    """flight-tlm.csv: each OBC_ATT (the last frame of a cycle's command) with the cycle's
    OBC_TLM and the latest MAG_MEAS and MTQ_CMD before it, decoded from bus.log with the DBC."""
    import numpy as np
    d = decode_log(os.path.join(out, "bus.log"), ["OBC_TLM", "MAG_MEAS", "MTQ_CMD", "OBC_ATT"])
    if "OBC_ATT" not in d or "OBC_TLM" not in d:
        raise ValueError("no flight telemetry in bus.log")
    t_att, att = d["OBC_ATT"]
    cols = {"t_s": t_att}
    for name in ("OBC_TLM", "MAG_MEAS", "MTQ_CMD"):
        if name not in d:
            continue
        t, sig = d[name]
        idx = np.searchsorted(t, t_att, side="right") - 1
        ok = idx >= 0
        for k, v in sig.items():
            col = np.full(len(t_att), np.nan)
            col[ok] = v[idx[ok]]
            cols[k] = col
    cols.update(att)
    import pandas as pd
    tmp = os.path.join(out, "flight-tlm.csv.part")
    pd.DataFrame(cols).to_csv(tmp, index=False, float_format="%.9g")
    os.replace(tmp, os.path.join(out, "flight-tlm.csv"))



def modes(path: str) -> list:
    """The flight's mode (OBC_TLM_MODE) of every OBC_TLM in a bus log, in order."""
    d = decode_log(path, ["OBC_TLM"])
    return [int(m) for m in d["OBC_TLM"][1]["OBC_TLM_MODE"]] if "OBC_TLM" in d else []
