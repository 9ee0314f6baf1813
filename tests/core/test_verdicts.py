"""Verdicts are values: the words the artifacts carry, read back into members, compared as
members by the studies."""
import pandas as pd
import pytest

from rpr3alg.core.verdicts import RangeCompleteness, SliceCompleteness
from rpr3alg.studies.max_cusps import complete_by_proof
from rpr3alg.sweeps.completeness import range_verdict


def test_the_words_of_the_artifacts_are_unchanged():
    # the texts that results folders written before the verdicts were values hold
    assert [v.value for v in SliceCompleteness] == ["proved", "not proved"]
    assert [v.value for v in RangeCompleteness] == [
        "not proved", "proved except at the undecided rho1 listed",
        "proved: cusps outside Q only at the listed rho1", "proved for every rho1 of the range",
        "not checked"]


def test_read_gives_back_the_member_and_refuses_other_words():
    for kind in (SliceCompleteness, RangeCompleteness):
        for v in kind:
            assert kind.read(str(v)) is v and f"{v}" == v.value
    with pytest.raises(ValueError, match="not a verdict of a slice's completeness"):
        SliceCompleteness.read("proved for every rho1 of the range")
    with pytest.raises(ValueError, match="'Proved' is not a verdict"):
        RangeCompleteness.read("Proved")


def test_only_the_full_claim_is_proved():
    assert [v for v in RangeCompleteness if v.proved] == [RangeCompleteness.PROVED]
    assert SliceCompleteness.of(True).proved and not SliceCompleteness.of(False).proved


def _table(*rows):
    return pd.DataFrame(rows, columns=["rho1", "decided", "cusps_outside_Q"], dtype=str)


@pytest.mark.parametrize("rows, verdict", [
    ([], RangeCompleteness.PROVED),
    ([("1.5", "yes", "0")], RangeCompleteness.PROVED),
    ([("1.5", "yes", "2")], RangeCompleteness.OUTSIDE_Q_LISTED),
    ([("1.5", "no", "0"), ("2", "yes", "1")], RangeCompleteness.UNDECIDED_LISTED),
    ([("every", "no", "0")], RangeCompleteness.NOT_PROVED),
])
def test_range_verdict_of_each_kind_of_table(rows, verdict):
    assert range_verdict(_table(*rows)) is verdict


def test_a_study_compares_the_words_read_from_its_batches():
    # the batches' CSV columns are plain text: the comparison is with the member's words
    frame = pd.DataFrame({"complete": ["proved for every rho1 of the range", "not proved",
                                       "proved except at the undecided rho1 listed"]})
    assert complete_by_proof(frame).tolist() == [True, False, False]
