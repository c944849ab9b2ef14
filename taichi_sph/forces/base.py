"""The contract of a force-pass term: a term of the momentum equation of fluid particle i,

    dv_i/dt = sum_j a_ij (pair terms, fluid and wall neighbours j) + a_i (terms of the particle alone),

or a rider of the force pass that needs its pair sums (the shift's gradient). A term is one module with
``make(ctx) -> Term | None`` (None: the case does not ask for it, and nothing is allocated or compiled in) and one
line of ``forces/__init__.py`` (``TERMS``); the pressure-gradient forms are chosen by ``pressure_gradient`` from
``PRESSURE`` and state their ``ROW`` of the README's table.
"""

from dataclasses import dataclass

import taichi as ti


@dataclass(frozen=True)
class Context:
    """What a term is made from: the validated case, what it resolves to, and the solver's parts it may read."""

    cfg: object
    physics: object  # resolved.Resolved
    particles: object
    kernel: object
    grid: object
    eos: object
    walls: object  # walls.AdamiWalls or None
    viscous: tuple  # the viscous terms (viscosity/base.py)
    real: object  # the type of sums (f64 where the backend has it)
    compensated: bool  # running sums are f32 Kahan sums (running.py)
    normalisation: object = None  # the viscous pairs' weights (viscosity/normalised.py) or None


@dataclass(frozen=True)
class Row:
    """A pressure-gradient form's line of the README's table."""

    pair: str
    source: str


@ti.data_oriented
class Term:
    """The device side of a force-pass term; its ``ti.func``s are fused into the force pass at compile time.

    The pass's accumulator ``acc`` of particle i has a (the pair accelerations), v_i, rho_i, inv_rho_i, and the
    members each term adds (``accumulator()``: name -> type, each starting at 0, or as ``start`` sets it).
    ``factors(i, inv_rho)``: per particle, once before the pass (all particles, inv_rho = 1 / rho_i);
    ``start(i, acc)``; ``pair(i, j, r_ij, |r_ij|, f, acc)``: fluid neighbour j, f = F(|r_ij|) (grad_i W_ij = -r_ij f);
    ``wall_pair``: the same for wall neighbour j (default: ``pair``); both add nothing beyond the support (a
    factor f, or a cutoff within the support): on the CPU the pass may call them for neighbours up to the cells'
    margin beyond it (the lists it keeps for the next density pass, ``neighbors.py``; ``tests/test_loop_policy.py``);
    ``acceleration(i, t, acc, a)``: returns a plus the term's part of a_i (t: the time of the pass, t^(n+1));
    ``store(i, acc)``: keeps what a later phase reads;
    ``reset()`` and ``gather(i, acc)``: the term's sums over fluid particles, zeroed before the pass and added to
    per particle; ``integrate(dt)``: at the end of the step, the time integrals of its powers.
    The energy budget reads ``running`` (name -> Running: the work a term does on the fluid, integrated over the
    run) and ``readouts`` (name -> 0-d field read into the diagnostics row: a stored energy or a power), by the
    names of ``solver.ROW``; ``potential(i)``: particle i's part of the potential energy, where ``has_potential``.
    ``carried``: (name, per-particle field) pairs kept from one step to the next (reordered, saved in snapshots).
    ``write(cfg, writes)``: its runtime values (0-d real fields) from the case, by ``writes.put(field, value)``
    (``live.Writes``), once every field exists and again when a running case changes (``Solver.tune``).
    """

    carried = ()

    def write(self, cfg, writes) -> None:
        pass

    has_potential = False
    moves = False  # ``move(max_speed)`` moves the fluid particles after the step (the shift), then they are sorted

    def accumulator(self) -> dict:
        return {}

    @property
    def running(self) -> dict:
        return {}

    @property
    def readouts(self) -> dict:
        return {}

    @ti.func
    def factors(self, i, inv_rho):
        pass

    @ti.func
    def start(self, i, acc: ti.template()):
        pass

    @ti.func
    def pair(self, i, j, dr, r, f, acc: ti.template()):
        pass

    @ti.func
    def wall_pair(self, i, j, dr, r, f, acc: ti.template()):
        self.pair(i, j, dr, r, f, acc)

    @ti.func
    def acceleration(self, i, t, acc: ti.template(), a):
        return a

    @ti.func
    def store(self, i, acc: ti.template()):
        pass

    @ti.func
    def reset(self):
        pass

    @ti.func
    def gather(self, i, acc: ti.template()):
        pass

    @ti.func
    def integrate(self, dt):
        pass
