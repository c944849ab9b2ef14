"""Blow-up detection in one place: the solver's health flags (non-finite values, particles leaving the domain,
wall crossings), the limits of ``stop_if`` (density deviation, dt collapse) and the growth of the energy budget."""

from pathlib import Path

from . import output


class Monitor:
    """Checks each diagnostics row; the first problem found is the run's error."""

    def __init__(self, cfg, solver, previous: Path | None = None):
        self.stop, self.solver = cfg.stop_if, solver
        self.budget = EnergyBudget(previous)

    def check(self, row: dict):
        """None while the state of ``row`` (the solver's last ``diagnostics``) is usable, else what went wrong."""
        self.budget.record(row)
        return (
            self.solver.health()
            or limits_crossed(self.stop, self.solver.row_clock, row)
            or self.budget.growth_error(self.stop.energy_growth, row["t"])
        )

    def finish(self) -> dict:
        return self.budget.finish()


def limits_crossed(stop, clock, row):
    if row["max_density_deviation"] > stop.density_deviation:
        return (
            f"density deviation {row['max_density_deviation']:.3g} exceeds stop_if.density_deviation = "
            f"{stop.density_deviation:g} at t = {clock.t:.6g}"
        )
    if clock.dt_limit != "fixed" and clock.steps > 0 and clock.dt < stop.dt_fraction * clock.dt0:
        return (
            f"time step collapsed to {clock.dt:.3g} s (initial {clock.dt0:.3g} s, limited by "
            f"{clock.dt_limit}) at t = {clock.t:.6g}"
        )
    return None


class EnergyBudget:
    """E_kin + E_pot + E_int - (viscous work) - (delta-SPH work) is constant for a closed system without inflow
    or moving walls: its drift over the energy that moved (max E_kin, max |E_pot - E_pot(0)|) is the closure."""

    def __init__(self, previous: Path | None = None):
        self.first = self.last = None  # rows by name: budget, kinetic, potential
        self.max_kinetic = self.max_potential_change = 0.0
        if previous is not None:
            old = output.read_csv(previous)
            for n in range(len(old["t"])):
                self.record({k: float(old[k][n]) for k in ("budget", "kinetic", "potential")})

    def record(self, row: dict) -> None:
        self.last = {k: row[k] for k in ("budget", "kinetic", "potential")}
        if self.first is None:
            self.first = self.last
        self.max_kinetic = max(self.max_kinetic, self.last["kinetic"])
        self.max_potential_change = max(
            self.max_potential_change, abs(self.last["potential"] - self.first["potential"])
        )

    def _scale(self) -> float:
        return max(self.max_kinetic, self.max_potential_change, 1e-300)

    def growth_error(self, limit: float, t: float):
        """A message when the budget has gained more than ``limit`` times the energy that moved: energy created
        by an instability (an unstable time step, say), which no physical term can supply."""
        gain = (self.last["budget"] - self.first["budget"]) / self._scale()
        if gain > limit:
            return (
                f"the energy budget grew by {gain:.3g} x the energy that moved (stop_if.energy_growth = "
                f"{limit:g}) at t = {t:.6g}: an instability"
            )
        return None

    def finish(self) -> dict:
        if self.first is None:
            return {}
        scale = self._scale()
        return {"energy_budget_closure": abs(self.last["budget"] - self.first["budget"]) / scale, "energy_scale": scale}
