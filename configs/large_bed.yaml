# A large vibrated bed (issue 17): 100 000 grains of the r = 1.15 mm reading of the paper's seeds
# (sheikh2015_r115.yaml: m = 6.74 mg) in a cylinder 0.3 m across (about six layers once settled;
# inserted at packing 0.2), vibrated at 50 Hz with v_b = 0.54 m/s RMS (a = 2.43 mm), with Coulomb friction
# on every pair type as sheikh2015_friction.yaml (linear_history, k_t = 1e4 N/m, mu = 0.3), and the
# height profiles of density, velocity and granular temperature; the scale of the beds where
# convection rolls, heaping and segregation appear. SI units.
#   granflow run configs/large_bed.yaml -o large.nc
# (run.threads: auto runs the threaded kernel on every core; the results are the same on any). dt: auto is 0.31 us, so one base
# period (20 ms) is 65 000 steps of 10^5 grains: the durations below are a first look (one period
# settled, one measured); lengthen them for a study. README ("Backends") gives the measured cost.
run:
  duration: 0.02         # s, one base period measured
  settle: 0.02           # s
  dt: auto
  seed: 2015
cell:
  radius: 0.15           # m
grains:
  count: 100000
  radius: 1.15e-3
  mass: 6.74e-6
  initial_speed: 0.3
contacts:
  grain_grain:
    {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.68, reference_velocity: 0.54,
     tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
  grain_wall:
    {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.74, reference_velocity: 0.54,
     tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
  grain_base:
    {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.71, reference_velocity: 0.54,
     tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
integrator:
  type: velocity_verlet
driver:
  type: sine
  frequency: 50.0        # Hz
  rms_velocity: 0.54     # m/s
diagnostics:
  - {type: heat_flux}
  - {type: profiles, height: 0.05}
output:
  path: large_bed.nc
  interval: 2.0e-3       # s between frames (a frame of 10^5 grains is 4.8 MB of positions and velocities)
  checkpoint_interval: 0.01
