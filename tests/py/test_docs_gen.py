"""The generated references (docs/reference/, `make docs`, tools/docs_gen.py) are fresh: each page
equals what its source renders today. Negative controls: a changed default in the dictionary
description and a changed signal in the DBC each make the check name the stale page."""

import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GEN = os.path.join(ROOT, "tools", "docs_gen.py")
FILES = ["fsw/od/adcs_od.toml", "fsw/icd/adcs.dbc", "tools/od_gen.py", "tools/docs_gen.py",
         "tools/gen/stamp.py", "docs/reference/object-dictionary.md", "docs/reference/icd.md"]


def check(root):
    return subprocess.run([sys.executable, GEN, "--check", "--root", root],
                          capture_output=True, text=True)


def copy_tree(tmp):
    for rel in FILES:
        os.makedirs(os.path.join(tmp, os.path.dirname(rel)), exist_ok=True)
        shutil.copy(os.path.join(ROOT, rel), os.path.join(tmp, rel))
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
