# The design wing (rpr3alg/design/): what its rules take beyond the stage registry.

JOINT_LIMITS = {}     # geometry -> its joint_limits entries, in the config's order
for _j in SETTINGS.joint_limits:
    JOINT_LIMITS.setdefault(_j.geometry, []).append(_j)


def joint_limits_entries(wc):
    """A geometry's joint_limits entries as JSON text, for the shell."""
    return json.dumps([j.as_json() for j in JOINT_LIMITS[wc.geometry]], sort_keys=True)
