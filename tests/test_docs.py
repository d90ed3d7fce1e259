"""Citations inside the repository resolve inside the repository.

Code comments, docstrings, the robot READMEs and the docs cite facts as ``docs/X.md §N``. A clone
of the repository must hold what they cite: no citation of files beside the checkout (``shared/``),
no ``.md`` file that does not exist, no section number that the cited file does not have.
"""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"

pytestmark = pytest.mark.skipif(not (ROOT / "pyproject.toml").is_file(), reason="needs the source tree")


def _scanned() -> list[Path]:
    """The files whose citations a reader of the repository follows."""
    files = sorted((ROOT / "olpsim").rglob("*.py"))
    files += sorted(p for p in (ROOT / "robots").rglob("*") if p.suffix in (".md", ".toml"))
    files += sorted(DOCS.glob("*.md"))
    files.append(ROOT / "README.md")
    return files


FILES = _scanned()

_SHARED = re.compile(r"(?<![\w])shared/")
# a path or bare file name ending in .md: "docs/kinematics.md", "README.md", "../x.md" (not an
# other repository's file, "owner/repo:path/X.md")
_MD = re.compile(r"(?<![\w./:-])((?:\.\.?/)?(?:[\w-]+/)*[\w-]+\.md)\b")
# "docs/X.md" [``] "§1.2", "§2.1-2.2", "§3.4, §4.4" ... (a list of sections belongs to the file before it)
_CITE = re.compile(r"docs/([\w-]+\.md)`*((?:(?:\s*,\s*|\s+and\s+|\s+)§\s*\d+(?:\.\d+)*(?:\s*-\s*\d+(?:\.\d+)*)?)+)")
_SECTION = re.compile(r"(\d+(?:\.\d+)*)")
_HEADING = re.compile(r"^#{1,6}\s+(\d+(?:\.\d+)*)\.?\s", re.M)
# a module of olpsim cited by its path: "olpsim/verify/linear_ends.py"
_MODULE = re.compile(r"(?<![\w./-])(olpsim/(?:[\w]+/)*[\w]+\.py)\b")
# markdown links inside docs/: [text](file.md#anchor)
_LINK = re.compile(r"\]\(([\w./-]*\.md)(?:#([\w-]+))?\)")


def _rel(p: Path) -> str:
    return str(p.relative_to(ROOT))


def _sections(md: Path) -> set[str]:
    return set(_HEADING.findall(md.read_text(encoding="utf-8")))


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    s = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return s.replace(" ", "-")


def _anchors(md: Path) -> set[str]:
    return {_slug(h) for h in re.findall(r"^#{1,6}\s+(.+?)\s*$", md.read_text(encoding="utf-8"), re.M)}


def _resolves(name: str, citing: Path) -> bool:
    return any((base / name).is_file() for base in (ROOT, citing.parent, DOCS))


def test_the_scanned_set_is_not_empty():
    names = {_rel(p) for p in FILES}
    assert {"olpsim/conventions.py", "robots/abb_irb120/README.md", "docs/conventions.md", "README.md"} <= names


@pytest.mark.parametrize("path", FILES, ids=_rel)
def test_nothing_cites_files_beside_the_checkout(path):
    text = path.read_text(encoding="utf-8")
    hits = [f"line {text.count(chr(10), 0, m.start()) + 1}" for m in _SHARED.finditer(text)]
    assert not hits, f"{_rel(path)} cites shared/ (not in a clone; cite docs/ instead) at {', '.join(hits)}"


@pytest.mark.parametrize("path", FILES, ids=_rel)
def test_every_cited_md_file_exists(path):
    text = path.read_text(encoding="utf-8")
    missing = sorted({m.group(1) for m in _MD.finditer(text) if not _resolves(m.group(1), path)})
    assert not missing, f"{_rel(path)} cites {missing}, which the repository does not hold"


@pytest.mark.parametrize("path", FILES, ids=_rel)
def test_every_cited_module_exists(path):
    text = path.read_text(encoding="utf-8")
    missing = sorted({m.group(1) for m in _MODULE.finditer(text) if not (ROOT / m.group(1)).is_file()})
    assert not missing, f"{_rel(path)} cites {missing}, which the repository does not hold"


def test_module_citations_are_found_at_all():
    """The module check is not vacuous: the docs and README cite modules by their paths."""
    cited = {m.group(1) for p in FILES for m in _MODULE.finditer(p.read_text(encoding="utf-8"))}
    assert {"olpsim/conventions.py", "olpsim/pipeline.py", "olpsim/verify/linear_ends.py"} <= cited
    assert _MODULE.findall("see olpsim/codegen/rapid.py, not xolpsim/a.py") == ["olpsim/codegen/rapid.py"]


@pytest.mark.parametrize("path", FILES, ids=_rel)
def test_every_cited_docs_section_exists(path):
    text = path.read_text(encoding="utf-8")
    bad = []
    for m in _CITE.finditer(text):
        md = DOCS / m.group(1)
        if not md.is_file():
            bad.append(f"docs/{m.group(1)} (no such file)")
            continue
        have = _sections(md)
        bad += [f"docs/{m.group(1)} §{n}" for n in _SECTION.findall(m.group(2)) if n not in have]
    assert not bad, f"{_rel(path)} cites sections that do not exist: {bad}"


def test_citations_are_found_at_all():
    """The section check is not vacuous: the code does cite docs/ sections."""
    cites = [m for p in FILES for m in _CITE.finditer(p.read_text(encoding="utf-8"))]
    files = {m.group(1) for m in cites}
    assert {"conventions.md", "kinematics.md", "cad-step.md"} <= files
    assert len(cites) >= 20


@pytest.mark.parametrize("path", sorted(DOCS.glob("*.md")), ids=_rel)
def test_links_between_docs_resolve(path):
    bad = []
    for m in _LINK.finditer(path.read_text(encoding="utf-8")):
        target = (path.parent / m.group(1)).resolve()
        if not target.is_file():
            bad.append(m.group(0))
        elif m.group(2) and m.group(2) not in _anchors(target):
            bad.append(m.group(0))
    assert not bad, f"{_rel(path)}: broken links {bad}"


def test_every_doc_is_cited_or_linked():
    """A page of docs/ that nothing points to is either dead or a sign of a wrong citation."""
    text = "\n".join(p.read_text(encoding="utf-8") for p in FILES)
    for md in DOCS.glob("*.md"):
        assert f"docs/{md.name}" in text or f"({md.name}" in text, f"nothing cites docs/{md.name}"
