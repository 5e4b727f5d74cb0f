"""Cells as components, in the engine on both backends: periodic boxes (momentum, a collision
across a face, a grain crossing a face), lids (an elastic bounce, the balance with a lid moving
with the base), numpy/numba agreement in every built-in cell (with friction, species and
replicas), a resumed periodic run, and bad cell input on one line."""
import numpy as np
import pytest

from granflow.config import load_config
from granflow.geometry import initial_bed
from granflow.simulation import Simulation
from tests.conftest import CONFIGS
from tests.integration.test_edges import interrupted  # noqa: F401 (a fixture)
from tests.integration.test_friction import frictional_overrides
from tests.integration.test_species_bed import backends_agree, contact_duration, lowered_onto_the_base
from tests.unit.test_config import cli_error

GAS = CONFIGS / "granular_gas.yaml"
R115 = CONFIGS / "sheikh2015_r115.yaml"
RISING = "driver.phase=3.141592653589793"
"""The sine base rising at t = 0 (into a bed lowered onto it)."""
BOX = "cell={type: box, size: [0.03, 0.025]}"
PERIODIC_XY = "cell={type: box, size: [0.03, 0.03], periodic: [x, y]}"
MOVING_LID = "cell={radius: 9.0e-3, lid: {height: 0.02, moves_with_base: true}}"
ELASTIC = "{type: linear, stiffness: 2.0e5, damping: 0.0, reference_velocity: 1.0}"


def gas(backend, *overrides):
    """The granular gas of ``configs/granular_gas.yaml`` on ``backend``."""
    return Simulation(load_config(GAS, [f"run.backend={backend}", *overrides]))


def momentum_drift(simulation, steps):
    """|ΔΣ m v| over ``steps`` steps, relative to Σ m |v| at the start."""
    s = simulation
    scale, start = float(s.state.mass @ np.linalg.norm(s.state.velocity, axis=1)), s.state.momentum().copy()
    s.start_integrator()
    s.advance(steps)
    return float(np.abs(s.state.momentum() - start).max()) / scale


@pytest.mark.parametrize("law", [ELASTIC, "{type: linear, stiffness: 2.0e5, restitution: 0.9, reference_velocity: 1.0}"])
def test_a_periodic_gas_conserves_momentum(backend, law):
    simulation = gas(backend, f"contacts.grain_grain={law}", "grains.initial_speed=3.0")
    assert momentum_drift(simulation, 3000) < 1e-12
    assert simulation.stepper.neighbour_builds > 1 and np.ptp(simulation.state.position) > 0.03  # grains crossed faces


def two_grains(backend, centre):
    """Two grains (r = 1 mm) in a fully periodic 1 cm box, 0.123456 mm apart along x around
    ``centre`` (m; ±5 mm is the box's face), approaching at 0.5 m/s (they touch between steps,
    not at a step: then both runs take their first overlapping step at the same time)."""
    s = gas(backend, "grains.count=2", "cell.size=[0.01, 0.01, 0.01]", "run.dt=1.0e-7")
    s.state.position = [[centre - 1.061728e-3, 0.0, 0.005], [centre + 1.061728e-3, 0.0, 0.005]]
    s.state.velocity = [[0.25, 0.0, 0.0], [-0.25, 0.0, 0.0]]
    return s


def collide(simulation):
    """(contact time (s), velocities after it) of the two grains (``contact_duration``, their
    separation taken between nearest images)."""
    s = simulation
    first, second = np.array([0]), np.array([1])
    duration, _ = contact_duration(s, lambda x: float(np.linalg.norm(s.forces.neighbours.displacement(x, first, second))))
    return duration, s.state.velocity.copy()


def test_a_pair_across_a_periodic_face_collides_as_away_from_it(backend):
    inside, across = collide(two_grains(backend, 0.0)), collide(two_grains(backend, 0.005))
    assert across[0] == pytest.approx(inside[0], rel=1e-9)
    assert np.abs(across[1] - inside[1]).max() <= 1e-9 * 0.25 and across[1][0, 0] == pytest.approx(-0.25 * 0.9, rel=1e-3)


def test_a_grain_crossing_a_face_keeps_its_velocity_and_is_written_wrapped(backend, tmp_path):
    s = gas(backend, "grains.count=1", "cell.size=[0.01, 0.01, 0.01]", "run.settle=0", "run.duration=0.02",
            "output.interval=0.001", f"output.path={tmp_path / 'one.nc'}")
    s.state.position, s.state.velocity = [[0.004, 0.0, 0.005]], [[1.0, 0.3, -0.2]]
    s.run(progress=False)
    assert s.state.velocity.tolist() == [[1.0, 0.3, -0.2]] and s.state.position[0, 0] > 0.02  # unwrapped inside
    import netCDF4

    with netCDF4.Dataset(tmp_path / "one.nc") as ds:
        position, image, time = ds["position"][:, 0], ds["image"][:, 0], ds["time"][:]
    low = np.array([-0.005, -0.005, 0.0])  # the box: x, y in [−L/2, L/2), z in [0, L)
    assert (position >= low).all() and (position < low + 0.01).all()
    assert image[-1].tolist() == [2, 1, 0]  # x 0.024 m, y 0.006 m, z 0.001 m when unwrapped
    assert np.allclose(position + image * 0.01, [[0.004 + t, 0.3 * t, 0.005 - 0.2 * t] for t in time], atol=1e-12)


def test_a_grain_bouncing_between_base_and_a_fixed_lid_keeps_its_energy(backend):
    law = "{type: hertz, stiffness: 1.47e7, reference_velocity: 1.0}"
    config = load_config(CONFIGS / "sheikh2015.yaml", [
        f"run.backend={backend}", "grains.count=1", "cell={radius: 9.0e-3, side_wall: false, lid: {height: 0.01}}",
        "driver={type: static}", "run.dt=1e-7", *(f"contacts.{pair}={law}" for pair in ("grain_grain", "grain_base")),
        f"contacts.grain_lid={law}"])
    s = Simulation(config)
    s.state.position, s.state.velocity = [[0.0, 0.0, 0.005]], [[0.0, 0.0, 1.5]]
    s.start_integrator()
    start, turns = sum(e[0] for e in s.energies()), []
    for _ in range(1000):  # 10 ms: about three legs between base and lid
        z, w = s.state.position[0, 2], s.state.velocity[0, 2]
        s.advance(100)
        if w > 0.0 > s.state.velocity[0, 2]:
            turns.append(z)
    assert turns and max(turns) < 0.008, "the grain turned at the lid (10 mm up), not under gravity (0.12 m)"
    assert s.dissipated[0] == 0.0 and abs(sum(e[0] for e in s.energies()) / start - 1.0) < 1e-5  # O(dt²) in contact


def test_a_lid_moving_with_the_base_works_on_the_bed_and_the_balance_closes(tmp_path):
    config = load_config(R115, [MOVING_LID, "run.settle=0.02", "run.duration=0.1", "output.interval=0.01",
                                "diagnostics=[]", f"output.path={tmp_path / 'lid.nc'}"])
    summary = Simulation(config).run(progress=False)
    assert summary["total_lid_work"] != 0.0 and summary["dissipated_energy_grain_lid_normal"] > 0.0
    assert abs(summary["energy_balance_residual"]) < 1e-3


def test_a_lid_moving_with_the_base_holds_the_bed_whatever_the_stroke():
    """At 15 Hz the stroke (16.2 mm) is most of the lid's 20 mm: the bed is inserted between the
    base where it is at t = 0 and the lid above it, not above the top of the stroke."""
    config = load_config(R115, [MOVING_LID, "driver.frequency=15"])
    assert config.driver.stroke > 0.015
    position, _, radius, _, _ = initial_bed(config, 1)
    base = config.driver.scalar_motion(0.0)[0]
    assert np.all(position[:, 2] - radius >= base) and np.all(position[:, 2] + radius <= base + 0.02)


def lidded(load_paper, backend):
    """The r = 1.15 mm bed under a lid moving with the base, one grain sent up into the lid."""
    s = lowered_onto_the_base(Simulation(load_config(R115, [f"run.backend={backend}", MOVING_LID, "run.settle=0",
                                                             RISING, *frictional_overrides()])))
    s.state.position[0] = [0.0, 0.0, 0.02 + s.driver.motion(0.0)[0] - 1.16e-3]
    s.state.velocity[0] = [0.1, 0.0, 0.8]
    return s


@pytest.mark.parametrize("cell, extra", [
    (BOX, ()),
    (BOX, tuple(frictional_overrides())),
    (PERIODIC_XY, ("run.replicas=2",)),
    (PERIODIC_XY, tuple(frictional_overrides())),
], ids=["box", "box-friction", "periodic-replicas", "periodic-friction"])
def test_both_backends_agree_in_a_box(load_paper, cell, extra):
    def make(backend):
        return lowered_onto_the_base(Simulation(load_paper(cell, f"run.backend={backend}", "run.settle=0",
                                                           "grains.initial_speed=2.0", "grains.packing=0.1", *extra)))

    reference = backends_agree(make, rotating=bool(extra) and "replicas" not in extra[0])
    if "periodic" not in cell:
        assert reference.losses[0, 1, 0] > 0.0, "grains touched the box's walls"


def test_both_backends_agree_under_a_moving_lid(load_paper):
    reference = backends_agree(lambda backend: lidded(load_paper, backend), rotating=True)
    assert reference.losses[0, 3, 0] > 0.0 and reference.lid_work[0] != 0.0


def test_both_backends_agree_in_a_periodic_gas():
    reference = backends_agree(lambda backend: gas(backend, "grains.count=200"), base=False)
    assert reference.losses[0, 0, 0] > 0.0


def test_species_in_a_periodic_box(load_paper):
    species = ("grains=[{name: small, count: 30, radius: 1.0e-3, density: 1100.0}, "
               "{name: large, count: 4, radius: 2.0e-3, density: 1100.0}]")
    reference = backends_agree(lambda backend: lowered_onto_the_base(Simulation(load_paper(
        PERIODIC_XY, species, f"run.backend={backend}", "run.settle=0", RISING))))
    assert reference.state.species.max() == 1


def test_a_killed_periodic_run_resumes_bit_for_bit(tmp_path, interrupted):
    from granflow.cli import main

    args = ["--set", "run.duration=0.004", "--set", "output.interval=0.001", "--set", "output.checkpoint_interval=0.001",
            "--set", "grains.count=100"]
    assert main(["run", str(GAS), "-o", str(tmp_path / "whole.nc"), *args]) == 0
    interrupted(tmp_path / "cut.nc", *args, config=GAS)
    assert main(["run", str(GAS), "-o", str(tmp_path / "cut.nc"), *args, "--resume"]) == 0
    import netCDF4

    with netCDF4.Dataset(tmp_path / "whole.nc") as whole, netCDF4.Dataset(tmp_path / "cut.nc") as cut:
        for name in ("position", "velocity", "image", "dissipated_energy"):
            assert np.array_equal(whole[name][:], cut[name][:]), name


@pytest.mark.parametrize("overrides, start", [
    (["cell={type: box, size: [0.004, 0.03]}"], "cell.size.0: 0.004 m is not wider than a grain"),
    (["cell={type: box, size: [0.03, 0.03], periodic: [x]}", "grains.radius=8e-3", "grains.count=2"],
     "cell.size.0: the periodic side 0.03 m is shorter than twice the pair cutoff"),
    (["cell={radius: 9.0e-3, lid: {height: 0.01}}"], "cell.lid.height: 0.01 m is too low to hold the bed"),
    (["cell={type: box, size: [0.03, 0.03], periodic: [x, w]}"], "cell.periodic.1: unknown axis 'w'"),
    (["cell={type: box, size: [0.03, 0.03, 0.03], periodic: [x]}"], "cell.size: give [Lx, Ly, Lz] exactly when z"),
    (["cell={type: box, size: [0.03, 0.03, 0.03], periodic: [x, y, z]}"], "cell.base: a box periodic in z has no base"),
    (["cell={type: box, size: [0.03, 0.03], periodic: [x, y], lid: {height: 0.05}}", "contacts.grain_wall=null"],
     "contacts.grain_lid: missing (the cell has a lid; it defaults to contacts.grain_wall)"),
])
def test_bad_cell_input_is_one_line_naming_the_key(capsys, tmp_path, overrides, start):
    argv = ["run", str(CONFIGS / "sheikh2015.yaml"), "-o", str(tmp_path / "bad.nc")]
    line = cli_error(capsys, *argv, *(item for override in overrides for item in ("--set", override)))
    assert line.startswith(f"granflow: error: {start}"), line
