"""Verdicts as values: the outcomes of the proofs, written by the stages and compared by the
studies as members of an enumeration, never as sentences typed twice.

Each member's value is the words the artifacts have always carried (``cusps.json``'s
``complete``, ``completeness_rho1.csv``'s verdict, the studies' ``complete`` column), so the
files do not change; what changes is that a reader turns the words back into a member with
:meth:`Verdict.read`, which refuses words it does not know instead of comparing them false.

>>> RangeCompleteness.read("proved for every rho1 of the range").proved
True
>>> str(SliceCompleteness.of(proved=False))
'not proved'
>>> RangeCompleteness.read("proved mostly")
Traceback (most recent call last):
...
ValueError: 'proved mostly' is not a verdict of the range's completeness (one of: 'not proved', \
'proved except at the undecided rho1 listed', 'proved: cusps outside Q only at the listed rho1', \
'proved for every rho1 of the range', 'not checked')
"""
from __future__ import annotations

from enum import StrEnum

__all__ = ["Verdict", "SliceCompleteness", "RangeCompleteness"]


class Verdict(StrEnum):
    """A proof's outcome; its value is the text written in artifacts (a ``str`` itself, so a
    member is written, printed and compared with a table's column as its words)."""

    @classmethod
    def read(cls, text: str) -> "Verdict":
        """The member whose words are ``text`` (as read from an artifact)."""
        try:
            return cls(text)
        except ValueError:
            known = ", ".join(repr(v.value) for v in cls)
            raise ValueError(f"{text!r} is not a verdict of {SUBJECTS[cls.__name__]} (one of: {known})"
                             ) from None

    def __repr__(self) -> str:
        return repr(self.value)         # shown as the words it stands for (a str)

    @property
    def proved(self) -> bool:
        """True for the verdict that proves the whole claim."""
        return self is type(self).PROVED


class SliceCompleteness(Verdict):
    """Every cusp of a slice found (``cusps.json``'s ``complete``): each candidate point where
    three solutions could meet decided, :mod:`rpr3alg.steps.completeness`."""

    PROVED = "proved"
    NOT_PROVED = "not proved"

    @classmethod
    def of(cls, proved: bool) -> "SliceCompleteness":
        """The verdict of a proof that did (``proved``) or did not conclude."""
        return cls.PROVED if proved else cls.NOT_PROVED


class RangeCompleteness(Verdict):
    """No cusp outside ``Q`` for every ``rho1`` of a range (the ``completeness`` stage,
    :func:`rpr3alg.sweeps.completeness.range_verdict`)."""

    NOT_PROVED = "not proved"
    UNDECIDED_LISTED = "proved except at the undecided rho1 listed"
    OUTSIDE_Q_LISTED = "proved: cusps outside Q only at the listed rho1"
    PROVED = "proved for every rho1 of the range"
    NOT_CHECKED = "not checked"       # a sweep run without its completeness stage


# what each kind of verdict is about (an enumeration's body would make these members)
SUBJECTS = {"SliceCompleteness": "a slice's completeness",
            "RangeCompleteness": "the range's completeness"}
