"""The Cortex-M3 run time that every target-test image stands on (fsw/port/mcu start-up, linker
script and mcu_rt.c, tests/target/target_sbrk.c, tools/cross/run-cm3.sh): small programs whose
outcome is known from their source, built with arm-none-eabi-gcc and run under
qemu-system-arm -M mps2-an385. The exit status must reach the host unchanged, a fault must end the
run with status 1 and say where, and the heap must be exactly the RAM the linker script leaves.
(The reset handler's .data copy and .bss clear are not tested here: QEMU loads every segment at
its run address into zeroed RAM, so a broken copy would pass under it.)"""

import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
MCU = ROOT / "fsw" / "port" / "mcu"
CC = "arm-none-eabi-gcc"
ARCH = ["-mcpu=cortex-m3", "-mthumb", "-mfloat-abi=soft"]

pytestmark = pytest.mark.skipif(
    shutil.which(CC) is None or shutil.which("qemu-system-arm") is None,
    reason="Cortex-M3 toolchain or QEMU missing")

PRELUDE = """
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
int main(void);
"""


def run_image(tmp_path, body, heap=False):
    src = tmp_path / "prog.c"
    src.write_text(PRELUDE + body)
    elf = tmp_path / "prog.elf"
    sources = [src, MCU / "startup_cm3.S", MCU / "mcu_rt.c"]
    if heap:
        sources.append(ROOT / "tests" / "target" / "target_sbrk.c")
    subprocess.run([CC, *ARCH, "-std=c11", "-O2", "-Wall", "-Werror", f"-I{MCU}",
                    *map(str, sources), "-T", str(MCU / "mps2_an385.ld"), "-nostartfiles",
                    "--specs=rdimon.specs", "-Wl,--gc-sections", "-o", str(elf)], check=True)
    return subprocess.run(["bash", str(ROOT / "tools" / "cross" / "run-cm3.sh"), str(elf)],
                          capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("status", [0, 1, 3, 77])
def test_exit_status_reaches_the_host(tmp_path, status):
    r = run_image(tmp_path, f'int main(void) {{ printf("hello %d\\n", {status}); return {status}; }}',
                  heap=True)
    assert r.returncode == status
    assert f"hello {status}" in r.stdout


def test_fault_ends_the_run_with_status_1(tmp_path):
    # a store to an address with nothing behind it: BusFault, escalated to HardFault
    r = run_image(tmp_path, "int main(void) { *(volatile uint32_t *)0xf0000000u = 1u; return 0; }")
    assert r.returncode == 1
    assert "unexpected exception 3 (HardFault)" in r.stdout


def test_heap_is_the_ram_between_bss_and_stack(tmp_path):
    # 4 MiB RAM minus the 256 KiB stack: 3 MiB fits, 4 MiB cannot
    r = run_image(tmp_path, """
int main(void)
{
    void *p = malloc(3u << 20);
    if (p == NULL) { return 10; }
    free(p);
    if (malloc(4u << 20) != NULL) { return 11; }
    return 0;
}""", heap=True)
    assert r.returncode == 0, r.stdout + r.stderr

