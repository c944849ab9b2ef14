"""The cell-list search finds exactly the brute-force O(N^2) neighbour sets, 2-D and 3-D, with periodic axes."""

import numpy as np
import pytest
import taichi as ti

from taichi_sph.kernels import SmoothingKernel
from taichi_sph.neighbors import CellGrid, everywhere

MAX_NEIGHBORS = 256


@ti.data_oriented
class NeighborLister:
    """Every particle's neighbours, through ``for_each_neighbor`` with one body ("plain"), a body per kind of
    neighbour ("by_kind") or a fluid body alone ("fluid"), or through ``for_each_neighbor_buffered`` ("buffered":
    the scan keeps the indices and the bodies run after); ``seen`` is the kind of the body that saw each neighbour
    (0 fluid, 1 wall; plain: 0); "listed": through the lists the last buffered traversal kept."""

    def __init__(self, grid: CellGrid, pos, mode: str = "plain"):
        self.grid, self.pos, self.mode = grid, pos, mode
        self.count = ti.field(ti.i32, grid.n)
        self.ids = ti.field(ti.i32, (grid.n, MAX_NEIGHBORS))
        self.seen = ti.field(ti.i32, (grid.n, MAX_NEIGHBORS))

    @ti.func
    def _record(self, i, j, dr, r, acc: ti.template()):
        self.ids[i, acc] = j
        acc += 1

    @ti.func
    def _record_wall(self, i, j, dr, r, acc: ti.template()):
        self.seen[i, acc] = 1
        self._record(i, j, dr, r, acc)

    @ti.kernel
    def build(self):
        self.grid.build(self.pos)

    @ti.kernel
    def list_all(self):
        for i in self.pos:
            acc = 0
            if ti.static(self.mode == "buffered"):
                self.grid.for_each_neighbor_buffered(i, self.pos, (self._record, self._record_wall), acc)
            elif ti.static(self.mode == "listed"):
                self.grid.for_each_neighbor_listed(i, self.pos, (self._record, self._record_wall), acc)
            elif ti.static(self.mode == "by_kind"):
                self.grid.for_each_neighbor(i, self.pos, (self._record, self._record_wall), acc)
            elif ti.static(self.mode == "fluid"):
                self.grid.for_each_neighbor(i, self.pos, (self._record, None), acc)
            else:
                self.grid.for_each_neighbor(i, self.pos, self._record, acc)
            self.count[i] = acc


def cell_list_neighbors(
    x, lo, hi, periodic, support, skin=0.0, moved=None, buffer_spacing=0.0, kinds=None, mode="plain"
):
    """Neighbour sets from the cell lists of x, searched at the positions ``moved`` (default x), through the
    lister's ``mode``; with ``kinds`` (0 fluid, 1 wall per particle) the grid lists the kinds apart, and each
    neighbour must have been seen by the body of its kind (plain: by the one body)."""
    n, dim = x.shape
    pos = ti.Vector.field(dim, ti.f64, n)
    pos.from_numpy(x)
    kind = None
    if kinds is not None:
        kind = ti.field(ti.i8, n)
        kind.from_numpy(kinds.astype(np.int8))
    grid = CellGrid(n, dim, lo, hi, periodic, support, skin, buffer_spacing, ti.f64, kind)
    lister = NeighborLister(grid, pos, mode)
    lister.build()
    order = grid.order.to_numpy()
    assert sorted(order) == list(range(n))  # a permutation
    pos.from_numpy((x if moved is None else moved)[order])
    lister.list_all()
    return recorded_sets(lister, order, None if mode == "plain" else kinds), order, grid


def recorded_sets(lister, order, kinds=None):
    """The sets a lister recorded, in the particles' first numbering (``order``: new index -> old); with ``kinds``,
    each neighbour must have been seen by the body of its kind."""
    count, ids, seen = lister.count.to_numpy(), lister.ids.to_numpy(), lister.seen.to_numpy()
    sets = [None] * len(order)
    for new in range(len(order)):
        sets[order[new]] = {int(order[j]) for j in ids[new, : count[new]]}
        if kinds is not None:
            assert np.array_equal(seen[new, : count[new]], kinds[order[ids[new, : count[new]]]])
    return sets


def brute_force(x, lo, hi, periodic, support):
    length = np.asarray(hi) - np.asarray(lo)
    dr = x[:, None, :] - x[None, :, :]
    for d, p in enumerate(periodic):
        if p:
            dr[..., d] -= length[d] * np.round(dr[..., d] / length[d])
    r = np.linalg.norm(dr, axis=-1)
    np.fill_diagonal(r, np.inf)
    return [set(np.nonzero(row < support)[0].tolist()) for row in r]


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("periodic", ["none", "one", "all"])
@pytest.mark.parametrize("width", [1.0, 0.33])  # 0.33: 2.5 supports, the narrowest periodic box (5 cells)
def test_cell_list_equals_brute_force(taichi_cpu, dim, periodic, width):
    rng = np.random.default_rng(7 + dim)
    n = 900 if dim == 2 else 1500
    lo, hi = np.zeros(dim), np.array([width, 0.8, 0.6][:dim])
    flags = {"none": [False] * dim, "one": [True] + [False] * (dim - 1), "all": [True] * dim}[periodic]
    support = 0.13
    x = lo + rng.random((n, dim)) * (hi - lo)
    found, _, _ = cell_list_neighbors(x, lo, hi, flags, support)
    expected = brute_force(x, lo, hi, flags, support)
    assert found == expected
    assert sum(map(len, expected)) > 10 * n  # the test sees many pairs, across periodic sides too


def test_sort_groups_cells_and_is_deterministic(taichi_cpu):
    rng = np.random.default_rng(3)
    x = rng.random((500, 2))
    _, order_a, grid = cell_list_neighbors(x, [0, 0], [1, 1], [False, False], 0.1)
    cells = grid.cell_of.to_numpy()[order_a]
    assert np.all(np.diff(cells) >= 0)  # sorted by cell
    _, order_b, _ = cell_list_neighbors(x, [0, 0], [1, 1], [False, False], 0.1)
    assert np.array_equal(order_a, order_b)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("periodic", ["x", "all"])
def test_lists_hold_after_moves_within_the_margin(taichi_cpu, dim, periodic):
    # the density pass at x^(n+1/2) searches the lists of x^n: a particle that moved up to the margin since the
    # sort is still found by every neighbour within the support (moves of 3 margins lose pairs). The moved
    # positions are not wrapped: on a periodic axis a particle may lie up to the margin outside the box.
    rng = np.random.default_rng(11 + dim)
    n, support = (900, 0.13) if dim == 2 else (1500, 0.2)
    lo, hi = np.zeros(dim), np.array([1.0, 0.8, 0.6][:dim])
    flags = [True] * dim if periodic == "all" else [True] + [False] * (dim - 1)
    inset = np.where(flags, 0.0, 0.05)  # particles stay off the closed sides
    x = lo + inset + rng.random((n, dim)) * (hi - lo - 2 * inset)
    grid = CellGrid(n, dim, lo, hi, flags, support, 0.1 * support)
    step = rng.normal(size=(n, dim))
    moved = x + 0.999 * grid.margin * step / np.linalg.norm(step, axis=1, keepdims=True)
    outside = np.any((moved < lo) | (moved >= hi), axis=1)
    found, _, _ = cell_list_neighbors(x, lo, hi, flags, support, 0.1 * support, moved)
    assert grid.margin >= 0.1 * support and outside.sum() > 5  # some particles sit across a periodic side
    assert found == brute_force(moved, lo, hi, flags, support)


def test_periodic_axis_needs_five_cells(taichi_cpu):
    with pytest.raises(ValueError, match=r"the domain \(0.24\) must span at least 0.25"):  # 2.5 supports of 0.1
        CellGrid(10, 2, [0, 0], [0.24, 1.0], [True, False], 0.1)
    CellGrid(10, 2, [0, 0], [0.25, 1.0], [True, False], 0.1)  # five cells: enough


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("periodic", ["none", "all"])
def test_lists_by_kind_find_each_neighbour_through_the_body_of_its_kind(taichi_cpu, dim, periodic):
    """Fluid and wall particles listed apart: one body sees every neighbour, a body per kind sees each neighbour
    through the body of its kind, and a fluid body alone sees the fluid neighbours only."""
    rng = np.random.default_rng(5 + dim)
    n = 900 if dim == 2 else 1500
    lo, hi = np.zeros(dim), np.array([1.0, 0.8, 0.6][:dim])
    flags = [periodic == "all"] * dim
    x = lo + rng.random((n, dim)) * (hi - lo)
    kinds = (rng.random(n) < 0.3).astype(int)
    expected = brute_force(x, lo, hi, flags, 0.13)
    for mode in ("plain", "by_kind"):
        found, order, grid = cell_list_neighbors(x, lo, hi, flags, 0.13, kinds=kinds, mode=mode)
        assert found == expected
    found, _, _ = cell_list_neighbors(x, lo, hi, flags, 0.13, kinds=kinds, mode="fluid")
    assert found == [{j for j in s if kinds[j] == 0} for s in expected]
    assert np.all(np.diff(kinds[order]) >= 0)  # the fluid lists come first


@pytest.mark.parametrize("periodic", [[False, False], [True, True]])
def test_buffered_traversal_finds_the_same_neighbours_and_flags_a_crowd(taichi_cpu, periodic):
    """The force pass's traversal (the scan keeps the indices, the bodies run after) finds the brute-force sets,
    each neighbour through the body of its kind; a buffer sized for a sparser lattice keeps ``capacity`` of
    them and raises ``crowded`` to the real count."""
    rng = np.random.default_rng(3)
    lo, hi, support = np.zeros(2), np.array([1.0, 0.8]), 0.13
    x = lo + rng.random((900, 2)) * (hi - lo)  # ~40 neighbours each
    kinds = (rng.random(900) < 0.3).astype(int)
    found, _, grid = cell_list_neighbors(
        x, lo, hi, periodic, support, buffer_spacing=support / 4, kinds=kinds, mode="buffered"
    )
    assert grid.buffered and grid.capacity == 116
    assert found == brute_force(x, lo, hi, periodic, support)
    assert grid.crowded[None] == 0
    found, _, grid = cell_list_neighbors(
        x, lo, hi, periodic, support, buffer_spacing=support, kinds=kinds, mode="buffered"
    )  # capacity 22
    exact = brute_force(x, lo, hi, periodic, support)
    assert grid.capacity == 22 and grid.crowded[None] == max(len(s) for s in exact) > 22
    assert all(len(f) == min(len(s), 22) and f <= s for f, s in zip(found, exact))


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("periodic", [False, True])
def test_the_lists_of_a_buffered_traversal_hold_after_moves_within_the_step_margin(taichi_cpu, dim, periodic):
    """The force pass keeps its neighbours for the next density pass, which searches them at positions moved by up
    to ``step_margin`` each (unwrapped: on a periodic axis up to it outside the box): the sets at the moved
    positions are the brute-force ones, each neighbour through the body of its kind; moves of 3 step margins lose
    pairs."""
    rng = np.random.default_rng(21 + dim)
    n, support = (900, 0.13) if dim == 2 else (1500, 0.15)
    lo, hi = np.zeros(dim), np.array([1.0, 0.8, 0.6][:dim])
    flags = [periodic] * dim
    inset = 0.0 if periodic else 0.05
    x = lo + inset + rng.random((n, dim)) * (hi - lo - 2 * inset)
    kinds = (rng.random(n) < 0.3).astype(int)
    pos = ti.Vector.field(dim, ti.f64, n)
    kind = ti.field(ti.i8, n)
    spacing = support / (5 if dim == 2 else 3)  # a buffer that holds the neighbours out to the skin
    grid = CellGrid(n, dim, lo, hi, flags, support, 0.1 * support, spacing, ti.f64, kind, listed=True)
    lister = NeighborLister(grid, pos, "buffered")
    kind.from_numpy(kinds.astype(np.int8))
    pos.from_numpy(x)
    lister.build()
    order = grid.order.to_numpy()
    assert grid.listed and grid.step_margin >= 0.1 * support
    step = rng.normal(size=(n, dim))
    step /= np.linalg.norm(step, axis=1, keepdims=True)
    kind.from_numpy(kinds[order].astype(np.int8))  # the sorted particles' kinds
    for moves, exact in ((0.999, True), (3.0, False)):
        pos.from_numpy(x[order])
        lister.list_all()  # keeps the lists of x
        assert grid.crowded[None] == 0
        moved = x + moves * grid.step_margin * step
        pos.from_numpy(moved[order])
        listed = NeighborLister(grid, pos, "listed")
        listed.list_all()
        found = recorded_sets(listed, order, kinds)
        expected = brute_force(moved, lo, hi, flags, support)
        lost = sum(len(e - f) for f, e in zip(found, expected))
        extra = sum(len(f - e) for f, e in zip(found, expected))
        assert (lost == 0 and extra == 0) == exact, (moves, lost, extra)
        assert not periodic or np.any((moved < lo) | (moved >= hi))  # some sit across a periodic side


@ti.data_oriented
class VanishingSum:
    """sum_j F(r_ij) r_ij^2 (nothing beyond the support, nothing at j = i) through a body the scan calls for every
    candidate (``everywhere``) and through one it calls for the neighbours only; and how often each was called."""

    def __init__(self, grid: CellGrid, pos, kernel):
        self.grid, self.pos, self.kernel = grid, pos, kernel
        self.sums = ti.Vector.field(2, ti.f64, grid.n)
        self.calls = ti.Vector.field(2, ti.i32, grid.n)

    @ti.func
    def _term(self, i, j, dr, r, acc: ti.template()):
        acc[0] += self.kernel.F(r) * r * r
        acc[1] += 1

    @everywhere
    @ti.func
    def _term_everywhere(self, i, j, dr, r, acc: ti.template()):
        self._term(i, j, dr, r, acc)

    @ti.kernel
    def build(self):
        self.grid.build(self.pos)

    @ti.kernel
    def run(self):
        for i in self.pos:
            each = ti.Vector([0.0, 0.0], ti.f64)
            every = ti.Vector([0.0, 0.0], ti.f64)
            self.grid.for_each_neighbor(i, self.pos, self._term, each)
            self.grid.for_each_neighbor(i, self.pos, self._term_everywhere, every)
            self.sums[i] = ti.Vector([each[0], every[0]])
            self.calls[i] = ti.cast(ti.Vector([each[1], every[1]]), ti.i32)


def test_a_body_called_everywhere_sums_what_the_neighbours_give(taichi_cpu):
    rng = np.random.default_rng(9)
    lo, hi = np.zeros(2), np.array([1.0, 0.8])
    x = lo + rng.random((900, 2)) * (hi - lo)
    kernel = SmoothingKernel("wendland_c2", 2, 0.065)
    pos = ti.Vector.field(2, ti.f64, len(x))
    grid = CellGrid(len(x), 2, lo, hi, [True, False], kernel.support, 0.0, 0.0, ti.f64)
    pos.from_numpy(x)
    summed = VanishingSum(grid, pos, kernel)
    summed.build()
    pos.from_numpy(x[grid.order.to_numpy()])  # in cell order
    summed.run()
    sums, calls = summed.sums.to_numpy(), summed.calls.to_numpy()
    assert np.all(calls[:, 0] > 10)  # many neighbours each
    np.testing.assert_allclose(sums[:, 1], sums[:, 0], rtol=1e-12)
    assert np.all(calls[:, 1] > calls[:, 0]) and calls[:, 1].sum() > 1.5 * calls[:, 0].sum()  # every candidate
