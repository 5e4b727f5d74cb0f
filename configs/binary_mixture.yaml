# A binary mixture: 200 small dense grains (radius 1 mm, 2500 kg/m^3, glass-like) and 25 large
# light ones (radius 2 mm, 1000 kg/m^3, plastic-like: 3.2 small grains' mass each), mixed at
# insertion, in a 13 mm-wide cylinder shaken at 15 Hz with Gamma = 4.1. Size and density both
# push the large grains up (size: void filling and convection; density: buoyancy), so the
# segregation index S = 2 (h_large - h_small) / (h_small + h_large) should grow from about 0
# (mixed) to positive values: it goes from +0.23 to +0.61 (see the README). Coulomb friction
# (mu = 0.5) on every pair type.
#
# Contacts as in brazil_nut.yaml: linear springs k = 2000 N/m, restitution 0.8 calibrated per
# species pair at its m_eff, tangential linear_history k_t = 2/7 k; dt = 4 us (t_c / 40 of two
# small grains). Cost: 225 grains x 575,000 steps: 32 s on the compiled backend (about an hour
# on numpy).
run:
  duration: 2.0          # s, measurement window
  settle: 0.3            # s: the bed falls from its insertion column onto the base
  dt: 4.0e-6             # s
  seed: 7
  gravity: 9.81
  max_overlap: 0.2       # share of the smaller radius
  backend: auto
cell:
  radius: 6.5e-3         # 13 mm diameter
grains:
  packing: 0.35          # solid fraction of the insertion column
  species:
    - {name: small, count: 200, radius: 1.0e-3, density: 2500.0, initial_speed: 0.05}
    - {name: large, count: 25, radius: 2.0e-3, density: 1000.0, initial_speed: 0.05}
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
  rms_velocity: 0.3      # m/s: amplitude 4.5 mm, Gamma = 4.1
diagnostics:
  - {type: heat_flux}
  - {type: collision_typing}
  - {type: profiles, height: 0.04}
  - {type: segregation, species_a: small, species_b: large}
output:
  path: binary_mixture.nc
  interval: 0.01         # s between frames
