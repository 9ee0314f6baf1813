"""The union-find root and the path read back, against a plain search of the same graph."""
import random

import pytest

from rpr3alg.core.graphs import path_to, union_root


@pytest.mark.parametrize("seed", range(5))
def test_union_roots_are_the_connected_components(seed):
    rng = random.Random(seed)
    n = 60
    edges = [(rng.randrange(n), rng.randrange(n)) for _ in range(45)]
    parent = list(range(n))
    for a, b in edges:
        ra, rb = union_root(parent, a), union_root(parent, b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    # a second route: components by a depth-first search
    adj = {k: set() for k in range(n)}
    for a, b in edges:
        adj[a].add(b), adj[b].add(a)
    seen, component = set(), {}
    for s in range(n):
        if s in seen:
            continue
        stack, members = [s], []
        seen.add(s)
        while stack:
            k = stack.pop()
            members.append(k)
            for nb in adj[k] - seen:
                seen.add(nb), stack.append(nb)
        for k in members:
            component[k] = s
    for a in range(n):
        for b in range(n):
            assert (union_root(parent, a) == union_root(parent, b)) == \
                (component[a] == component[b])


def test_path_to_follows_the_predecessors_and_says_when_unreached():
    prev = {0: None, 1: 0, 2: 1, 5: 2, 9: 0}
    assert path_to(prev, 5) == [0, 1, 2, 5] and path_to(prev, 0) == [0]
    assert path_to(prev, 7) is None
