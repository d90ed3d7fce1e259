"""``olpsim place``: where the robot should stand, from a region of candidates (docs/place.md).

A driver like :mod:`olpsim.pipeline` and :mod:`olpsim.repair`: stage 1 solves every candidate
against every target with the batch IK (:mod:`.reach`), stage 2 verifies the best of them fully
(:func:`olpsim.pipeline.check`) on an engine, local processes or Ray actors (:mod:`.engine`), and
the best placement is written as a cell (:mod:`.write`). Ray is the optional extra ``ray``.
"""

from __future__ import annotations

from .region import Candidate, Region, candidates, parse_region
from .run import OBJECTIVES, PlaceResult, Ranked, place

__all__ = ["OBJECTIVES", "Candidate", "PlaceResult", "Ranked", "Region", "candidates", "parse_region", "place"]
