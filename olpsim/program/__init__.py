"""Existing controller programs, verified against the cell (``olpsim verify CELL --program FILE``).

Each language's one reader lives beside its post (:meth:`olpsim.codegen.base.PostProcessor.read_program`,
the reader ``emit``'s read-back uses too) and makes the neutral
:class:`~olpsim.codegen.model.ProgramFile`, every step with its file and line; :func:`read_program`
finds the post by the file's extension (any registered post's :attr:`~olpsim.codegen.base.PostProcessor.reads`).
:mod:`.build` maps the program onto the cell as the IR the IK stage and verification take;
:mod:`.configs` holds the moves to the configuration the program states and puts the file and
line on every finding. :func:`olpsim.pipeline.verify_program` runs them with the stages as they
are. What each reader takes: docs/verify_program.md. The plan stage and the posts never import
this package.
"""

from __future__ import annotations

from pathlib import Path

from ..codegen.model import DEFAULT_READ, ProgramFile, ProgramReadError, ReadOptions, Where

__all__ = ["ProgramFile", "ProgramReadError", "ReadOptions", "Where", "language_of", "read_program"]


def _readers() -> dict[str, tuple[str, ...]]:
    """Language -> the file extensions its post's reader takes."""
    from ..codegen import languages, post_for

    return {lang: post_for(lang).reads for lang in languages() if post_for(lang).reads}


def language_of(path: str | Path, lang: str | None = None) -> str:
    """The language of a program file: ``lang`` when given, else by its extension."""
    readers = _readers()
    if lang is not None:
        if lang not in readers:
            raise ProgramReadError(f"--lang {lang}: olpsim reads {', '.join(sorted(readers))} programs")
        return lang
    ext = Path(path).suffix.lower()
    for name, exts in readers.items():
        if ext in exts:
            return name
    known = "; ".join(f"{k}: {' '.join(v)}" for k, v in readers.items())
    raise ProgramReadError(f"{Path(path).name}: the extension {ext or '(none)'} names no language olpsim reads "
                           f"({known}); give --lang")


def read_program(path: str | Path, lang: str | None = None, options: ReadOptions = DEFAULT_READ) -> ProgramFile:
    """The program at ``path``, read by its language's post (with the files that make it one
    program: a KRL ``.src`` with its ``.dat``)."""
    from ..codegen import post_for

    post = post_for(language_of(path, lang))
    files = post.program_files(Path(path))
    return post.read_program({p.name: _text(p) for p in files}, options)


def _text(path: Path) -> str:
    try:
        data = path.read_bytes()
    except OSError as e:
        raise ProgramReadError(f"{path}: cannot be read ({e.strerror or e})") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")  # controllers save in their code page; only ASCII matters to the reader
