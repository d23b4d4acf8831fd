"""The bursts of adcs/port.h on every port (fsw/port/port_impl.h): the Linux port's batched ones
(sendmmsg, recvmmsg) must be what the Linux programs link, the frame-by-frame defaults of the
common layer (fsw/port/port.c, weak definitions) what the fake's programs link, and the
Cortex-M3 flight image the mcu port's own (a receive burst takes every complete line of the
UART's ring, a send burst starts the UART once: fsw/port/mcu/port_mcu.c), its loop sending
nothing frame by frame.

A weak default that silently stood in for the batched ones (the Linux bursts moved to an
object the linker never takes) would still pass every bus test, one system call a frame: this
reads the symbol tables. Negative control: the fake's test program shows the weak defaults, so
the check tells the two apart.
"""
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = ROOT / "build" / "host" / "bin"
IMAGE = ROOT / "build" / "cm3" / "bin" / "adcs-fsw-fixed.elf"
BURSTS = ("adcs_port_impl_can_send_burst", "adcs_port_impl_can_recv_burst")


def symbols(path, nm="nm"):
    """{name: nm type letter} of a linked program (undefined ones as 'U')."""
    if not path.exists():
        pytest.fail(f"{path} is not built: run make")
    out = subprocess.run([nm, str(path)], capture_output=True, text=True, check=True).stdout
    table = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2:
            table[parts[-1].split("@")[0]] = parts[-2]  # recvmmsg@GLIBC_2.12: recvmmsg
    return table


def kinds(table):
    return tuple(table.get(name) for name in BURSTS)


@pytest.mark.parametrize("program", ["adcs-fsw", "adcs-hop", "adcs-plant",
                                     "tests/fsw/test_port_args_linux"])
def test_linux_programs_link_the_batched_bursts(program):
    table = symbols(BIN / program)
    assert kinds(table) == ("T", "T"), kinds(table)
    assert table.get("sendmmsg") == "U" and table.get("recvmmsg") == "U"


def test_control_the_fake_links_the_frame_by_frame_defaults():
    table = symbols(BIN / "tests" / "fsw" / "test_port_fake")
    assert kinds(table) == ("W", "W"), kinds(table)
    assert "sendmmsg" not in table and "recvmmsg" not in table


def test_flight_image_links_the_mcu_ports_bursts():
    if shutil.which("arm-none-eabi-nm") is None:
        pytest.fail("arm-none-eabi-nm missing: run make setup")
    # the port's library defines both bursts strongly, so they, not port.c's weak frame-by-frame
    # defaults, are what the image links (link-time optimisation then inlines them, so the
    # image's own table cannot name them)
    lib = IMAGE.parent.parent / "lib" / "libadcs_port_mcu.a"
    assert kinds(symbols(lib, nm="arm-none-eabi-nm")) == ("T", "T")
    table = symbols(IMAGE, nm="arm-none-eabi-nm")
    # the loop sends in bursts only: the burst call is there (a local copy under link-time
    # optimisation, adcs_port_can_send_burst.constprop.N), the single-frame send is not
    assert any(n.split(".")[0] == "adcs_port_can_send_burst" for n in table), sorted(table)[:20]
    assert not any(n.split(".")[0] == "adcs_port_can_send" for n in table)
