# The paper's 40-grain bed driven by separated taps instead of a sine: a 10 ms raised-cosine
# bump of peak acceleration 5 g every 100 ms. SI units.
run:
  duration: 1.0
  settle: 0.2
  dt: auto
  seed: 7
cell:
  radius: 9.0e-3
grains:
  count: 40
  radius: 2.3e-3
  mass: 6.74e-6
  initial_speed: 0.3
contacts:
  grain_grain: {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.68, reference_velocity: 0.54}
  grain_wall:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.74, reference_velocity: 0.54}
  grain_base:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.71, reference_velocity: 0.54}
driver:
  type: tapping
  shape: raised_cosine
  tap_duration: 0.01       # s
  interval: 0.1            # s between tap starts
  peak_acceleration: 49.05 # m/s^2 (5 g)
diagnostics:
  - {type: heat_flux}
  - {type: collision_typing}
output:
  path: tapping.nc
  interval: 1.0e-3
