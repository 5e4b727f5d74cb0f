# A homogeneous granular gas: 500 grains in a fully periodic box, no base, no walls, no gravity.
# Linear spring–dashpot contacts of constant restitution 0.9; the gas cools by Haff's law
# (granflow.analysis.haff; checked by tests/validation/test_haff_law.py).
#   φ = 500 (4/3) π r³ / L³ = 0.0776, Carnahan–Starling g = 1.225, mean free path 2.5 mm;
#   Enskog collision rate ω₀ = 371 s⁻¹ per grain at T₀ = m (1 m/s)²/3; Haff time τ = 6/((1 − e²) ω₀) = 85 ms;
#   the box (30 mm) is 0.41 of the shearing-instability length L_c = 73 mm, so the gas stays homogeneous.
# The 10 ms of settling (3-4 collisions per grain) let the gas forget its start: the Gaussian velocities
# and the inserted positions (no centre within r of a face, so denser inside); the measurement,
# 0.22 s, then spans a decade of cooling, T(t₀) → T(t₀)/10 at t − t₀ = (√10 − 1) τ(T(t₀)) ≈ 0.21 s.
# Max overlap ~0.02 r (k = 2e5 N/m: contact time 16 µs, dt = 0.16 µs).
run:
  duration: 0.22         # s
  settle: 0.01           # s
  dt: auto               # 1/100 of the linear contact time
  seed: 7
cell:
  type: box
  size: [0.03, 0.03, 0.03]   # m: solid fraction 500 (4/3) π r³ / L³ = 0.078
  periodic: [x, y, z]
  base: false
grains:
  count: 500
  radius: 1.0e-3
  density: 2500.0
  initial_speed: 1.0     # m/s RMS
contacts:
  grain_grain: {type: linear, stiffness: 2.0e5, restitution: 0.9, reference_velocity: 1.0}
output:
  path: granular_gas.nc
  interval: 2.0e-3
