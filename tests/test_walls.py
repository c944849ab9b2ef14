"""Walls hold the fluid: a particle inside wall material stops the run; a wall that takes no tension lets fluid in
tension go; the short-range wall repulsion keeps a free-surface flow off the walls and its energy in the
budget."""

import numpy as np
import pytest

from taichi_sph.advise import overrides
from taichi_sph.case import load as load_case
from taichi_sph.output import read_csv
from taichi_sph.particles import FLUID
from taichi_sph.runner import SimulationError, make_solver

from conftest import CASES
from helpers import run_case


def run_phase(solver, func):
    """One part of the step on its own (its own kernel)."""
    solver._phase(next(k for k, (_, f) in enumerate(solver.phases) if f == func))


def test_depth_inside_wall_material():
    cfg = load_case(CASES / "hydrostatic_tank.yaml", ["params.H_over_dx=10"])
    _, solver = make_solver(cfg)
    H, dx = cfg.params["H"], cfg.dx
    pad = 4 * dx  # Wendland C2 at h = 2 dx: four wall rows
    state = solver.arrays()
    fluid = np.flatnonzero(state["kind"] == FLUID)
    probe = fluid[0]

    def crossed_at(x):
        pos = state["pos"].copy()
        pos[probe] = x
        solver.p.pos.from_numpy(pos)
        solver.crossing.deepest[None] = 0.0
        solver.timeline.dt_step[None] = 0.0
        run_phase(solver, solver._drift)  # the check runs after every drift; dt = 0 moves nothing
        found = solver.crossing.crossed()
        return None if found is None else found[1] / dx

    assert crossed_at([0.5 * dx, 0.5 * H]) is None  # fluid side of the left wall
    assert crossed_at([-0.4 * dx, 0.5 * H]) is None  # within the tolerance (0.5 dx)
    assert crossed_at([-1.2 * dx, 0.5 * H]) == pytest.approx(1.2, abs=1e-4)  # in the left wall
    assert crossed_at([2 * H + 2 * dx, 0.5 * H]) == pytest.approx(2.0, abs=1e-4)  # mid right wall
    assert crossed_at([2 * H + pad - 0.3 * dx, 0.5 * H]) is None  # running down its outer face
    assert crossed_at([2 * H + 2 * dx, H + 0.2 * dx]) is None  # over the top of the open tank
    assert crossed_at([2 * H + 2 * dx, H - 0.8 * dx]) == pytest.approx(0.8, abs=1e-4)  # landed on its top


def wall_row_push(tension: bool, strains) -> list:
    """Fluid at uniform density rho0 (1 + strain), no gravity, in the hydrostatic tank: per strain, the x
    acceleration of the fluid row beside the left wall (in units of c0^2 |strain| / dx) and every fluid particle's
    acceleration."""
    cfg = load_case(
        CASES / "hydrostatic_tank.yaml",
        ["params.H_over_dx=10", "gravity=[0.0, 0.0]", "initial={type: rest}", f"walls.tension={str(tension).lower()}"],
    )
    _, solver = make_solver(cfg)
    state = solver.arrays()
    fluid = state["kind"] == FLUID
    beside = fluid & (state["pos"][:, 0] < cfg.dx) & (state["pos"][:, 1] > 3 * cfg.dx)  # off the floor's corner
    out = []
    for strain in strains:
        state["rho"][fluid] = cfg.fluid.rho0 * (1.0 + strain)
        solver.state.put(state)
        solver.rates()
        acc = solver.arrays()["acc"]
        out.append((acc[beside, 0].mean() * cfg.dx / (cfg.fluid.c0**2 * abs(strain)), acc[fluid]))
    return out


def test_a_wall_that_takes_no_tension_lets_fluid_in_tension_go():
    """Uniform pressure has no gradient: with Adami's wall pressure (tension allowed) the row beside the wall feels
    none (a lattice sum of grad W: round-off); a fluid in tension beside a wall that takes none is pushed off it
    (the wall's p = 0 against the fluid's p < 0: of order c0^2 |strain| / dx); under compression the two models are
    the same to the bit."""
    (held, _), (_, pushed) = wall_row_push(True, [-1e-3, 1e-3])
    (left, _), (_, pushed_too) = wall_row_push(False, [-1e-3, 1e-3])
    assert abs(held) < 1e-4  # measured 3e-8
    assert left > 0.1  # measured 0.32: away from the left wall, into the fluid
    np.testing.assert_array_equal(pushed, pushed_too)


@pytest.mark.parametrize("repulsion", [0.0, 0.05])
def test_dam_break_stays_out_of_the_walls_only_with_the_repulsion(tmp_path, repulsion):
    args = [
        "params.a_over_dx=12",
        "time.end=1.0",
        f"walls.repulsion={repulsion}",
        "output.frame_interval=null",
        "output.snapshot_interval=null",
    ]
    if repulsion:  # t sqrt(g / a) = 8.2: impact, run-up, back-wave and re-entry
        result = run_case("dam_break", tmp_path, *args)
        assert result.metrics["status"] == "ok" and result.metrics["t_end"] >= 1.0
        wall = read_csv(result.folder / "diagnostics.csv")["wall_energy"]
        assert wall.max() > 0.0  # it acted, and its energy is in the budget
        assert result.metrics["energy_budget_closure"] < 0.05, result.metrics  # measured 3.8 %
    else:  # at p ~ 0 (thin films on the side walls) nothing holds fluid particles out of the wall
        with pytest.raises(SimulationError, match="crossed a wall"):
            run_case("dam_break", tmp_path, *args)
        assert (tmp_path / "dam_break" / "snapshots" / "last_good.npz").is_file()


@pytest.mark.parametrize("case, partner", [("taylor_green", FLUID), ("dam_break", 1)])
def test_coincident_particles_give_finite_forces(case, partner):
    # tensile pairing in lone droplets brings two particles onto one point (seen in the long MG dam break):
    # MG's v_ab . r_ab / r^2 and the wall repulsion's r_ab / r must not turn that into NaN
    overrides = {"taylor_green": ["params.nx=20"], "dam_break": ["params.a_over_dx=10"]}[case]
    cfg = load_case(CASES / f"{case}.yaml", overrides + ["viscosity={model: monaghan_gingold, nu: 1.0e-6}"])
    _, solver = make_solver(cfg)
    state = solver.arrays()
    pos = state["pos"].copy()
    kind = state["kind"]
    fluid = np.flatnonzero(kind == FLUID)
    other = np.flatnonzero(kind == partner)
    pos[fluid[0]] = pos[other[1] if partner == FLUID else other[0]]
    solver.p.pos.from_numpy(pos)
    run_phase(solver, solver.passes.force_pass)
    assert np.isfinite(solver.p.acc.to_numpy()).all()


@pytest.mark.parametrize(
    "name, value, precision",
    [("vel", np.nan, "f32"), ("pos", np.inf, "f32"), ("rho", -np.inf, "f32"), ("vel", np.nan, "f64")],
)
def test_non_finite_state_is_found_on_the_device(name, value, precision):
    # the check reads the exponent bits in the diagnostics kernel (fast-math code may assume NaN away)
    cfg = load_case(CASES / "dam_break.yaml", ["params.a_over_dx=10", f"precision={precision}"])
    _, solver = make_solver(cfg)
    solver.diagnostics()
    assert solver.health() is None
    state = solver.arrays()
    k = int(np.flatnonzero(state["kind"] == FLUID)[7])
    bad = state[name].copy()
    bad[k] = value
    getattr(solver.p, name).from_numpy(bad)
    solver.diagnostics()
    assert solver.health().startswith(f"{name} of particle {k} is not finite")


def test_particle_leaving_the_domain_is_found_on_the_device():
    cfg = load_case(CASES / "dam_break.yaml", ["params.a_over_dx=10"])
    _, solver = make_solver(cfg)
    state = solver.arrays()
    k = int(np.flatnonzero(state["kind"] == FLUID)[3])
    pos = state["pos"].copy()
    pos[k] = [0.1, 100.0]  # far above the open tank, inside no wall
    solver.p.pos.from_numpy(pos)
    solver.step()  # the sort of the step sees it
    solver.diagnostics()
    assert "left the domain" in solver.health()


def test_a_moving_wall_does_work_and_the_fluid_dissipates_it(tmp_path):
    """Couette (cases/couette.yaml): the plate's viscous work is work (wall_work), not negative dissipation. Once
    the flow is steady both rates are mu U0^2 Lx / L (measured within 0.01 %), and dissipated never falls."""
    result = run_case("couette", tmp_path, "output.frame_interval=null", "output.snapshot_interval=null")
    d = read_csv(result.folder / "diagnostics.csv")
    mu, U0, L, Lx = 1e-3, 1.25e-5, 1e-3, 16 * 1e-3 / 40  # couette.yaml: rho0 nu, the plate speed, L, nx dx
    steady = d["t"] > 0.75  # the start-up decays as exp(-pi^2 nu t / L^2): to 6e-4 by t = 0.75 s
    for column in ("dissipated", "wall_work"):
        rate = np.polyfit(d["t"][steady], d[column][steady], 1)[0]
        assert rate == pytest.approx(mu * U0**2 * Lx / L, rel=0.01), column
    assert np.all(np.diff(d["dissipated"]) >= 0)


@pytest.mark.parametrize(
    "case, points, normals",
    [
        ("hydrostatic_tank", [[-0.5, 0.5], [0.5, -0.5], [-0.5, -0.5]], [[1, 0], [0, 1], [0.7071068, 0.7071068]]),
        ("poiseuille", [[0.5, -0.5], [0.5, 1.5]], [[0, 1], [0, -1]]),  # plates: their faces beside the fluid
    ],
)
def test_free_slip_normals_point_from_the_wall_into_the_fluid(taichi_cpu, case, points, normals):
    """The normal a free-slip wall mirrors the velocity about: a tank's shell to its inside (diagonal in a
    corner), a plate out of its wet face; and the point's depth below that surface. Points in units of the fluid's
    extent beyond its box, one dx beyond it where outside."""
    import taichi as ti

    from taichi_sph.resolved import resolve
    from taichi_sph.walls import WallNormals

    cfg = load_case(CASES / f"{case}.yaml")
    phys = resolve(cfg)
    lo, hi = np.min([b.lo for b in cfg.geometry.fluid], axis=0), np.max([b.hi for b in cfg.geometry.fluid], axis=0)
    x = lo + (hi - lo) * np.asarray(points, float)
    x = np.where(np.asarray(points) < 0, lo - cfg.dx, np.where(np.asarray(points) > 1, hi + cfg.dx, x))
    walls = WallNormals(phys.solids, phys.periodic, [(b.lo, b.hi) for b in cfg.geometry.fluid], phys.support, cfg.dx)
    out, depth = np.zeros_like(x), np.zeros(len(x))

    @ti.kernel
    def at(x: ti.types.ndarray(), out: ti.types.ndarray(), depth: ti.types.ndarray()):
        for k in range(x.shape[0]):
            n, d = walls.surface(ti.Vector([x[k, 0], x[k, 1]]))
            out[k, 0], out[k, 1], depth[k] = n[0], n[1], d

    at(x, out, depth)
    np.testing.assert_allclose(out, normals, atol=1e-6)
    outside = (np.asarray(points) < 0) | (np.asarray(points) > 1)
    np.testing.assert_allclose(depth, cfg.dx * np.linalg.norm(outside, axis=1), rtol=1e-6)


def test_the_extrapolated_no_slip_wall_continues_a_parabolic_profile_exactly():
    """A shear flow u = A y + B y^2 between plates (the Poiseuille case at MG's h = 3.5 dx, 7 wall rows): with
    ``no_slip_extrapolated`` the dummy velocity of every wall particle a fluid particle reaches is the profile
    itself at its height below the plate (a parabola is what the fit holds), to round-off; Adami's 2 v_w - v_f~
    is the fluid's velocity a mean support's height up, mirrored (measured: 2.41 times the profile's value half a
    row into the wall; 1.40 times at Morris's h = 2 dx)."""
    sets = overrides(CASES / "poiseuille.yaml", "ny", 20, "monaghan_gingold")
    dummies = {}
    for slip in ("no_slip", "no_slip_extrapolated"):
        cfg = load_case(CASES / "poiseuille.yaml", sets + [f"walls.slip={slip}"])
        _, solver = make_solver(cfg)
        state = solver.arrays()
        L, dx = cfg.params["L"], cfg.dx
        y = state["pos"][:, 1]
        below = np.where(y < 0.5 * L, y, L - y)  # the height above the nearer plate (< 0 in the wall)
        u = 5.0 * below / L - 4.0 * (below / L) ** 2
        state["vel"][:, 0] = np.where(state["kind"] == FLUID, u, 0.0)
        solver.state.put(state)
        solver.rates()
        seen = (state["kind"] != FLUID) & (-below < solver.kernel.support - 0.51 * dx)  # a fluid row in reach
        dummies[slip] = (solver.walls.v_dummy.to_numpy()[seen, 0], u[seen], below[seen] / dx)
    v, exact, depth = dummies["no_slip_extrapolated"]
    np.testing.assert_allclose(v, exact, atol=1e-5 * np.abs(exact).max())  # f32
    v, exact, depth = dummies["no_slip"]
    first = np.abs(depth + 0.5) < 0.01
    assert np.all(np.abs(v[first] / exact[first]) > 2.0)


def test_a_fluid_compressed_twice_over_stops_the_run_with_its_message(taichi_cpu):
    """The force pass keeps a particle's neighbours in a buffer of twice a lattice's; a denser crowd (a blow-up)
    is a health failure with its own message, not neighbours silently left out."""
    cfg = load_case(CASES / "dam_break.yaml", ["params.a_over_dx=10"])
    _, solver = make_solver(cfg)
    assert solver.grid.buffered
    state = solver.checkpoint()
    fluid = state["kind"] == FLUID
    centre = state["pos"][fluid].mean(axis=0)
    state["pos"][fluid] = centre + 0.4 * (state["pos"][fluid] - centre)  # 6x the lattice's density
    solver.restore(state)
    solver.diagnostics()
    assert solver.health() is None  # the restored state itself is finite and inside
    solver.step()
    solver.diagnostics()
    assert "neighbours within the kernel support" in solver.health()
