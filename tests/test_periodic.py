"""Periodic box: Taylor-Green decay with the artificial viscosity's equivalent nu, momentum conserved."""

import copy
import math

import numpy as np

from taichi_sph.case import load as load_case
from taichi_sph.kernels import softened_share
from taichi_sph.output import read_csv
from taichi_sph.runner import init_taichi, make_solver
from taichi_sph.scene import build
from taichi_sph.solver import Solver

from conftest import CASES
from helpers import final_state, run_case


SHARE = softened_share("wendland_c2", 2, 0.01)  # what the artificial viscosity's softening leaves of its nu


def test_taylor_green_decays_at_the_equivalent_viscosity(tmp_path):
    # t <= 0.1: before particle disorder (no shifting yet) adds its own dissipation, which by t = 0.5 more than
    # doubles the decay rate at nx = 30
    overrides = [
        "params.nx=30",
        "time.end=0.1",
        "output.frame_interval=null",
        "output.snapshot_interval=null",
        "output.diagnostics_every=5",
        "shifting.type=none",
        f"viscosity={{model: artificial, alpha: 8 * (U * L / Re) / ({SHARE!r} * h_over_dx * L / nx * 10 * U)}}",
    ]
    cfg = load_case(CASES / "taylor_green.yaml", overrides)
    result = run_case("taylor_green", tmp_path, *overrides)
    diag = read_csv(result.folder / "diagnostics.csv")
    nu = result.metrics["nu"]
    assert math.isclose(nu, 0.01, rel_tol=1e-9)  # alpha is set so that s alpha h c0 / 8 = U L / Re
    k = 2 * math.pi / cfg.params["L"]
    # kinetic energy ~ exp(-4 nu k^2 t): fitted rate within 5% (measured: 2.9% at nx = 30, 1.2% at nx = 20)
    rate = -np.polyfit(diag["t"], np.log(diag["kinetic"]), 1)[0]
    assert abs(rate - 4 * nu * k**2) < 0.05 * 4 * nu * k**2
    s = final_state(result)
    momentum = (s["mass"][:, None] * s["vel"]).sum(axis=0)
    assert np.abs(momentum).max() < 1e-5 * s["mass"].sum() * cfg.params["U"]


def test_scene_pays_only_for_its_features():
    cfg = load_case(CASES / "taylor_green.yaml", ["params.nx=20"])
    _, solver = make_solver(cfg)
    assert solver.walls is None and solver.density_terms == ()
    assert [type(term).__module__.rsplit(".", 1)[1] for term in solver.forces] == [
        "symmetric",
        "shifting",
        "viscous",
    ]  # no gravity
    cfg = load_case(
        CASES / "dam_break.yaml", ["params.a_over_dx=10", "density_diffusion.type=molteni", "walls.slip=free_slip"]
    )
    _, solver = make_solver(cfg)
    (term,) = solver.density_terms
    assert term.carried == () and not hasattr(term, "grad_rho")  # no renormalised gradient for Molteni-Colagrossi
    assert solver.walls.v_dummy is not None  # the artificial viscosity sees a free-slip wall's dummy velocity
    for model in ("morris", "none"):  # terms that do not interact with free-slip walls: no dummy velocity
        cfg = load_case(
            CASES / "dam_break.yaml",
            [
                "params.a_over_dx=10",
                "walls.slip=free_slip",
                f"viscosity={{model: {model}, nu: 1.0e-6}}" if model == "morris" else "viscosity.model=none",
            ],
        )
        assert make_solver(cfg)[1].walls.v_dummy is None, model


def test_energy_budget_closes_at_the_integrator_order(tmp_path):
    # closed periodic box (no walls, no inflow, no shifting): E_kin + E_pot + E_int - viscous work is conserved
    # by the semi-discrete equations with the conjugate pressure gradient, so its drift falls like dt^2
    # (measured 1.7e-4, 3.6e-5, 5.9e-6 at cfl 0.4, 0.2, 0.1; the symmetric form stalls at 5e-3 at every dt)
    closure = []
    for cfl in (0.4, 0.2):
        m = run_case(
            "taylor_green",
            tmp_path / f"cfl{cfl}",
            "params.nx=30",
            "time.end=0.5",
            "shifting.type=none",
            "pressure_gradient=conjugate",
            f"time.cfl={cfl}",
            "output.frame_interval=null",
        ).metrics
        closure.append(m["energy_budget_closure"])
    assert closure[0] < 1e-3 and closure[1] < closure[0] / 3.0, closure


def test_result_does_not_depend_on_particle_numbering():
    # particles are labels: the same Taylor-Green run started from reversed numbering gives the same flow to
    # round-off. With shifting the last sort of a step comes after the forces, so it must carry acc to the next
    # kick: at nx = 50 a shift moves a particle across a cell face within 40 steps, and without acc carried the
    # two runs differed by 1e-5 in position
    cfg = load_case(CASES / "taylor_green.yaml", ["params.nx=50", "precision=f64"])
    init_taichi(cfg)
    scene = build(cfg)
    flipped = copy.copy(scene)
    for name in ("pos", "vel", "rho", "mass", "kind"):
        setattr(flipped, name, getattr(scene, name)[::-1].copy())
    states = []
    for s in (scene, flipped):
        solver = Solver(cfg, s)
        for _ in range(40):  # particles move about 2 dx: many change cells
            solver.step()
        states.append(solver.arrays())
    a, b = states
    d = a["pos"][:, None, :] - b["pos"][None, :, :]
    d -= np.round(d / cfg.params["L"]) * cfg.params["L"]
    match = np.linalg.norm(d, axis=-1).argmin(axis=1)
    assert len(set(match)) == len(match)
    assert np.abs(a["pos"] - b["pos"][match]).max() < 1e-12
    assert np.abs(a["vel"] - b["vel"][match]).max() < 1e-10


def test_time_integration_is_second_order():
    # inviscid Taylor-Green to t = 0.1 at dt = 2e-3, 1e-3, 5e-4 (f64; no shifting: a shift per step is not a
    # term of the equations in time): the difference between successive runs falls by 2^2 = 4 as dt halves
    # (measured 4.00 in position, velocity and density; 3.9, 3.9, 4.5 with the trapezoidal density update before).
    # The viscous terms see v^(n+1/2) at x^(n+1), which is first order in their part of the error
    runs = []
    for k in range(3):
        dt = 2e-3 / 2**k
        cfg = load_case(
            CASES / "taylor_green.yaml",
            [
                "params.nx=20",
                "precision=f64",
                "shifting.type=none",
                "viscosity={model: none}",
                "probes.taylor_green=false",  # its exact solution is the viscous one
                "pressure_gradient=conjugate",
                f"time.dt={dt}",
            ],
        )
        _, solver = make_solver(cfg)
        solver.stop_at(0.1)
        for _ in range(round(0.1 / dt)):
            solver.step()
        assert solver.clock().t == 0.1 and solver.clock().steps == round(0.1 / dt)
        runs.append(solver.checkpoint())
    L = cfg.params["L"]

    def difference(a, b):  # particles are labels: match them by position (they differ by far less than dx)
        d = a["pos"][:, None, :] - b["pos"][None, :, :]
        d -= np.round(d / L) * L
        match = np.linalg.norm(d, axis=-1).argmin(axis=1)
        return np.array(
            [
                np.abs(d[np.arange(len(match)), match]).max(),
                np.abs(a["vel"] - b["vel"][match]).max(),
                np.abs(a["rho"] - b["rho"][match]).max(),
            ]
        )

    ratio = difference(runs[0], runs[1]) / difference(runs[1], runs[2])
    assert np.all((3.8 < ratio) & (ratio < 4.2)), ratio
