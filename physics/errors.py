"""Errors raised when the motion itself becomes singular."""

from __future__ import annotations

from typing import Any

__all__ = ["SingularMotion"]


class SingularMotion(ValueError):  # noqa: N818 - the public name the issue asks for
    """The motion runs into a singularity of the model at time ``t``.

    ``t`` is the time of the singularity (model time units), ``kind`` a short tag
    ("collapse" for lambda -> 0, "pole" for a fall into a pole). ``trajectory`` holds the
    requested samples before the singularity (a :class:`~physics.Trajectory`, possibly
    empty) so that a viewer can play the motion up to that time.
    """

    def __init__(self, message: str, t: float, kind: str, trajectory: Any = None) -> None:
        super().__init__(message)
        self.t = float(t)
        self.kind = kind
        self.trajectory = trajectory
