"""Verification: the solved program timed like a controller, every sample checked, a MuJoCo replay.

``olpsim.verify(solved, cell, spec=None, replay=None)`` is :func:`olpsim.pipeline.verify`; this
package's modules (:mod:`.run`, :mod:`.report`, ...) are ``olpsim.verify``'s attributes
(:mod:`olpsim`). Importing the package imports nothing heavy; its modules import their libraries.
"""
