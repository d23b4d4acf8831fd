"""The repository stands alone: no file of it cites a document outside the repository (the team's
guidance files, a sibling checkout, the seeds the physics came from: the works are cited by
author, title and equation in REFERENCES.md) or the number of an issue in a tracker that a clone
does not hold, and every relative link of a Markdown file points to a file of the repository.
Each check has its negative control on injected text."""

import os
import re
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# What a clone does not hold: the team's guidance and the seed texts next to the checkout.
OUTSIDE = re.compile(r"(\.\./)+shared/|\bshared/(seeds|DESIGN|STYLE)|\b(DESIGN|STYLE)\.md\b"
                     r"|\b[0-9]{3}_[0-9a-f]{16}\.txt\b")
# "issue 12", "Issue 13's", "issues 10-12", "issue #21": a tracker a clone does not hold
ISSUE = re.compile(r"\b[Ii]ssues? ?#?[0-9]+")
LINK = re.compile(r"\]\(([^)\s#]+)(#[^)]*)?\)")


def tracked():
    out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True)
    return [p for p in out.stdout.decode().split("\0")
            if p and not p.startswith("tests/fuzz/corpus/") and os.path.isfile(os.path.join(ROOT, p))]


def outside_refs(text):
    return [m.group(0) for m in OUTSIDE.finditer(text)]


def issue_refs(text):
    return [m.group(0) for m in ISSUE.finditer(text)]


def broken_links(md_path, text):
    bad = []
    for m in LINK.finditer(text):
        target = m.group(1)
        if re.match(r"[a-z]+:", target):          # http:, https:, mailto:
            continue
        full = os.path.normpath(os.path.join(os.path.dirname(md_path), target))
        if not os.path.exists(full) or not full.startswith(ROOT + os.sep):
            bad.append(target)
    return bad


def read(p):
    with open(os.path.join(ROOT, p), "rb") as f:
        return f.read().decode("utf-8", errors="replace")


def test_no_reference_outside_the_repository():
    files = tracked()
    assert len(files) > 300, len(files)                   # the walk saw the tree
    hits = [(p, r) for p in files for r in outside_refs(read(p))]
    assert hits == [], hits[:20]


def test_no_issue_number_of_an_outside_tracker():
    me = os.path.relpath(os.path.abspath(__file__), ROOT)
    hits = [(p, r) for p in tracked() if p != me and not p.endswith((".json", ".eds", ".shc"))
            for r in issue_refs(read(p))]
    assert hits == [], hits[:20]


@pytest.mark.parametrize("text", ["(issue 12)", "Issue 13's probes", "issues 10-12"])
def test_negative_control_issue_number_is_caught(text):
    assert issue_refs(text)


def test_negative_control_no_issue_in_clean_text():
    assert issue_refs("the tissue 3 mm; reissue 2 sets; an issued 5") == []


def test_every_relative_markdown_link_resolves():
    mds = [p for p in tracked() if p.endswith(".md")]
    assert {"README.md", "ARCHITECTURE.md", "CONTRIBUTING.md", "REFERENCES.md"} <= set(mds)
    bad = [(p, t) for p in mds for t in broken_links(os.path.join(ROOT, p), read(p))]
    assert bad == [], bad


@pytest.mark.parametrize("text", [
    # (spelled in pieces, so that this file does not cite them itself)
    "see ../sha" "red/DES" "IGN.md", "as STY" "LE.md point 9 says", "DES" "IGN.md \"The CAN bus\"",
    "(sha" "red/se" "eds/000_122c356e0334" "1a18.txt)", "001_afb6ba124136cec0" ".txt eq. 6.146"])
def test_negative_control_outside_reference_is_caught(text):
    assert outside_refs(text)


def test_negative_control_clean_text_passes():
    assert outside_refs("Wisniewski eq. (3.32); CONTRIBUTING.md point 9; ARCHITECTURE.md") == []


def test_negative_control_broken_link_is_caught():
    md = os.path.join(ROOT, "README.md")
    assert broken_links(md, "[x](no/such/file.md)") == ["no/such/file.md"]
    assert broken_links(md, "[x](../outside.md)") == ["../outside.md"]
    assert broken_links(md, "[x](ARCHITECTURE.md#time-in-a-session) [y](https://example.org)") == []


README_WORDS_MAX = 1500


def words(text):
    """Words a reader reads: the figure blocks' generated tables count too, markup does not."""
    text = re.sub(r"<!--.*?-->", " ", text, flags=re.S)
    return len(re.findall(r"[A-Za-z0-9][A-Za-z0-9'.,;:()/%+-]*", text))


def test_front_page_is_short():
    n = words(read("README.md"))
    assert 300 < n <= README_WORDS_MAX, n


def test_negative_control_a_long_front_page_is_caught():
    assert words(read("README.md") + " word" * README_WORDS_MAX) > README_WORDS_MAX
    assert words("<!-- fig:x -->\n| a | b |\n|---|---|\n") == 2
