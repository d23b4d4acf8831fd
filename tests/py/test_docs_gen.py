"""The generated references (docs/reference/, `make docs`, tools/docs_gen.py) are fresh: each page
equals what its source renders today. Negative controls: a changed default in the dictionary
description, a changed signal in the DBC, a key added to the scenario parser's table and a
program's changed --help each make the check name the stale page; a key that the scenario README
describes but the parser does not know, and a program whose --help fails, are named as drift."""

import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GEN = os.path.join(ROOT, "tools", "docs_gen.py")
FILES = ["fsw/od/adcs_od.toml", "fsw/icd/adcs.dbc", "tools/od_gen.py", "tools/docs_gen.py",
         "tools/gen/stamp.py", "docs/reference/object-dictionary.md", "docs/reference/icd.md",
         "sim/scenario/scenario.c", "sim/scenarios/README.md", "docs/reference/scenario-keys.md",
         "docs/reference/programs.md"]
LINKED = ["build/host/bin", "sim/app", "fsw/app"]      # the programs, and the folders that name them


def check(root):
    return subprocess.run([sys.executable, GEN, "--check", "--root", root],
                          capture_output=True, text=True)


def copy_tree(tmp):
    for rel in FILES:
        os.makedirs(os.path.join(tmp, os.path.dirname(rel)), exist_ok=True)
        shutil.copy(os.path.join(ROOT, rel), os.path.join(tmp, rel))
    for rel in LINKED:
        os.makedirs(os.path.join(tmp, os.path.dirname(rel)), exist_ok=True)
        os.symlink(os.path.join(ROOT, rel), os.path.join(tmp, rel))
    return str(tmp)


def test_generated_references_are_fresh():
    r = check(ROOT)
    assert r.returncode == 0, r.stderr


def test_the_pages_hold_every_object_and_message():
    sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
    import icd as the_icd
    db = the_icd.db()
    with open(os.path.join(ROOT, "docs/reference/icd.md"), encoding="utf-8") as f:
        icd = f.read()
    for m in db.messages:
        assert f"## 0x{m.frame_id:03X} {m.name}" in icd
    with open(os.path.join(ROOT, "docs/reference/object-dictionary.md"), encoding="utf-8") as f:
        od = f.read()
    assert "| 0x2200:1 | Pointing law | inertia x |" in od and "| 0x2F00:1 |" in od


def test_negative_control_changed_dictionary_default(tmp_path):
    root = copy_tree(tmp_path)
    assert check(root).returncode == 0
    p = os.path.join(root, "fsw/od/adcs_od.toml")
    with open(p, encoding="utf-8") as f:
        s = f.read()
    assert "default = 43516" in s
    with open(p, "w", encoding="utf-8") as f:
        f.write(s.replace("default = 43516", "default = 43517", 1))
    r = check(root)
    assert r.returncode == 1 and "object-dictionary.md is stale" in r.stderr


def test_negative_control_changed_dbc_signal(tmp_path):
    root = copy_tree(tmp_path)
    p = os.path.join(root, "fsw/icd/adcs.dbc")
    with open(p, encoding="utf-8") as f:
        s = f.read()
    assert '"nT"' in s
    with open(p, "w", encoding="utf-8") as f:
        f.write(s.replace('"nT"', '"uT"', 1))
    r = check(root)
    assert r.returncode == 1 and "icd.md is stale" in r.stderr


def test_scenario_keys_page_holds_every_parser_key():
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import docs_gen
    keys = docs_gen.scenario_keys(ROOT)
    assert len(keys) >= 40 and ("inertia_p_kgm2", "K_VEC3", "F_ALWAYS") in keys
    with open(os.path.join(ROOT, "docs/reference/scenario-keys.md"), encoding="utf-8") as f:
        page = f.read()
    for k, _, _ in keys:
        assert f"| `{k}` |" in page, k
    # every parser key has its meaning in the README's tables (none left blank)
    doc = docs_gen.scenario_doc(ROOT)
    assert [k for k, _, _ in keys if k not in doc] == []


def edit(root, rel, old, new):
    p = os.path.join(root, rel)
    with open(p, encoding="utf-8") as f:
        s = f.read()
    assert old in s, (rel, old)
    with open(p, "w", encoding="utf-8") as f:
        f.write(s.replace(old, new, 1))


def test_negative_control_key_added_to_the_parser(tmp_path):
    root = copy_tree(tmp_path)
    edit(root, "sim/scenario/scenario.c", '    [KEY_MASS] = {"mass_kg", K_NUM, F_ENV},\n',
         '    [KEY_MASS] = {"mass_kg", K_NUM, F_ENV},\n    [KEY_X] = {"new_key_m", K_NUM, F_ENV},\n')
    r = check(root)
    assert r.returncode == 1 and "scenario-keys.md is stale" in r.stderr


def test_negative_control_readme_describes_a_key_the_parser_lacks(tmp_path):
    root = copy_tree(tmp_path)
    edit(root, "sim/scenarios/README.md", "| `env_kp` |", "| `env_kp`, `env_ap` |")
    r = check(root)
    assert r.returncode == 1 and "parser does not know: env_ap" in r.stderr


def test_negative_control_changed_or_failing_help(tmp_path):
    root = copy_tree(tmp_path)
    edit(root, "docs/reference/programs.md", "  --per-stage", "  --per-step")
    r = check(root)
    assert r.returncode == 1 and "programs.md is stale" in r.stderr
    # a program without --help (a fake adcs-sim that fails it) is named, not rendered
    os.unlink(os.path.join(root, "build/host/bin"))
    os.makedirs(os.path.join(root, "build/host/bin"))
    for name in os.listdir(os.path.join(ROOT, "build/host/bin")):
        if name != "adcs-sim":
            os.symlink(os.path.join(ROOT, "build/host/bin", name), os.path.join(root, "build/host/bin", name))
    fake = os.path.join(root, "build/host/bin/adcs-sim")
    with open(fake, "w") as f:
        f.write("#!/bin/sh\necho 'adcs-sim: unknown option --help' >&2\nexit 1\n")
    os.chmod(fake, 0o755)
    r = check(root)
    assert r.returncode == 1 and "adcs-sim --help: exit 1" in r.stderr
