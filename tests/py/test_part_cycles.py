"""No include cycle and no call cycle between the parts of hil/, sim/ and fsw/port/
(tools/check/part_cycles.py), and adcs-sil links nothing of the SocketCAN port.

- the host build's sources and objects: no strongly connected set of two or more parts;
- negative controls, each injecting the defect into what the check reads and asserting that it
  names it: the engine calling its real-time clock by name (an object attributed to
  hil/harness/harness.c that calls hil_rt_clock: the shape the harness had when harness.c and
  realtime.c called each other), a plant header that includes the harness's, and a file pair
  of two parts (hil/bus, sim/rng) calling each other;
- adcs-sil defines no symbol of fsw/port/linux's objects and imports no socket call; its link
  line names no port library; the same test on adcs-plant (which must link the port) finds
  them, so it can fail.
"""
import importlib.util
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
OBJ = ROOT / "build" / "host" / "obj"
BIN = ROOT / "build" / "host" / "bin"
INC = ["-I", str(ROOT / "fsw/include"), "-I", str(ROOT / "sim/include"), "-I", str(ROOT / "hil/include")]

spec = importlib.util.spec_from_file_location("part_cycles", ROOT / "tools" / "check" / "part_cycles.py")
pc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pc)

pytestmark = pytest.mark.skipif(not (OBJ / "hil" / "harness" / "harness.o").exists(),
                                reason="no host build (make -j2)")


def compile_c(tmp_path, name, text):
    src = tmp_path / f"{name}.c"
    src.write_text(text)
    obj = tmp_path / f"{name}.o"
    subprocess.run(["gcc", *INC, "-D_DEFAULT_SOURCE", "-c", str(src), "-o", str(obj)], check=True)
    return str(obj)


def cycles(**kw):
    edges, _, _ = pc.build_graph(str(ROOT), str(OBJ), **kw)
    return pc.strong_sets(edges)


def test_no_cycle_between_parts():
    assert cycles() == []


def test_engine_calling_its_real_time_clock_is_a_cycle(tmp_path):
    obj = compile_c(tmp_path, "engine_names_clock",
                    '#include "hil/realtime.h"\n'
                    "hil_clock_t engine_default_clock(hil_rt_t *rt, hil_link_socket_t *l);\n"
                    "hil_clock_t engine_default_clock(hil_rt_t *rt, hil_link_socket_t *l)\n"
                    "{\n    return hil_rt_clock(rt, l);\n}\n")
    found = cycles(extra_objects={"hil/harness/harness.c": obj})
    assert any({"hil/harness/harness", "hil/harness/realtime"} <= set(c) for c in found), found


def test_plant_header_including_the_harness_is_a_cycle():
    plant_h = (ROOT / "sim/include/sim/plant.h").read_text()
    bad = plant_h.replace("#define SIM_PLANT_H", '#define SIM_PLANT_H\n#include "hil/harness.h"', 1)
    assert bad != plant_h
    found = cycles(extra_files={"sim/include/sim/plant.h": bad})
    assert any({"sim/plant", "hil/harness/harness"} <= set(c) for c in found), found


def test_file_pair_calling_each_other_across_parts_is_a_cycle(tmp_path):
    a = compile_c(tmp_path, "pair_a", "void canary_b(void);\nvoid canary_a(void);\n"
                                      "void canary_a(void)\n{\n    canary_b();\n}\n")
    b = compile_c(tmp_path, "pair_b", "void canary_a(void);\nvoid canary_b(void);\n"
                                      "void canary_b(void)\n{\n    canary_a();\n}\n")
    found = cycles(extra_objects={"hil/bus/canary_a.c": a, "sim/rng/canary_b.c": b})
    assert ["hil/bus", "sim/rng"] in found, found
    # either half alone is no cycle
    assert cycles(extra_objects={"hil/bus/canary_a.c": a}) == []


def port_linux_in(binary):
    """Symbols of fsw/port/linux's objects that binary defines, and socket calls it imports."""
    port = set()
    for o in (OBJ / "fsw" / "port" / "linux").glob("*.o"):
        port |= pc.nm_symbols(str(o))[0]
    defined, undefined = pc.nm_symbols(str(binary))
    sockets = {s for s in undefined if s.split("@")[0] in ("socket", "setsockopt", "bind", "ioctl")}
    return (defined & port) | sockets


def link_line(program):
    """The command make would link build/host/bin/PROGRAM with."""
    r = subprocess.run(["make", "-n", "-W", f"hil/app/{program}/main.c", f"build/host/bin/adcs-{program}"],
                       cwd=ROOT, capture_output=True, text=True, check=True)
    lines = [l for l in r.stdout.splitlines() if f"-o build/host/bin/adcs-{program}" in l]
    assert len(lines) == 1, r.stdout
    return lines[0]


def test_sil_links_nothing_of_the_socketcan_port():
    assert port_linux_in(BIN / "adcs-sil") == set()
    assert "libadcs_port_" not in link_line("sil")


def test_the_port_check_finds_the_port_in_the_plant_node():
    found = port_linux_in(BIN / "adcs-plant")
    assert "adcs_port_impl_can_recv_burst" in found and any(s.startswith("setsockopt") for s in found), found
    assert "libadcs_port_linux.a" in link_line("plant")
