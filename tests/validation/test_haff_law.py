"""Long statistical check (run with ``pytest --validation``): Haff's law. A gas of smooth inelastic
spheres in a fully periodic box (configs/granular_gas.yaml: no gravity, walls or base) cools as

    T(t) = T₀ / (1 + (t − t₀)/τ)²,    1/τ = (1 − e²) ω(T₀) / 6,
    ω(T) = 4 √π g(φ) n σ² √(T/m),     g(φ) = (1 − φ/2)/(1 − φ)³,

from dT/dt = −(1 − e²) ω(T) T / 3: each grain collides ω times per second (the Enskog rate, with
the Carnahan–Starling contact value g at the box's solid fraction φ = n π σ³/6) and a collision
takes (1 − e²) T on average, out of the 3T/2 per grain (T = ⟨m |v − ⟨v⟩|²⟩/3 in J, each
replica's own mean velocity removed). Sources: P. K. Haff, J. Fluid Mech. 134, 401 (1983);
N. V. Brilliantov & T. Pöschel, *Kinetic Theory of Granular Gases* (Oxford, 2004); the Enskog
cooling rate of V. Garzó & J. W. Dufty, Phys. Rev. E 59, 5895 (1999); the derivation, step by
step, in ``granflow.analysis.haff``.

The claim: over the first decade of cooling on the Haff curve (T₀ → T₀/10, that is
t − t₀ ≤ (√10 − 1) τ), the measured temperature, averaged over ``REPLICAS`` independent boxes, is
T_Haff within 5 % at every output frame, with nothing fitted: n, σ, m and e are the config's, T₀
each replica's measured temperature at t₀, and τ follows from them. The assumptions of the law
are checked, not assumed: every side of the box is below the critical length of the shearing
instability (``haff.critical_length``: a larger box grows vortices, then clusters), and e ≥ 0.9
with the linear spring–dashpot, whose restitution (calibrated for a binary impact) does not
depend on the impact speed, so e is a constant as the theory takes it.

t₀ is the end of the config's ``run.settle`` (10 ms, 3-4 collisions per grain), not t = 0. Two
things in the start are not the homogeneous cooling state the law describes, and both relax
within a few collisions: the velocities are drawn Gaussian (the cooling state's distribution has
a small Sonine coefficient a₂ = −0.015 at e = 0.9); and the insertion puts no centre within r of
a face, periodic ones too, so the inside starts some 20 % denser and collides more often until
free flight fills those slabs (the measured cooling rate over the first 10 ms is 1.03 ± 0.02 of
the formula's, 16 replicas). Haff's law forgets its initial temperature (T → 36/((1 − e²)² ω̂² t²)
for ω = ω̂ √T), so starting the clock later tests the same law. (Started at t = 0 instead, the
ratio stays within [0.992, 1.015]: the exclusion is not what makes the check pass.)

Measured (seed 7, 8 replicas, numba): T_sim/T_Haff between 1.000 and 1.015 over the decade, the
replica scatter of the ratio 1-3 % per replica. The gas cools about 1 % slower than the formula:
the slope of T^(-1/2) against t, which Haff's law makes (1 − e²) ω̂/6, is 0.991 ± 0.003 of it
over four independent 8-replica runs (seeds 7 and 101 at k = 2e5 N/m, and k = 8e5 and 5e4, which
show no trend with the contact duration t_c); the Sonine correction of the cooling state accounts
for 0.3 % of it (ζ (1 + 3a₂/16)), velocity correlations beyond molecular chaos plausibly for the
rest. Run:

    python3 -m pytest -q -p no:xdist --validation tests/validation/test_haff_law.py -s
"""
import numpy as np
import pytest

from granflow.analysis import haff
from granflow.io.netcdf_reader import read_dataset
from granflow.simulation import Simulation

pytestmark = pytest.mark.validation
REPLICAS = 8
TOLERANCE = 0.05
"""|T_sim/T_Haff − 1| allowed at every frame of the decade."""


def test_the_gas_cools_by_haffs_law(tmp_path):
    pytest.importorskip("numba")
    from granflow.config import load_config
    from tests.conftest import CONFIGS

    config = load_config(CONFIGS / "granular_gas.yaml", [f"run.replicas={REPLICAS}", "run.backend=numba"])
    contact = config.pair_models["grain_grain"].default
    assert contact.law.name == "linear"
    restitution = contact.restitution
    assert restitution >= 0.9
    assert config.cell.periods == tuple(config.cell.size) and not config.run.gravity
    count, radius = config.grains.count, config.grains.species[0].radius
    volume = float(np.prod(config.cell.size))
    density, diameter = count / volume, 2.0 * radius

    summary = Simulation(config).run(output=tmp_path / "gas.nc")
    _, data = read_dataset(tmp_path / "gas.nc", ("time", "velocity", "grain_mass", "grain_replica"))
    time, velocity = np.asarray(data["time"].value), np.asarray(data["velocity"].value)
    mass, replica = np.asarray(data["grain_mass"].value), np.asarray(data["grain_replica"].value)
    assert np.all(mass == mass[0]) and summary["replicas"] == REPLICAS
    m = float(mass[0])
    critical = haff.critical_length(density, diameter, m, restitution)
    assert max(config.cell.size) < critical

    temperature = np.array([[haff.granular_temperature(frame[replica == r], mass[replica == r])
                             for r in range(REPLICAS)] for frame in velocity])  # J, (frames, replicas)
    start = temperature[0]
    tau = haff.haff_time(density, diameter, start, m, restitution)  # s, per replica
    elapsed = time - time[0]
    theory = haff.haff_temperature(elapsed[:, None], start, tau)
    ratio = temperature.mean(axis=1) / theory.mean(axis=1)
    spread = (temperature / theory).std(axis=1, ddof=1)
    decade = theory.mean(axis=1) >= start.mean() / 10.0
    covered = elapsed[decade][-1]

    print(f"\nphi = {haff.solid_fraction(density, diameter):.4f}, g = "
          f"{haff.carnahan_starling_contact(haff.solid_fraction(density, diameter)):.4f}, e = {restitution}, "
          f"box {max(config.cell.size) * 1e3:g} mm < L_c = {critical * 1e3:.1f} mm; "
          f"tau = {tau.mean() * 1e3:.2f} ms, decade at t - t0 = {haff.decade_time(tau.mean()) * 1e3:.1f} ms")
    print("  t - t0 (ms)   T_sim/T0   T_Haff/T0   T_sim/T_Haff   (replica spread)")
    for k in range(0, len(time), max(1, len(time) // 12)):
        print(f"  {elapsed[k] * 1e3:10.1f}   {temperature[k].mean() / start.mean():8.4f}   "
              f"{theory[k].mean() / start.mean():9.4f}   {ratio[k]:12.4f}   ({spread[k]:.4f})")
    worst = int(np.argmax(np.abs(ratio[decade] - 1.0)))
    print(f"  over the decade: T_sim/T_Haff in [{ratio[decade].min():.4f}, {ratio[decade].max():.4f}], "
          f"worst at t - t0 = {elapsed[decade][worst] * 1e3:.1f} ms")

    assert covered >= haff.decade_time(tau.mean()) - (time[1] - time[0])  # the run spans the whole decade
    assert np.all(np.abs(ratio[decade] - 1.0) < TOLERANCE)
