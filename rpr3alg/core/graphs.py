"""Two small graph routines the maps share: the root of an element in a union-find forest
(the raster's regions, the subdivision's regions and pieces), and a path read back from the
predecessors a search recorded (the planner's searches)."""
from __future__ import annotations

from typing import Hashable


def union_root(parent: list[int], x: int) -> int:
    """The root of ``x`` in the union-find forest ``parent`` (``parent[r] == r`` at a root),
    the path from ``x`` compressed on the way.

    >>> parent = [0, 0, 1, 3]
    >>> union_root(parent, 2), parent
    (0, [0, 0, 0, 3])
    """
    root = x
    while parent[root] != root:
        root = parent[root]
    while parent[x] != root:
        parent[x], x = root, parent[x]
    return root


def path_to(prev: dict, goal: Hashable) -> list | None:
    """The path from the search's start to ``goal``, read back from ``prev`` (each reached
    node's predecessor, ``None`` at the start); None when ``goal`` was not reached.

    >>> path_to({"a": None, "b": "a", "c": "b"}, "c"), path_to({"a": None}, "z")
    (['a', 'b', 'c'], None)
    """
    if goal not in prev:
        return None
    chain = [goal]
    while prev[chain[-1]] is not None:
        chain.append(prev[chain[-1]])
    return chain[::-1]
