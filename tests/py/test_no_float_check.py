"""The fixed-point build's no-float check (tools/cross/check-no-float.sh) against C snippets whose
use of floating point is known from their source: every snippet that computes in float or double
or calls libm must be caught, naming the helper; integer-only snippets, including those that need
the compiler's integer helpers (64-bit division, multiplication, shifts), must pass."""

import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CHECK = ROOT / "tools" / "cross" / "check-no-float.sh"
CC = "arm-none-eabi-gcc"
ARCH = ["-mcpu=cortex-m3", "-mthumb", "-mfloat-abi=soft"]



@pytest.fixture(autouse=True)
def _tools_installed():
    """make setup installs the tools this module needs: a missing one is an error, never a skip."""
    if shutil.which(CC) is None:
        pytest.fail("arm-none-eabi-gcc missing: run make setup")


HEADER = "#include <stdint.h>\n#include <math.h>\n"

# snippet body -> a helper (or libm function) the check must name
FLOATING = {
    "float_add": ("float f(float a, float b) { return a + b; }", "__aeabi_fadd"),
    "double_mul": ("double f(double a, double b) { return a * b; }", "__aeabi_dmul"),
    "int_to_float": ("float f(int32_t a) { return (float)a; }", "__aeabi_i2f"),
    "uint_to_double": ("double f(uint32_t a) { return (double)a; }", "__aeabi_ui2d"),
    "int64_to_float": ("float f(int64_t a) { return (float)a; }", "__aeabi_l2f"),
    "float_to_int": ("int32_t f(float a) { return (int32_t)a; }", "__aeabi_f2iz"),
    "float_compare": ("int f(float a, float b) { return a < b; }", "__aeabi_fcmplt"),
    "double_to_float": ("float f(double a) { return (float)a; }", "__aeabi_d2f"),
    "scaled_through_float": ("int32_t f(int32_t x) { return (int32_t)(x * 0.5f); }", "__aeabi_fmul"),
    "libm_sqrtf": ("float f(float a) { return sqrtf(a); }", "sqrtf"),
    "libm_atan2": ("double f(double y, double x) { return atan2(y, x); }", "atan2"),
}

INTEGER = {
    "int64_div": "int64_t f(int64_t a, int64_t b) { return a / b; }",
    "uint64_mod": "uint64_t f(uint64_t a, uint64_t b) { return a % b; }",
    "int64_mul_shift": "int32_t f(int32_t a, int32_t b) { return (int32_t)(((int64_t)a * b) >> 30); }",
    "int64_shift_var": "int64_t f(int64_t a, unsigned s) { return a << s; }",
    "int32_div": "int32_t f(int32_t a, int32_t b) { return a / b; }",
    "clz": "int f(uint32_t a) { return __builtin_clz(a | 1u); }",
    # a float constant folded at compile time leaves no floating point in the object
    "folded_constant": "int32_t f(void) { return (int32_t)(0.001 * 268435456.0); }",
}


# The Cortex-M3 build compiles fat link-time-optimisation objects (Makefile CM3_LTO); the check
# must see their machine code, not the intermediate code's symbols (no helper call there yet).
LTO = ["-flto", "-flto-partition=one", "-ffat-lto-objects"]


def build_archive(tmp_path, name, body, flags=()):
    src = tmp_path / f"{name}.c"
    src.write_text(HEADER + f"{body.replace('f(', name + '(', 1)}\n")
    obj = tmp_path / f"{name}.o"
    subprocess.run([CC, *ARCH, "-O2", *flags, "-c", str(src), "-o", str(obj)], check=True)
    lib = tmp_path / f"lib{name}.a"
    subprocess.run(["arm-none-eabi-ar", "rcs", str(lib), str(obj)], check=True)
    return lib


def libm_path():
    out = subprocess.run([CC, *ARCH, "-print-file-name=libm.a"], check=True,
                         capture_output=True, text=True)
    return out.stdout.strip()


def run_check(*files):
    return subprocess.run(["bash", str(CHECK), "--libm", libm_path(), *map(str, files)],
                          capture_output=True, text=True)


@pytest.mark.parametrize("name", sorted(FLOATING))
def test_floating_point_is_caught(tmp_path, name):
    body, helper = FLOATING[name]
    lib = build_archive(tmp_path, name, body)
    r = run_check(lib)
    assert r.returncode == 1, r.stdout + r.stderr
    assert f" {helper}" in r.stderr


@pytest.mark.parametrize("name", ["float_add", "scaled_through_float", "int_to_float"])
def test_floating_point_is_caught_in_lto_objects(tmp_path, name):
    body, helper = FLOATING[name]
    lib = build_archive(tmp_path, name, body, LTO)
    r = run_check(lib)
    assert r.returncode == 1, r.stdout + r.stderr
    assert f" {helper}" in r.stderr


@pytest.mark.parametrize("name", sorted(INTEGER))
def test_integer_code_passes(tmp_path, name):
    lib = build_archive(tmp_path, name, INTEGER[name])
    r = run_check(lib)
    assert r.returncode == 0, r.stdout + r.stderr


def test_one_bad_member_fails_a_clean_set(tmp_path):
    good = build_archive(tmp_path, "good", INTEGER["int64_div"])
    bad = build_archive(tmp_path, "bad", FLOATING["float_add"][0])
    r = run_check(good, bad)
    assert r.returncode == 1
    assert "libbad.a:bad.o __aeabi_fadd" in r.stderr
    assert "libgood.a" not in r.stderr


def test_missing_file_is_an_error_not_a_pass(tmp_path):
    r = run_check(tmp_path / "no_such_lib.a")
    assert r.returncode == 2
