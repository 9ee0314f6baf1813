# The maps wing (rpr3alg/maps/): what its rules take beyond the stage registry, functions of
# a job's wildcards named by the registry's Param.source and input expansions.


def curve_tolerance(wc):
    """The traced curves' largest gap, or auto (the slice's own scale)."""
    return SETTINGS.curve_tolerance or "auto"


def raster_settings(wc):
    """The mode rasters' settings as JSON."""
    return SETTINGS.modes_json()


TRAJECTORIES = {(t.geometry, t.rho1_text, t.cusp): t for t in SETTINGS.trajectories}


def trajectory_radius(wc):
    return str(TRAJECTORIES[(wc.geometry, wc.rho1, wc.cusp)].radius)


def trajectory_contrast(wc):
    return "true" if TRAJECTORIES[(wc.geometry, wc.rho1, wc.cusp)].contrast else "false"


CONNECT = {}     # (geometry, rho1 text) -> the slice's connect entries
for _c in SETTINGS.connect:
    CONNECT.setdefault((_c.geometry, _c.rho1_text), []).append(_c)


def connect_points(wc):
    """The connect entries of a slice as JSON text, for the shell."""
    return json.dumps([c.as_json() for c in CONNECT[(wc.geometry, wc.rho1)]], sort_keys=True)


def connect_limits(wc):
    """The distinct strokes of a slice's connect entries (JSON), for its aspects."""
    seen = []
    for c in CONNECT[(wc.geometry, wc.rho1)]:
        lim = c.as_json()["limits"]
        if lim is not None and lim not in seen:
            seen.append(lim)
    return json.dumps(seen)


def panel_slices(wc):
    """The slices of a geometry's panel (the files of its list inputs)."""
    return [{"rho1": canonical_decimal(r)} for r in SETTINGS.panels[wc.geometry]]


def panel_rho1(wc):
    return " ".join(canonical_decimal(r) for r in SETTINGS.panels[wc.geometry])


def panel_title(wc):
    return f"Singular curves and cusps of {wc.geometry} for increasing rho1"


def surface_range(wc):
    """The surface's rho1 grid: its geometry's sweep's range (rules/sweeps.smk) in 100 steps
    (at least the sweep's own step)."""
    s = SWEEPS[wc.geometry]
    step = max(s.step, (s.stop - s.start) / 100)
    return f"{s.start}:{s.stop}:{step}"
