"""The flight ICD for Python: the DBC (fsw/icd/adcs.dbc: every frame's identifier, sender,
layout, scaling) and the onboard computer's EDS (fsw/od/adcs_obc.eds: its object dictionary),
each read once per process, and what a tool or test asks of them by name.

    import icd
    icd.frame_id("MTQ_CMD")            # 0x203
    icd.message("OBC_TLM").signals     # the layout (cantools)
    icd.decode(0x181, data)            # {signal: value}, scaled
    icd.encode("HARNESS_TIME", {...})  # bytes, range-checked
    icd.sender(0x602)                  # "OBC": the node that sends it
    icd.ids_from("OBC")                # every identifier the onboard computer sends
    icd.node_id("MAG")                 # 2: the CANopen node (its heartbeat is 0x700 + node)
    icd.od()                           # the EDS as a canopen ObjectDictionary

Nothing here writes a frame layout or an identifier again: what the ICD does not say (an
identifier of no frame) is None, and the caller decides.
"""

from __future__ import annotations

import functools
import os

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DBC = os.path.join(ROOT, "fsw", "icd", "adcs.dbc")
EDS = os.path.join(ROOT, "fsw", "od", "adcs_obc.eds")
HEARTBEAT_BASE = 0x700  # CANopen: a node's heartbeat / boot-up is 0x700 + its node id


@functools.cache
def db():
    """The DBC as a cantools database (read on the first call)."""
    import cantools
    return cantools.database.load_file(DBC)


def message(name_or_id):
    """The cantools message of a frame, by name or identifier (KeyError if the ICD has none)."""
    if isinstance(name_or_id, str):
        return db().get_message_by_name(name_or_id)
    return db().get_message_by_frame_id(name_or_id)


def frame_id(name: str) -> int:
    return message(name).frame_id


def name_of(ident: int):
    """The frame's name, None for an identifier of no frame of the ICD."""
    m = _by_id().get(ident)
    return m.name if m is not None else None


@functools.cache
def _by_id() -> dict:
    return {m.frame_id: m for m in db().messages}


def sender(ident: int):
    """The DBC node that sends the frame (OBC, MAG, ..., GROUND, HARNESS); None for an
    identifier of no frame."""
    m = _by_id().get(ident)
    return m.senders[0] if m is not None and m.senders else None


def ids_from(*nodes: str) -> frozenset:
    """Every identifier the named DBC nodes send."""
    return frozenset(m.frame_id for m in db().messages if set(m.senders) & set(nodes))


def nodes() -> tuple:
    """The DBC's nodes (BU_), in its order."""
    return tuple(n.name for n in db().nodes)


@functools.cache
def node_id(node: str) -> int:
    """The CANopen node id of a DBC node: that of its heartbeat frame (0x700 + id)."""
    hb = [m.frame_id for m in db().messages
          if node in m.senders and m.frame_id & ~0x7F == HEARTBEAT_BASE]
    if len(hb) != 1:
        raise KeyError(f"{node}: no heartbeat frame in {DBC} (not a CANopen node)")
    return hb[0] & 0x7F


def decode(name_or_id, data: bytes, **kw) -> dict:
    """The frame's signals, scaled (cantools decode_message; kw: its options)."""
    return message(name_or_id).decode(bytes(data), **kw)


def encode(name_or_id, signals: dict, **kw) -> bytes:
    """The frame's data from its signals, range-checked by cantools."""
    return bytes(message(name_or_id).encode(signals, **kw))


@functools.cache
def od():
    """The onboard computer's object dictionary (the EDS, canopen.import_od; "$NODEID" in it is
    the onboard computer's node id)."""
    import canopen
    return canopen.import_od(EDS, node_id("OBC"))


class _Ids:
    """icd.ID.MTQ_CMD: a frame's identifier by its name, as code reads best."""

    def __getattr__(self, name: str) -> int:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return frame_id(name)
        except KeyError:
            raise AttributeError(f"no frame {name} in {DBC}") from None


ID = _Ids()
