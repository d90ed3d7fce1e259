"""Fanuc TP (``.LS``, R-30iA / R-30iB): the post (:mod:`.post`), the controller table
(:mod:`.dialects`), the one reader (:mod:`.reader`) and the file rules (:mod:`.files`)."""

from .post import LsPost

__all__ = ["LsPost"]
