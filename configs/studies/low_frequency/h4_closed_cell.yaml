# Low-frequency study (issue 18), hypothesis 4: a closed cell. The paper does not say whether its
# cell is open; a lid turns the grains that the base throws high at low frequency (a = 8.1 mm at
# 15 Hz) back into the bed. r = 1.15 mm, where the bed (one layer) fits under every lid:
#   moving20, moving30, moving40   a lid moving with the base, 20, 30, 40 mm above it
#   fixed10, fixed20, fixed30      a fixed lid 10, 20, 30 mm above the top of the base's stroke
#                                  (so its height above the base's lowest position grows with a)
# The open cell is h1_estimators.yaml's r1.15 variant.
#   granflow sweep configs/studies/low_frequency/h4_closed_cell.yaml -o studies/low_frequency/h4_closed_cell
# SI units. The model as printed otherwise (Kuwabara-Kono, frictionless); contacts.grain_lid takes
# grain_wall's model (e = 0.74 at 0.54 m/s). A moving lid works on the grains: the energy balance
# counts it, and flux_estimators reports boundary_heat_flux (base + lid work) and
# boundary_net_heat_flux beside the base-only estimators. Timing and replicas as h1_estimators.yaml.
# Estimated cost, from measured us/step: about 17 min on 2 free cores (docs/studies/low_frequency.md).
base: ../../sheikh2015.yaml
parameters:
  driver.frequency: [15.0, 20.0, 30.0, 50.0, 100.0, 300.0, 1000.0, 5000.0, 10000.0, 20000.0]   # Hz
variants:
  moving20: {cell.lid: {height: 0.02, moves_with_base: true}}
  moving30: {cell.lid: {height: 0.03, moves_with_base: true}}
  moving40: {cell.lid: {height: 0.04, moves_with_base: true}}
  fixed10:  {cell.lid: {height: 0.01, moves_with_base: false}}
  fixed20:  {cell.lid: {height: 0.02, moves_with_base: false}}
  fixed30:  {cell.lid: {height: 0.03, moves_with_base: false}}
fixed:
  grains.radius: 1.15e-3
  driver.rms_velocity: 0.54
  run.replicas: 4
  output.checkpoint_interval: null          # a sweep reruns an unfinished point whole: no checkpoints
  diagnostics:
    - {type: heat_flux}
    - {type: collision_typing}
    - {type: flux_estimators}
timing:
  duration: {cycles: 256, minimum: 0.512}
  settle: {cycles: 20, minimum: 0.5}
  interval: {maximum: 4.0e-3}
