"""Provenance: the sources a stage's code hash covers follow its imports."""
from rpr3alg.workflow.provenance import source_hash, stage_sources


def test_stage_sources_follow_imports():
    assert "core/balls.py" in stage_sources("steps.roots")
    assert "steps/derive.py" not in stage_sources("steps.roots")
    assert source_hash("steps.roots") != source_hash("steps.factor")
