# The studies wing (rpr3alg/studies/): what its rules take beyond the stage registry.


def included_geometries(wc):
    """The named geometries of the maximum-cusp study, as a JSON list for the shell."""
    names = SETTINGS.max_cusps.include if SETTINGS.max_cusps else ()
    return json.dumps([json.loads(SETTINGS.geometry_json(n)) for n in names], sort_keys=True)


def max_cusps_range(wc):
    return f"{SETTINGS.max_cusps.start}:{SETTINGS.max_cusps.stop}"


def record_geometries(wc):
    """The named start geometries of the record search, as a JSON list for the shell."""
    names = SETTINGS.record.include if SETTINGS.record else ()
    return json.dumps([json.loads(SETTINGS.geometry_json(n)) for n in names], sort_keys=True)


def record_range(wc):
    return f"{SETTINGS.record.start}:{SETTINGS.record.stop}"
