"""rpr3alg: exact singularity and cusp analysis of planar 3-RPR parallel manipulators.

An implementation of Zein, Wenger and Chablat, *Singular curves in the joint space and cusp
points of 3-RPR parallel manipulators*, as a computer-algebra pipeline: derive the polynomials
(``derive``), eliminate ``tan(alpha/2)`` (``resultant``), factor out ``Q`` (``factor``), isolate
its real roots (``roots``), back-substitute for ``alpha`` (``backsub``) and keep the couples that
are triple direct-kinematic solutions (``cusps``).
"""
import os

# sympy picks its ground types at import; pin them so printed forms do not depend on whether
# python-flint happens to be installed (it is: sympy would otherwise switch to flint types).
os.environ.setdefault("SYMPY_GROUND_TYPES", "python")

__version__ = "0.1.0"


def __getattr__(name: str):
    """``rpr3alg.Manipulator`` (the notebook API, :mod:`rpr3alg.notebook`), loaded when first
    used so that ``import rpr3alg`` stays light for the stage commands."""
    if name in ("Manipulator", "Slice"):
        from . import notebook
        return getattr(notebook, name)
    raise AttributeError(f"module 'rpr3alg' has no attribute {name!r}")
