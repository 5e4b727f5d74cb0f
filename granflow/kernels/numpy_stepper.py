"""The numpy reference stepper: one integrator step at a time with ``ContactForces``."""
import copy

from granflow.timestep import step_end_times

MOTION_CHUNK_STEPS = 4096
"""Steps whose base motion the numpy stepper tabulates at once (one vectorised driver call)."""


class TabulatedMotion:
    """A driver's motion at the end times of the coming steps, computed at once: ``motion(t)``
    returns the next tabulated entry when t is its time, and asks the driver otherwise."""

    def __init__(self, driver, times):
        self.driver = driver
        self.times = times
        self.position, self.velocity, self.acceleration = driver.motion(times)
        self.next = 0

    def motion(self, t):
        k = self.next
        if k < len(self.times) and t == self.times[k]:
            self.next = k + 1
            return self.position[k], self.velocity[k], self.acceleration[k]
        return self.driver.motion(t)


class NumpyStepper:
    """Advances a Simulation one integrator step at a time with ``ContactForces`` (the reference).

    Exposes what the frames need: ``elastic_energy`` (J), ``base_position`` (m), ``base_velocity``
    (m/s) of the last force evaluation, and ``neighbour_builds``; ``measures_dissipation``: the
    energy its contacts dissipate is measured (not inferred from the balance); ``writes_output``:
    this process writes the run's outputs (all but the first MPI rank of a LAMMPS run do not).
    """

    measures_dissipation = True
    writes_output = True

    def __init__(self, simulation):
        self.simulation = simulation
        self.forces = simulation.forces
        self.accelerations = simulation.forces  # (x, v, t) -> m/s², no episodes logged: the integrators' start

    @property
    def elastic_energy(self):
        """Elastic energy (J) per replica at the last force evaluation, shape (R,)."""
        return self.forces.elastic_energy()

    @property
    def base_position(self):
        return self.forces.base_position

    @property
    def base_velocity(self):
        return self.forces.base_velocity

    @property
    def neighbour_builds(self):
        return self.forces.neighbours.builds

    def advance(self, steps):
        s, forces = self.simulation, self.forces
        x, v, dt, bound = s.state.coordinates, s.state.rates, s.dt, s.config.run.max_overlap
        driver = forces.driver
        forces.log, forces.commit = s.base_log, True
        try:
            done = 0
            while done < steps:
                chunk = min(MOTION_CHUNK_STEPS, steps - done)
                forces.driver = TabulatedMotion(driver, step_end_times(s.step_count, chunk, dt))
                for _ in range(chunk):
                    s.integrator.step(x, v, s.step_count * dt, dt, forces)
                    s.step_count += 1
                    if forces.dissipation_power is not forces._no_contact:  # else both add exact zeros
                        s.base_work += forces.base_force_total * forces.base_velocity * dt
                        s.lid_work += forces.lid_force_total * forces.base_velocity * dt
                        s.dissipated += forces.dissipation_power * dt
                        s.losses += forces.loss_power * dt
                    if not forces.max_overlap_ratio <= bound:
                        s.fail_overlap(forces.max_overlap_ratio, forces.worst)
                done += chunk
        finally:
            forces.driver = driver
            forces.log, forces.commit = None, False
            s.state.t = s.step_count * dt

    _LAST_EVALUATION = ("base_force", "base_velocity", "base_position", "dissipation_power", "contacts",
                        "base_force_total", "lid_force_total", "max_overlap_ratio", "worst", "loss_power", "_spring_energy")

    def checkpoint(self):
        """The pair list and the last force evaluation's results, for checkpoints."""
        n = self.forces.neighbours
        return {"pairs": (n.first.copy(), n.second.copy(), None if n.reference is None else n.reference.copy(),
                          n.builds),
                "last": {name: copy.deepcopy(getattr(self.forces, name)) for name in self._LAST_EVALUATION},
                "histories": {pair: history.state() for pair, history in self.forces.histories.items()}}

    def restore(self, state):
        """Reload a state from ``checkpoint()``."""
        n = self.forces.neighbours
        n.first, n.second, n.reference, n.builds = state["pairs"]
        for name, value in state["last"].items():
            setattr(self.forces, name, value)
        for pair, saved in state["histories"].items():
            self.forces.histories[pair].restore(saved)
