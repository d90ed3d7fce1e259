"""Yaskawa Motoman INFORM (NX100 .. YRC1000): the post (:mod:`.post`), the job's one reader
(:mod:`.reader`), the JBI validator and file rules (:mod:`.jbi`), the controller generations
(:mod:`.dialects`) and the RCONF encoding and its ambiguity (:mod:`.rconf`)."""

from .post import InformPost

__all__ = ["InformPost"]
