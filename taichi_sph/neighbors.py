"""Cell-linked neighbour search: counting sort by cell + prefix sum, particles reordered by cell.

Cells are at least half a support radius wide, so the neighbours of a particle lie within two cells of its own
(5^n cells: in 2-D with h = 2 dx, 100 dx^2 scanned per particle for the 50 dx^2 inside the support, where cells one
support wide scan 144 dx^2: every candidate costs a distance test, and in the vectorised pair loops the whole
body). On a periodic axis the cell index wraps, and the pair distance is taken from the image of the particle that
faces the wrapped cells (chosen per row of cells, so the scan itself has no branch on it).
The order inside a cell follows the previous particle order, so the sort (and every sum after it) is deterministic.
With the particles' kinds, fluid and wall particles are listed apart (the wall lists follow the fluid ones), and a
pair body may be a pair (fluid body, wall body): each runs over its own lists, with no test of the neighbour's kind.
On the CPU a heavy pair body can run apart from the scan (``for_each_neighbor_buffered``): the scan only keeps the
indices and squared distances of the neighbours, in a buffer on the stack (fluid ones from its front, wall ones from
its back; each candidate is written to the next slot, which only a neighbour takes, so the scan has no branch on the
distance: a branch that a splashing fluid makes unpredictable), and the bodies then run over them in the same order.
A grid that ``lists`` keeps what that scan found, out to the support and the cells' margin, for the next density
pass (``for_each_neighbor_listed``): no particle moves farther than half the margin in half a step (``step_margin``,
the dt rule), so every pair within the support then is in the list, which is read in place of a second scan.
"""

import math

import numpy as np
import taichi as ti
from . import backend
from .particles import FLUID

SKIN = 0.05  # cells are (support + SKIN h) / 2 wide or more: the density pass at x^(n+1/2) uses the lists of x^n
REACH = 2  # cells per support radius: a particle's neighbours lie within REACH cells of its own


def cells_along(length: float, support: float, skin: float) -> int:
    """Cells along an axis: as many as fit at (support + skin) / REACH wide or more."""
    return max(1, int(math.floor(REACH * length / (support + skin))))


def can_wrap(length: float, support: float, skin: float) -> bool:
    """A periodic axis needs 2 REACH + 1 distinct cells (a row of the pair loop)."""
    return cells_along(length, support, skin) >= 2 * REACH + 1


def min_periodic_length(support: float, skin: float) -> float:
    return (2 * REACH + 1) * (support + skin) / REACH


def everywhere(body):
    """Mark a pair body whose every term vanishes beyond the support and at r_ij = 0 (each has a factor W, F or
    r_ij): a scan calls it for every candidate, with no branch on the distance (a loop LLVM vectorises)."""
    body.everywhere = True
    return body


def vanishing(body):
    """Mark a pair body whose every term vanishes beyond the support (a factor W or F, or a cutoff within it): a
    traversal of a list, which keeps a skin beyond the support, calls it for every listed neighbour."""
    body.vanishing = True
    return body


def _keeps(kind: str):
    """Mark a buffer's keep body: the scan keeps a contiguous range of ``kind`` neighbours without a branch."""

    def mark(body):
        body.keeps = kind
        return body

    return mark


def _fluid_body(bodies):
    """The fluid body of (fluid body, wall body), or the one body."""
    return bodies[0] if isinstance(bodies, tuple) else bodies


def _given(bodies) -> list:
    """The kinds (0: fluid, 1: walls) that a pair (fluid body, wall body) has a body for."""
    return [kind for kind, body in enumerate(bodies) if body is not None]


@ti.data_oriented
class CellGrid:
    def __init__(
        self,
        n_particles: int,
        dim: int,
        lo,
        hi,
        periodic,
        support: float,
        skin: float = 0.0,
        buffer_spacing: float = 0.0,
        real=ti.f32,
        kind=None,
        listed: bool = False,
    ):
        """Cells of at least (support + skin) / reach: a particle that moved up to ``margin`` (>= skin) since the
        sort is still found by every neighbour within the support. ``buffer_spacing``: the lattice's dx, which
        sizes a neighbour buffer (twice a lattice's neighbours within the support, and 16 more), or 0 for none;
        ``real``: the positions' float type (of the periodic images' shifts and the distances a buffer keeps);
        ``kind``: the particles' kinds, to list fluid (FLUID) and wall particles apart, or None; ``listed``: keep the
        force pass's neighbours for the next density pass, where there is a buffer, a skin and room
        (``backend.LoopPolicy.listed``), in cells of twice the skin, so that a particle may still move by
        ``step_margin`` (>= skin) in half a step; only for a step that renumbers no particle between the two
        passes."""
        self.dim, self.n, self.real, self.kind = dim, n_particles, real, kind
        self.split = kind is not None
        self.serial = backend.POLICY.serial(n_particles)  # the sort's light loops
        self.support = support
        length = np.asarray(hi, float) - np.asarray(lo, float)
        self.reach = REACH
        self.periodic = tuple(bool(p) for p in periodic)
        ball = math.pi if dim == 2 else 4.0 * math.pi / 3.0
        lattice = ball * (support / buffer_spacing) ** dim if buffer_spacing else 0.0  # neighbours on a lattice
        self.capacity = int(2.0 * lattice) + 16
        self.buffered = bool(buffer_spacing) and backend.POLICY.buffered(self.capacity)
        self.listed = (
            self.buffered
            and listed
            and skin > 0
            and backend.POLICY.listed(n_particles, self.capacity)
            and all(can_wrap(length[d], support, 2 * skin) for d in range(dim) if self.periodic[d])
        )
        if self.listed:  # a pair's two ends each move by up to skin
            skin *= 2
        self.cell_skin = skin  # the cells' room beyond the support
        ncell = [cells_along(length[d], support, skin) for d in range(dim)]
        for d in range(dim):
            if self.periodic[d] and not can_wrap(length[d], support, skin):
                raise ValueError(
                    f"periodic axis {d}: the domain ({length[d]:g}) must span at least "
                    f"{min_periodic_length(support, skin):g}"
                )
        self.ncell = tuple(ncell)
        self.num_cells = int(np.prod(ncell))
        self.num_lists = self.num_cells * (2 if self.split else 1)  # fluid lists, then wall lists
        self.lo = ti.Vector(list(map(float, lo)))
        self.length = ti.Vector(list(map(float, length)))
        self.cell_size = ti.Vector([length[d] / ncell[d] for d in range(dim)])
        self.margin = min(self.reach * length[d] / ncell[d] for d in range(dim)) - support
        # a list holds the neighbours within the cells' reach of a sorted particle, support + margin
        self.step_margin = 0.5 * self.margin if self.listed else self.margin  # the farthest a particle moves in dt / 2
        self.keep_radius = support + self.margin if self.listed else support
        self.chunk = backend.chunk_length(self.num_lists)
        self.num_chunks = (self.num_lists + self.chunk - 1) // self.chunk

        self.cell_count = ti.field(ti.i32, self.num_lists)
        self.cell_start = ti.field(ti.i32, self.num_lists + 1)
        self.chunk_start = ti.field(ti.i32, self.num_chunks)
        self.cell_of = ti.field(ti.i32, n_particles)  # the list of each particle
        self.slot = ti.field(ti.i32, n_particles)
        self.order = ti.field(ti.i32, n_particles)  # order[new index] = old index
        self.escaped = ti.field(ti.i32, ())  # first particle found outside a non-periodic side, or -1
        if self.buffered:  # a list is the buffer of j (in the list's row of i), else the stack holds it
            held = {} if self.listed else {"j": ti.types.vector(self.capacity, ti.i32)}
            self.Buffer = ti.types.struct(
                r2=ti.types.vector(self.capacity, real), fluid=ti.i32, walls=ti.i32, beyond=ti.i32, **held
            )
            self.crowded = ti.field(ti.i32, ())  # the most neighbours a particle had beyond the buffer, else 0
        if self.listed:  # a buffer's contents, fluid neighbours from the front and wall ones from the back
            self.listed_j = ti.field(ti.i32, (n_particles, self.capacity))
            self.listed_fluid = ti.field(ti.i32, n_particles)
            self.listed_walls = ti.field(ti.i32, n_particles)

    def by_kind(self, fluid, wall):
        """A scan's pair body: (fluid body, wall body) on a grid that lists the kinds apart, else the fluid body."""
        return (fluid, wall) if self.split else fluid

    # ------------------------------------------------------------ cells
    @ti.func
    def cell_coord(self, x, in_box: ti.template()):
        """The cell of x, clamped to the grid; with ``in_box`` False a periodic axis is not clamped (-1 or ncell
        for a point just outside the box, which a scan wraps)."""
        c = ti.cast(ti.floor((x - self.lo) / self.cell_size), ti.i32)
        for d in ti.static(range(self.dim)):
            if ti.static(in_box or not self.periodic[d]):
                c[d] = ti.min(ti.max(c[d], 0), self.ncell[d] - 1)
        return c

    @ti.func
    def cell_index(self, c):
        idx = c[self.dim - 1]
        for d in ti.static(range(self.dim - 2, -1, -1)):
            idx = idx * self.ncell[d] + c[d]
        return idx

    @ti.func
    def wrap(self, x):
        """Periodic axes: bring x back into [lo, lo + length)."""
        for d in ti.static(range(self.dim)):
            if ti.static(self.periodic[d]):
                offset = x[d] - self.lo[d]
                x[d] = self.lo[d] + offset - self.length[d] * ti.floor(offset / self.length[d])
        return x

    @ti.func
    def separation(self, xi, xj):
        """r_ij = x_i - x_j, minimum image on periodic axes (a body run apart from the scan, on sorted positions)."""
        dr = xi - xj
        for d in ti.static(range(self.dim)):
            if ti.static(self.periodic[d]):  # both inside the box: |dr| < length
                if dr[d] > 0.5 * self.length[d]:
                    dr[d] -= self.length[d]
                elif dr[d] < -0.5 * self.length[d]:
                    dr[d] += self.length[d]
        return dr

    # ------------------------------------------------------------ sort
    @ti.func
    def _count(self, pos: ti.template()):
        # cell_count is all 0 here: zero when allocated, and _scatter clears each cell after use
        self.escaped[None] = -1
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            x = pos[i]
            for d in ti.static(range(self.dim)):
                if ti.static(not self.periodic[d]):
                    if not (x[d] >= self.lo[d] and x[d] < self.lo[d] + self.length[d]):
                        ti.atomic_max(self.escaped[None], i)
            c = self.cell_index(self.cell_coord(x, True))  # wrapped: inside but for round-off
            if ti.static(self.split):
                if self.kind[i] != FLUID:
                    c += self.num_cells
            self.cell_of[i] = c
            self.slot[i] = ti.atomic_add(self.cell_count[c], 1)

    @ti.func
    def _prefix_sum(self):
        # exclusive scan in three passes: chunk totals, serial scan over chunks, scan inside each chunk
        ti.loop_config(serialize=self.serial)
        for b in range(self.num_chunks):
            s = 0
            for c in range(b * self.chunk, ti.min((b + 1) * self.chunk, self.num_lists)):
                s += self.cell_count[c]
            self.chunk_start[b] = s
        self.cell_start[self.num_lists] = 0  # running total
        ti.loop_config(serialize=True)
        for b in range(self.num_chunks):
            total = self.cell_start[self.num_lists]
            self.cell_start[self.num_lists] = total + self.chunk_start[b]
            self.chunk_start[b] = total
        ti.loop_config(serialize=self.serial)
        for b in range(self.num_chunks):
            s = self.chunk_start[b]
            for c in range(b * self.chunk, ti.min((b + 1) * self.chunk, self.num_lists)):
                self.cell_start[c] = s
                s += self.cell_count[c]

    @ti.func
    def _scatter(self):
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            self.order[self.cell_start[self.cell_of[i]] + self.slot[i]] = i
        ti.loop_config(serialize=self.serial)
        for c in range(self.num_lists):  # insertion sort by old index: a deterministic order inside each cell
            a, b = self.cell_start[c], self.cell_start[c + 1]
            for k in range(a + 1, b):
                key = self.order[k]
                m = k - 1
                while m >= a and self.order[m] > key:
                    self.order[m + 1] = self.order[m]
                    m -= 1
                self.order[m + 1] = key
            self.cell_count[c] = 0  # ready for the next count (one parallel loop less per sort)

    @ti.func
    def build(self, pos: ti.template()):
        """Bin particles into cells; afterwards ``order`` maps each new index to its old one. Its loops are
        top-level loops of the calling kernel (one launch for a whole step)."""
        self._count(pos)
        self._prefix_sum()
        self._scatter()

    # ------------------------------------------------------------ pair loop
    @ti.func
    def for_each_neighbor(self, i, pos: ti.template(), body: ti.template(), acc: ti.template()):
        """Call ``body(i, j, r_ij, |r_ij|, acc)`` for every j != i with |r_ij| < support (particles sorted by cell);
        on a grid that lists the kinds apart, ``body`` may be (fluid body, wall body), either of them None for none.

        Cells are numbered x fastest, so the 2 reach + 1 cells of a row are one contiguous range of particles
        ((2 reach + 1)^(n-1) ranges per particle) except where a periodic x axis wraps. The loops are runtime loops
        (not unrolled): one copy of the pair body per kernel keeps the compile time small.
        """
        self.around(i, pos[i], pos, body, acc)

    @ti.func
    def for_each_neighbor_buffered(self, i, pos: ti.template(), bodies: ti.template(), acc: ti.template()):
        """``for_each_neighbor`` of ``bodies`` ((fluid body, wall body) on a grid that lists the kinds apart, else a
        body), with the scan apart from them where the grid keeps a buffer: a heavy body keeps LLVM from
        vectorising the scan loop around it, and a branch on the distance around it is mispredicted. A particle
        with more neighbours than the buffer holds (the fluid compressed twice over: a blow-up) raises ``crowded``."""
        if ti.static(self.buffered):
            kept = self.Buffer(fluid=0, walls=0, beyond=0)
            self._keep(i, pos, kept)
            if kept.beyond > 0:
                ti.atomic_max(self.crowded[None], kept.fluid + kept.walls + kept.beyond)
            xi = pos[i]
            fluid = ti.static(_fluid_body(bodies))
            for k in range(kept.fluid):
                j = self._held(i, k, kept)
                self._kept_pair(fluid, i, j, self.separation(xi, pos[j]), kept.r2[k], acc)
            if ti.static(self.split):
                for k in range(self.capacity - kept.walls, self.capacity):
                    j = self._held(i, k, kept)
                    self._kept_pair(bodies[1], i, j, self.separation(xi, pos[j]), kept.r2[k], acc)
        else:
            self.around(i, pos[i], pos, bodies, acc)

    @ti.func
    def _keep(self, i, pos: ti.template(), kept: ti.template()):
        """The scan of a buffered traversal: kept holds i's neighbours within keep_radius (and the list, where the
        grid lists)."""
        self.around(i, pos[i], pos, ti.static(self.by_kind(self._keep_fluid, self._keep_wall)), kept)
        if ti.static(self.listed):
            self.listed_fluid[i] = kept.fluid
            self.listed_walls[i] = kept.walls

    @ti.func
    def _hold(self, i, k, j, kept: ti.template()):
        """Slot k of i's buffer takes j."""
        if ti.static(self.listed):
            self.listed_j[i, k] = j
        else:
            kept.j[k] = j

    @ti.func
    def _held(self, i, k, kept: ti.template()):
        """The j in slot k of i's buffer."""
        j = 0
        if ti.static(self.listed):
            j = self.listed_j[i, k]
        else:
            j = kept.j[k]
        return j

    @ti.func
    def _kept_pair(self, body: ti.template(), i, j, dr, r2, acc: ti.template()):
        """A kept or listed neighbour's body (r2 = |r_ij|^2): a list keeps a skin beyond the support, which a body
        marked ``vanishing`` may see (it adds nothing there) and any other body does not."""
        if ti.static(not self.listed or backend.POLICY.vanishing(body)):
            body(i, j, dr, ti.sqrt(r2), acc)
        elif r2 < self.support**2:
            body(i, j, dr, ti.sqrt(r2), acc)

    @ti.func
    def for_each_neighbor_listed(self, i, pos: ti.template(), bodies: ti.template(), acc: ti.template()):
        """``for_each_neighbor`` of fluid particle i over the list that the last buffered traversal (the force pass)
        or ``relist`` kept, where the grid lists; else a scan. Valid while no particle has moved farther than
        ``step_margin`` since, and no sort has renumbered them."""
        if ti.static(self.listed):
            xi = pos[i]
            fluid = ti.static(_fluid_body(bodies))
            for k in range(self.listed_fluid[i]):
                j = self.listed_j[i, k]
                dr = self.separation(xi, pos[j])
                self._kept_pair(fluid, i, j, dr, dr.norm_sqr(), acc)
            if ti.static(self.split):
                if ti.static(1 in _given(bodies)):
                    for k in range(self.capacity - self.listed_walls[i], self.capacity):
                        j = self.listed_j[i, k]
                        dr = self.separation(xi, pos[j])
                        self._kept_pair(bodies[1], i, j, dr, dr.norm_sqr(), acc)
        else:
            self.around(i, pos[i], pos, bodies, acc)

    @ti.func
    def relist(self, pos: ti.template()):
        """The lists of every fluid particle at pos, as a buffered traversal keeps them (after a state load)."""
        if ti.static(self.listed):
            for i in range(self.n):
                listed = True
                if ti.static(self.split):
                    listed = self.kind[i] == FLUID
                if listed:
                    kept = self.Buffer(fluid=0, walls=0, beyond=0)
                    self._keep(i, pos, kept)

    @_keeps("fluid")
    @ti.func
    def _keep_fluid(self, i, j, dr, r, kept: ti.template()):
        if kept.fluid + kept.walls < self.capacity:
            self._hold(i, kept.fluid, j, kept)
            kept.r2[kept.fluid] = r * r
            kept.fluid += 1
        else:
            kept.beyond += 1

    @_keeps("walls")
    @ti.func
    def _keep_wall(self, i, j, dr, r, kept: ti.template()):
        if kept.fluid + kept.walls < self.capacity:
            kept.walls += 1
            self._hold(i, self.capacity - kept.walls, j, kept)
            kept.r2[self.capacity - kept.walls] = r * r
        else:
            kept.beyond += 1

    @ti.func
    def around(self, i, xi, pos: ti.template(), body: ti.template(), acc: ti.template()):
        """``for_each_neighbor`` of the point xi (particle i, or i = -1 for a point that is no particle).

        On a periodic axis xi may lie up to the margin outside the box (the midpoint positions are not wrapped)
        and r_ij = (xi + s) - x_j, with the shift s = +length for cells reached past the low end, -length past the
        high end. Along a periodic x axis a row is at most two contiguous ranges: the cells inside, and those past
        one end."""
        ci = self.cell_coord(xi, False)
        for row in ti.grouped(ti.ndrange(*([(-self.reach, self.reach + 1)] * (self.dim - 1)))):
            c = ci
            inside = True
            xs = xi
            for d in ti.static(range(1, self.dim)):
                c[d] = ci[d] + row[d - 1]
                if ti.static(self.periodic[d]):
                    c[d], shift = self._wrapped(c[d], d)
                    xs[d] = xi[d] + shift
                elif c[d] < 0 or c[d] >= self.ncell[d]:
                    inside = False
            if inside:
                a, b = ci[0] - self.reach, ci[0] + self.reach  # the row's cells along x, unwrapped
                first, last = ti.max(a, 0), ti.min(b, self.ncell[0] - 1)
                for part in range(2 if ti.static(self.periodic[0]) else 1):  # a runtime loop: one copy of body
                    if part == 1:  # the cells past either end of a periodic x axis, from the other end
                        first, last = 1, 0  # none
                        if a < 0:
                            first, last, xs[0] = a + self.ncell[0], self.ncell[0] - 1, xi[0] + self.length[0]
                        elif b >= self.ncell[0]:
                            first, last, xs[0] = 0, b - self.ncell[0], xi[0] - self.length[0]
                    self._scan_cells(i, xs, pos, c, first, last, body, acc)

    @ti.func
    def _scan_cells(self, i, xs, pos: ti.template(), c, first, last, body: ti.template(), acc: ti.template()):
        """Scan the cells first..last (along x) of the row of cell c: one contiguous range of particles (none
        where last = first - 1) in each kind's lists."""
        c[0] = first
        start = self.cell_index(c)
        c[0] = last
        end = self.cell_index(c) + 1
        if ti.static(isinstance(body, tuple)):  # (fluid body, wall body)
            ti.static_assert(self.split, "bodies by kind need a grid that lists the kinds apart")
            for kind in ti.static(_given(body)):
                k = kind * self.num_cells
                self._scan(i, xs, pos, self.cell_start[k + start], self.cell_start[k + end], body[kind], acc)
        else:
            for kind in range(self.num_lists // self.num_cells):  # a runtime loop: one copy of body
                k = kind * self.num_cells
                self._scan(i, xs, pos, self.cell_start[k + start], self.cell_start[k + end], body, acc)

    @ti.func
    def _wrapped(self, raw, d: ti.template()):
        """The cell that an unwrapped index ``raw`` along periodic axis d stands for, and the shift of the image of
        xi that faces it (a branch, not an integer modulo: a row's set-up is on the scan's critical path)."""
        cell, shift = raw, ti.cast(0.0, self.real)
        if raw < 0:
            cell, shift = raw + self.ncell[d], self.length[d]
        elif raw >= self.ncell[d]:
            cell, shift = raw - self.ncell[d], -self.length[d]
        return cell, shift

    @ti.func
    def _scan(self, i, xi, pos: ti.template(), first, last, body: ti.template(), acc: ti.template()):
        if ti.static(hasattr(body, "keeps")):
            if acc.fluid + acc.walls + last - first <= self.capacity:
                self._keep_all(i, xi, pos, first, last, ti.static(body.keeps == "walls"), acc)
            else:
                self._scan_each(i, xi, pos, first, last, body, acc)
        else:
            self._scan_each(i, xi, pos, first, last, body, acc)

    @ti.func
    def _scan_each(self, i, xi, pos: ti.template(), first, last, body: ti.template(), acc: ti.template()):
        if ti.static(backend.POLICY.everywhere(body)):
            for j in range(first, last):
                dr = xi - pos[j]
                body(i, j, dr, ti.sqrt(dr.norm_sqr()), acc)
        else:
            radius = ti.static(self.keep_radius if hasattr(body, "keeps") else self.support)
            for j in range(first, last):
                dr = xi - pos[j]
                r2 = dr.norm_sqr()
                if r2 < radius**2 and j != i:
                    body(i, j, dr, ti.sqrt(r2), acc)

    @ti.func
    def _keep_all(self, i, xi, pos: ti.template(), first, last, wall: ti.template(), kept: ti.template()):
        """Keep the neighbours among first..last without a branch: every candidate is written to the next slot,
        which only a neighbour takes (the range fits in the buffer)."""
        for j in range(first, last):
            r2 = (xi - pos[j]).norm_sqr()
            inside = ti.cast((r2 < self.keep_radius**2) & (j != i), ti.i32)
            k = kept.fluid
            if ti.static(wall):
                k = self.capacity - 1 - kept.walls
            self._hold(i, k, j, kept)
            kept.r2[k] = r2
            if ti.static(wall):
                kept.walls += inside
            else:
                kept.fluid += inside
