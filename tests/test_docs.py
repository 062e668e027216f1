"""The repository's documents hang together: every relative Markdown link resolves to a tracked
file (and, for ``#anchor`` links, to a heading of the target), every citation of a section or a
correction of docs/model.md names one that exists, and no tracked file points outside the
repository (a machine path, or the specification's source outside the repository)."""

import re
import subprocess
import urllib.parse
from pathlib import Path, PurePosixPath

import pytest

ROOT = Path(__file__).resolve().parents[1]
SPEC = "docs/model.md"
#: Byte strings no tracked file may contain: a machine path, and the file name of the
#: specification's source outside the repository (split, so that this file does not contain them).
FORBIDDEN = (b"/wor" b"k/", b"MODEL" b".md")
SCHEMES_NOT_CHECKED = ("http", "https", "mailto")


def tracked(*patterns: str) -> list[str]:
    out = subprocess.run(["git", "ls-files", "-z", "--", *patterns], cwd=ROOT, check=True,
                         capture_output=True).stdout
    return [p for p in out.decode().split("\0") if p]


def markdown_files() -> list[str]:
    # Fuzz corpora are inputs for the fuzzer, not documents.
    return [p for p in tracked("*.md") if not p.startswith("fuzz/corpus")]


_FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
_CODE_SPAN = re.compile(r"(`+)(?:(?!\1).)+?\1", re.S)
_INLINE_LINK = re.compile(
    r"!?\[((?:[^\[\]\\]|\\.|\[[^\[\]]*\])*)\]"  # [text], one level of nested brackets
    r"\(\s*(<[^>\n]*>|[^\s()]*(?:\([^\s()]*\)[^\s()]*)*)"  # (target
    r"(?:\s+(?:\"[^\"]*\"|'[^']*'|\([^)]*\)))?\s*\)"  # optional "title")
)
_REFERENCE_DEF = re.compile(r"^ {0,3}\[[^\]]+\]:\s*(<[^>\n]*>|\S+)", re.M)
_ATX = re.compile(r"^ {0,3}(#{1,6})(?:[ \t]+(.*?))?(?:[ \t]+#+)?[ \t]*$")
_SETEXT = re.compile(r"^ {0,3}(=+|-+)[ \t]*$")
_HTML_ID = re.compile(r"<a\s[^>]*\b(?:name|id)=\"([^\"]+)\"", re.I)


def _prose_lines(text: str) -> list[str]:
    """The lines outside fenced code blocks (code blocks as empty lines, so numbering holds)."""
    lines, fence = [], None
    for line in text.splitlines():
        m = _FENCE.match(line)
        if fence is None and m:
            fence = m.group(1)
            lines.append("")
        elif fence is not None:
            if line.strip().startswith(fence[0] * len(fence)) and not line.strip().strip(fence[0]):
                fence = None
            lines.append("")
        else:
            lines.append(line)
    return lines


def link_targets(text: str) -> list[str]:
    """The targets of the inline links, images and reference definitions in Markdown ``text``,
    outside code blocks and code spans."""
    prose = _CODE_SPAN.sub(lambda m: " " * len(m.group(0)), "\n".join(_prose_lines(text)))
    targets = [m.group(2) for m in _INLINE_LINK.finditer(prose)]
    targets += [m.group(1) for m in _REFERENCE_DEF.finditer(prose)]
    return [t[1:-1] if t.startswith("<") and t.endswith(">") else t for t in targets]


def slug(heading: str) -> str:
    """GitHub's anchor for a heading: the rendered text, lower case, without punctuation other
    than ``-`` and ``_``, spaces as ``-``."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link renders as its text
    text = re.sub(r"<[^>]+>", "", text).replace("`", "").replace("*", "")
    text = re.sub(r"[^\w\- ]", "", text.strip().lower())
    return text.replace(" ", "-")


def headings(text: str) -> list[str]:
    """The text of every ATX and setext heading of Markdown ``text``, in order."""
    found, previous = [], ""
    for line in _prose_lines(text):
        atx = _ATX.match(line)
        if atx:
            found.append(atx.group(2) or "")
        elif _SETEXT.match(line) and previous.strip() and not previous.lstrip().startswith(
                ("|", "-", "*", "+", ">")):
            found.append(previous.strip())
        previous = line
    return found


def anchors(text: str) -> set[str]:
    """Every anchor GitHub gives Markdown ``text``: heading slugs, repeats numbered ``-1``,
    ``-2``, ..., and explicit ``<a name>``/``<a id>``."""
    seen: dict[str, int] = {}
    result = set(_HTML_ID.findall(text))
    for h in headings(text):
        s = slug(h)
        n = seen.get(s, 0)
        seen[s] = n + 1
        result.add(s if n == 0 else f"{s}-{n}")
    return result


def resolve(source: str, path: str) -> str | None:
    """The repository path that the link ``path`` in the file ``source`` points to (a leading
    ``/`` is the repository's root, as on GitHub), or None if it leaves the repository."""
    base = PurePosixPath() if path.startswith("/") else PurePosixPath(source).parent
    parts: list[str] = []
    for part in (base / path.lstrip("/")).parts:
        if part == "..":
            if not parts:
                return None
            parts.pop()
        elif part != ".":
            parts.append(part)
    return "/".join(parts) or "."


def link_problems(source: str, text: str, files: set[str], read) -> list[str]:
    """Why each relative link of ``text`` (the file ``source`` of the repository) does not
    resolve, given the tracked ``files`` and ``read(path)`` for a tracked Markdown file."""
    directories = {str(p) for f in files for p in PurePosixPath(f).parents}
    problems = []
    for target in link_targets(text):
        scheme = re.match(r"([A-Za-z][A-Za-z0-9+.-]*):", target)
        if scheme:
            if scheme.group(1).lower() not in SCHEMES_NOT_CHECKED:
                problems.append(f"{source}: {target!r}: a scheme this check does not know")
            continue
        path, _, anchor = target.partition("#")
        resolved = resolve(source, urllib.parse.unquote(path)) if path else source
        if resolved is None:
            problems.append(f"{source}: {target!r} leaves the repository")
        elif resolved not in files and resolved not in directories:
            problems.append(f"{source}: {target!r}: no tracked file {resolved}")
        elif anchor and not resolved.endswith(".md"):
            problems.append(f"{source}: {target!r}: an anchor into a file that is not Markdown")
        elif anchor and urllib.parse.unquote(anchor) not in anchors(read(resolved)):
            problems.append(f"{source}: {target!r}: {resolved} has no heading #{anchor}")
    return problems


def _read(path: str) -> str:
    return (ROOT / path).read_text(encoding="utf-8")


@pytest.mark.parametrize("source", markdown_files())
def test_relative_links_resolve(source):
    files = set(tracked())
    assert not link_problems(source, _read(source), files, _read)


def test_the_documents_link_to_each_other():
    """The walk sees the documents and their links (an empty walk would pass the test above)."""
    sources = markdown_files()
    assert {"README.md", SPEC} <= set(sources)
    assert any(t.startswith(SPEC) for t in link_targets(_read("README.md")))


def test_link_check_catches_broken_links():
    files = {"README.md", "docs/a.md", "docs/b.png"}
    pages = {"README.md": "# Top\n\n## Two words: here\n", "docs/a.md": "# A\n## A\n"}
    text = "\n".join([
        "[ok](docs/a.md) [ok](docs/a.md#a-1) ![ok](docs/b.png) [ok](#two-words-here)",
        "[ok](https://example.org/nothing) [ok](docs/) `[code](missing.md)`",
        "[broken](docs/missing.md) [broken](#nowhere) [broken](docs/a.md#a-2)",
        "[broken](../outside.md) [broken](docs/b.png#x) [broken, across",
        "lines](nothing.md)",
        "```",
        "[in a code block](missing-too.md)",
        "```",
    ])
    problems = link_problems("README.md", text, files, pages.__getitem__)
    assert len(problems) == 6, problems
    for target in ("docs/missing.md", "#nowhere", "docs/a.md#a-2", "../outside.md",
                   "docs/b.png#x", "nothing.md"):
        assert any(repr(target) in p for p in problems), (target, problems)


@pytest.mark.parametrize("heading, anchor", [
    ("Plant (eq. 1)", "plant-eq-1"),
    ("Controller: FTSMC (eq. 7 and 9)", "controller-ftsmc-eq-7-and-9"),
    ("The hot paths ahead of the guard (2026-12-16, commits cfe01ec to 5f9d6a6)",
     "the-hot-paths-ahead-of-the-guard-2026-12-16-commits-cfe01ec-to-5f9d6a6"),
    ("Memory (`fmu/bench/tests/allocations.rs`, counting)",
     "memory-fmubenchtestsallocationsrs-counting"),
    ("fmpy 0.3.32 FMU2Slave loop", "fmpy-0332-fmu2slave-loop"),
    ("Per call (criterion: median [95% CI of the median], MAD)",
     "per-call-criterion-median-95-ci-of-the-median-mad"),
])
def test_slug_is_githubs(heading, anchor):
    assert slug(heading) == anchor


def _spec_sections() -> tuple[list[str], int]:
    """docs/model.md's headings and the number of its corrections (the numbered list under
    "Corrections to the paper")."""
    text = _read(SPEC)
    section = text.split("## Corrections to the paper", 1)[1].split("\n## ", 1)[0]
    return headings(text), len(re.findall(r"^\d+\. ", section, re.M))


_SECTION_CITATION = re.compile(
    r"docs/model\.md(?:'s)?,?\s+(?:section\s+)?\(?(?:\"([^\"\n]+)\"|'([^'\n]+)')")
_CORRECTION_CITATION = re.compile(r"docs/model\.md,?\s+corrections?\s+(\d+)")


def test_citations_of_the_specification_exist():
    """A citation such as docs/model.md "Co-simulation semantics" names the start of one of its
    headings; docs/model.md correction N names one of its numbered corrections."""
    names, corrections = _spec_sections()
    assert corrections == 7
    cited_sections = cited_corrections = 0
    for path in tracked():
        data = (ROOT / path).read_bytes()
        if b"docs/model.md" not in data or b"\0" in data:
            continue
        text = " ".join(data.decode("utf-8").split())  # citations may wrap across lines
        for m in _SECTION_CITATION.finditer(text):
            name = m.group(1) or m.group(2)
            cited_sections += 1
            assert any(h == name or re.match(re.escape(name) + r"[ :(]", h) for h in names), (
                f"{path} cites docs/model.md section {name!r}; its headings are {names}")
        for m in _CORRECTION_CITATION.finditer(text):
            cited_corrections += 1
            assert 1 <= int(m.group(1)) <= corrections, f"{path} cites {m.group(0)!r}"
    assert cited_sections and cited_corrections


def test_no_tracked_file_points_outside_the_repository():
    offenders = []
    for path in tracked():
        data = (ROOT / path).read_bytes()
        if b"\0" in data:  # binary files (images, fuzz inputs) are not text
            continue
        offenders += [f"{path}: {s.decode()}" for s in FORBIDDEN if s in data]
    assert not offenders
