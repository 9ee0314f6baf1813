# The design wing (rpr3alg/design/): what its rules take beyond the stage registry.

JOINT_LIMITS = {}     # geometry -> its joint_limits entries, in the config's order
for _j in SETTINGS.joint_limits:
    JOINT_LIMITS.setdefault(_j.geometry, []).append(_j)


def joint_limits_entries(wc):
    """A geometry's joint_limits entries as JSON text, for the shell."""
    return json.dumps([j.as_json() for j in JOINT_LIMITS[wc.geometry]], sort_keys=True)


DESIGN_MAPS = {d.name: d for d in SETTINGS.design_maps}


wildcard_constraints:
    design="|".join(sorted(DESIGN_MAPS)) or "(?!)",


def design_map_entry(wc):
    """A design map as JSON text (its base geometry and axes as exact text), for the shell."""
    return json.dumps(DESIGN_MAPS[wc.design].map.as_json(), sort_keys=True)


def design_map_batches(wc):
    return DESIGN_MAPS[wc.design].batches
