"""Replace one '## ' section of bench/RESULTS.md, leaving the others as they are."""

from pathlib import Path


def write_section(path: Path, heading: str, text: str) -> None:
    old = path.read_text(encoding="utf-8") if path.exists() else "# Benchmark results\n"
    parts, cur = [], []
    for line in old.splitlines(keepends=True):
        if line.startswith("## ") and cur:
            parts.append("".join(cur))
            cur = []
        cur.append(line)
    if cur:
        parts.append("".join(cur))
    body = text.rstrip("\n") + "\n\n"
    for i, p in enumerate(parts):
        if p.startswith(heading):
            parts[i] = body
            break
    else:
        parts.append(("\n" if parts and not parts[-1].endswith("\n\n") else "") + body)
    path.write_text("".join(parts), encoding="utf-8")


def publish(heading: str, text: str, write: bool) -> None:
    """Print a bench script's section and, with ``write``, put it into bench/RESULTS.md."""
    print(text)
    if write:
        write_section(Path(__file__).resolve().parent / "RESULTS.md", heading, text)
