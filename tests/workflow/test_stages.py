"""The stage registry holds together: every input is an output of a stage, every parameter has
a source the workflow can feed, every stage's run() takes exactly the registry's keywords, the
paths of different stages never collide, and every log is one per job."""
from __future__ import annotations

import inspect
import re

import pytest

from rpr3alg.workflow.stages import (RESULTS, STAGES, Rule, input_path, log_path, output_path,
                                     stage_runner)

from ..helpers import ROOT

def wing_rules(wing: str) -> str:
    """The rule file of a wing, where its parameters' source functions live."""
    return (ROOT / "rules" / f"{wing}.smk").read_text()


def _wildcards(pattern: str) -> set[str]:
    return set(re.findall(r"{(\w+)}", pattern))


@pytest.mark.parametrize("stage", sorted(STAGES))
def test_a_stage_reads_what_others_write_and_runs_with_its_keywords(stage):
    st = STAGES[stage]
    assert isinstance(st.rule, Rule) and st.rule.message
    outs = set()
    for name, spec in st.inputs.items():
        src, art = spec[:2]
        assert art in STAGES[src].outputs, (stage, name)
        assert input_path(stage, name) == output_path(src, art)
        if len(spec) == 2:                      # a single file: its wildcards are the job's
            outs |= _wildcards(output_path(src, art))
    job = set().union(*(_wildcards(p) for p in st.outputs.values()))
    assert outs <= job, (stage, outs - job)
    assert all(p.startswith(RESULTS + "/") for p in st.outputs.values())
    # run() takes every input, output and parameter by name, and nothing else required
    sig = inspect.signature(stage_runner(stage))
    required = {n for n, p in sig.parameters.items() if p.default is p.empty}
    assert required == set(st.inputs) | set(st.outputs) | set(st.params), stage


@pytest.mark.parametrize("stage", sorted(STAGES))
def test_every_parameter_has_a_source_the_workflow_defines(stage):
    st = STAGES[stage]
    for name, par in st.params.items():
        src = par.source
        assert src, (stage, name)
        if src == "wildcard":
            assert any(f"{{{name}}}" in p for p in st.outputs.values()), (stage, name)
        elif src.startswith("settings."):
            from rpr3alg.workflow.config import Settings
            first = src.split(".")[1]
            assert first in Settings.__dataclass_fields__, (stage, name, src)
        elif src != "geometry":
            text = wing_rules(st.wing)
            assert re.search(rf"^def {src}\(wc\):", text, re.M), (stage, name, src)
    for name, spec in st.inputs.items():
        if len(spec) == 3 and spec[2] != "batches":
            text = wing_rules(st.wing)
            assert re.search(rf"^def {spec[2]}\(wc\):", text, re.M), (stage, name)
        elif len(spec) == 3:
            assert "batches" in STAGES[spec[0]].params, (stage, name)


def test_no_two_stages_write_one_path_and_each_job_has_its_own_log():
    seen = {}
    for stage, st in STAGES.items():
        for name, p in st.outputs.items():
            assert p not in seen, (p, stage, seen.get(p))
            seen[p] = stage
        for kind in ("logs", "benchmarks"):
            # a job's wildcards all appear in its log's path: one log per job
            path = log_path(stage, kind)
            job = set().union(*(_wildcards(p) for p in st.outputs.values()))
            assert _wildcards(path) == job, (stage, kind, path)
    logs = [log_path(s) for s in STAGES]
    assert len(set(logs)) == len(logs)
