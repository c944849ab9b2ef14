"""Every field a solver allocates is made before its first kernel runs, so all live in Taichi's first SNode tree:
a field made after a kernel launch goes into a tree of its own, and pair loops reading one ran 1.6x slower."""

import pytest

from taichi_sph.case import load as load_case
from taichi_sph.fields import reachable_fields
from taichi_sph.runner import make_solver

from conftest import CASES


# between them every feature that allocates fields: walls (no-slip), wall repulsion, the crossing check, Antuono
# diffusion (dam break); MG + bulk viscosity (acoustic decay); shifting (Taylor-Green)
@pytest.mark.parametrize(
    "case, overrides",
    [
        ("dam_break", ["params.a_over_dx=8"]),
        ("acoustic_decay", []),
        ("taylor_green", ["params.nx=16", "shifting.type=sun2017"]),
    ],
)
def test_solver_fields_share_the_first_snode_tree(case, overrides):
    _, solver = make_solver(load_case(CASES / f"{case}.yaml", overrides))
    trees = {name: field.snode.ptr.get_snode_tree_id() for name, field in reachable_fields(solver)}
    assert len(trees) > 15
    assert {name for name, tree in trees.items() if tree != 0} == set()
