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


HEAP_PROBE = """
int main(void)
{
    /* the heap is 4 MiB of RAM less the 256 KiB stack less .data/.bss: about 3.75 MiB */
    void *p = malloc(3600u << 10);
    if (p == NULL) { return 10; }
    free(p);
    /* 3.81 MiB would reach into the reserved stack: must fail */
    if (malloc(3900u << 10) != NULL) { return 11; }
    return 0;
}"""


def test_heap_is_the_ram_between_bss_and_stack(tmp_path):
    r = run_image(tmp_path, HEAP_PROBE, heap=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_heap_probe_tells_the_bound_apart(tmp_path):
    # negative control: newlib's own _sbrk bounds the heap by the stack pointer only, so the
    # 3.81 MiB block that would overrun the reserved stack is handed out (status 11)
    r = run_image(tmp_path, HEAP_PROBE, heap=False)
    assert r.returncode == 11, r.stdout + r.stderr
