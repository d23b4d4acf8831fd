"""fsw/ compiles with fsw/include alone and reaches no sim/ or hil/ header by any path
(tools/check/fsw-includes.sh, run by every build as fsw-include-check).

- negative controls: a plant header does not compile with fsw's include path; relative includes
  that get past it are named by the check (exit 1), each header once, whatever the path spelling;
- the check reads make's dependency format (continuations, -MP phony targets) and passes a
  flight object that includes only fsw/ and system headers;
- every dependency file of the host build's flight objects passes.
"""
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
CHECK = ROOT / "tools" / "check" / "fsw-includes.sh"
FSW_INC = ["-I", str(ROOT / "fsw" / "include")]


def check(*depfiles):
    return subprocess.run(["bash", str(CHECK), *map(str, depfiles)], capture_output=True, text=True)


def deps(tmp_path, name, src_text):
    """gcc -MM with fsw's include path on a source placed in tools/check's directory depth."""
    src = tmp_path / "a" / "b" / f"{name}.c"
    src.parent.mkdir(parents=True, exist_ok=True)
    src.write_text(src_text)
    d = tmp_path / f"{name}.d"
    r = subprocess.run(["gcc", *FSW_INC, "-MM", "-MP", "-MT", f"{name}.o", "-MF", str(d), str(src)],
                       capture_output=True, text=True)
    return r, d


def test_plant_header_does_not_compile_with_the_fsw_include_path():
    r = subprocess.run(["gcc", *FSW_INC, "-fsyntax-only", str(ROOT / "tools/check/fsw_include_canary.c")],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "sim/rng.h" in r.stderr


def test_relative_includes_are_named(tmp_path):
    d = tmp_path / "canary.d"
    subprocess.run(["gcc", *FSW_INC, "-MM", "-MP", "-MT", "canary.o", "-MF", str(d),
                    str(ROOT / "tools/check/fsw_include_canary_rel.c")], check=True)
    r = check(d)
    assert r.returncode == 1, r.stdout + r.stderr
    named = sorted(line.split(": ")[-1] for line in r.stderr.splitlines() if line.endswith(".h"))
    assert named == ["hil/include/hil/bus.h", "sim/include/sim/rng.h"]


def test_absolute_and_dotted_paths_are_normalised(tmp_path):
    d = tmp_path / "x.d"
    d.write_text(f"x.o: fsw/adcs/know.c {ROOT}/fsw/include/adcs/know.h \\\n"
                 f" {ROOT}/fsw/../sim/include/sim/time.h /usr/include/stdio.h\n"
                 f"{ROOT}/fsw/include/adcs/know.h:\n")
    r = check(d)
    assert r.returncode == 1
    assert r.stderr.splitlines()[0].endswith(": sim/include/sim/time.h")


def test_clean_object_passes(tmp_path):
    r, d = deps(tmp_path, "clean", '#include <stdint.h>\n#include "adcs/know.h"\n'
                                   "int clean(void);\nint clean(void) { return 0; }\n")
    assert r.returncode == 0, r.stderr
    assert "know.h" in d.read_text() and "vec3.h" in d.read_text()
    res = check(d)
    assert res.returncode == 0, res.stderr
    assert "1 flight objects, every header under fsw/" in res.stdout


def test_unreadable_file_is_an_error(tmp_path):
    assert check(tmp_path / "missing.d").returncode == 2
    assert subprocess.run(["bash", str(CHECK)], capture_output=True).returncode == 2


def test_host_build_flight_objects_pass():
    dfiles = sorted((ROOT / "build" / "host" / "obj" / "fsw").rglob("*.d"))
    assert len(dfiles) > 40, "build first: make"
    r = check(*dfiles)
    assert r.returncode == 0, r.stderr
