# The Brazil-nut effect: one large intruder (radius 3 mm, radius ratio 3) at the bottom of a
# bed of 400 small grains (radius 1 mm), both glass-like (2500 kg/m^3; the intruder weighs 27
# small grains), in a 13 mm-wide cylinder shaken at 15 Hz with Gamma = a w^2 / g = 4.1
# (a = 4.5 mm). The bed is about ten small-grain layers (21 mm) deep. Coulomb friction
# (mu = 0.5) on every pair type drives the side-wall convection rolls that carry the intruder
# up the axis (Knight, Jaeger & Nagel, PRL 70, 3728 (1993)); without it the rise is far slower.
#
# Soft contacts keep the run affordable: linear springs k = 2000 N/m (contact time 161 us
# between small grains, overlaps below 10% of a radius), restitution 0.8 calibrated per species
# pair at its m_eff, tangential linear_history k_t = 2/7 k. dt = 4 us = t_c / 40 (dt: auto would
# take t_c / 100). Seed 141 inserts the intruder lowest (insertion places the largest grain
# first; its height is that seed's third draw), so it lands on the base and the bed on it.
# Cost: 401 grains x 575,000 steps: 134 s on the compiled backend, its compilation included
# (about 1 h 45 min on numpy). The README's "Species and segregation" shows the run: the
# intruder reaches the surface 0.81 s into the measurement and stays on top.
run:
  duration: 2.0          # s, measurement window
  settle: 0.3            # s: the bed falls from its insertion column onto the base
  dt: 4.0e-6             # s
  seed: 141
  gravity: 9.81
  max_overlap: 0.2       # share of the smaller radius (intruder-base impacts reach ~0.1)
  backend: auto
cell:
  radius: 6.5e-3         # 13 mm diameter
grains:
  packing: 0.35          # solid fraction of the insertion column (0.13 m tall: the bed lands in 0.17 s)
  species:
    - {name: small, count: 400, radius: 1.0e-3, density: 2500.0, initial_speed: 0.05}
    - {name: intruder, count: 1, radius: 3.0e-3, density: 2500.0, initial_speed: 0.05}
contacts:
  grain_grain:
    {type: linear, stiffness: 2000.0, restitution: 0.8, reference_velocity: 0.5,
     tangential: {type: linear_history, stiffness: 570.0, damping: 0.0, friction: 0.5}}
  grain_wall:
    {type: linear, stiffness: 2000.0, restitution: 0.8, reference_velocity: 0.5,
     tangential: {type: linear_history, stiffness: 570.0, damping: 0.0, friction: 0.5}}
  grain_base:
    {type: linear, stiffness: 2000.0, restitution: 0.8, reference_velocity: 0.5,
     tangential: {type: linear_history, stiffness: 570.0, damping: 0.0, friction: 0.5}}
integrator:
  type: velocity_verlet
driver:
  type: sine
  frequency: 15.0        # Hz
  rms_velocity: 0.3      # m/s: amplitude a = sqrt(2) v / w = 4.5 mm, Gamma = 4.1
diagnostics:
  - {type: heat_flux}
  - {type: collision_typing}
  - {type: profiles, height: 0.04}
  - {type: segregation, intruder: intruder}
output:
  path: brazil_nut.nc
  interval: 0.01         # s between frames
