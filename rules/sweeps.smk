# The sweeps wing (rpr3alg/sweeps/): what its rules take beyond the stage registry, functions
# of a job's wildcards named by Param.source.

SWEEPS = {s.geometry: s for s in SETTINGS.sweeps}
# the range of the completeness proof of a geometry: its sweep's, or its completeness entry's
PROOF_RANGES = {**{s.geometry: s for s in SETTINGS.sweeps},
                **{c.geometry: c for c in SETTINGS.completeness}}


def sweep_range(wc):
    """A sweep's range as exact text ``from:to:step``."""
    s = SWEEPS[wc.geometry]
    return f"{s.start}:{s.stop}:{s.step}"


def sweep_interval(wc):
    """A sweep's range as exact text ``from:to`` (its critical values)."""
    s = SWEEPS[wc.geometry]
    return f"{s.start}:{s.stop}"


def sweep_digits(wc):
    return SWEEPS[wc.geometry].digits


def proof_interval(wc):
    """The range of the completeness proof of a geometry, ``from:to``."""
    p = PROOF_RANGES[wc.geometry]
    return f"{p.start}:{p.stop}"


def proof_digits(wc):
    return PROOF_RANGES[wc.geometry].digits
