# Low-frequency study (issue 18), hypothesis 6: the restitution. Kuwabara-Kono's restitution falls
# slowly with the impact speed (e = 0.71 grain-base at 0.54 m/s, higher for the slower impacts of
# grains riding the base); does its velocity dependence, or the grain-base restitution's value,
# make the low-frequency loss?
#   linear_r2.3, linear_r1.15    a linear spring-dashpot on every pair type, whose restitution does
#                                not depend on the speed, with the same restitutions at v_b = 0.54 m/s
#                                (0.68, 0.74, 0.71) and one k = 3.238e4 N/m: the grain-base contact
#                                lasts as long as the elastic Hertz one at 0.54 m/s (42.2 us), as in
#                                contact_law_comparison.yaml (whose notes derive k); dt: auto 0.296 us
#   egb0.5 ... egb0.9            Kuwabara-Kono with the grain-base restitution 0.5, 0.6, 0.8, 0.9 at
#                                0.54 m/s (0.71 as printed is h1_estimators.yaml), at both radii
#   granflow sweep configs/studies/low_frequency/h6_restitution.yaml -o studies/low_frequency/h6_restitution
# SI units. Timing and replicas as h1_estimators.yaml.
# Estimated cost, from measured us/step: about 33 min on 2 free cores (docs/studies/low_frequency.md).
base: ../../sheikh2015.yaml
parameters:
  driver.frequency: [15.0, 20.0, 30.0, 50.0, 100.0, 300.0, 1000.0, 5000.0, 10000.0, 20000.0]   # Hz
variants:
  linear_r2.3:
    contacts.grain_grain: {type: linear, stiffness: 3.238e4, restitution: 0.68, reference_velocity: 0.54}
    contacts.grain_wall:  {type: linear, stiffness: 3.238e4, restitution: 0.74, reference_velocity: 0.54}
    contacts.grain_base:  {type: linear, stiffness: 3.238e4, restitution: 0.71, reference_velocity: 0.54}
  linear_r1.15:
    grains.radius: 1.15e-3
    contacts.grain_grain: {type: linear, stiffness: 3.238e4, restitution: 0.68, reference_velocity: 0.54}
    contacts.grain_wall:  {type: linear, stiffness: 3.238e4, restitution: 0.74, reference_velocity: 0.54}
    contacts.grain_base:  {type: linear, stiffness: 3.238e4, restitution: 0.71, reference_velocity: 0.54}
  egb0.5_r2.3:  {contacts.grain_base.restitution: 0.5}
  egb0.6_r2.3:  {contacts.grain_base.restitution: 0.6}
  egb0.8_r2.3:  {contacts.grain_base.restitution: 0.8}
  egb0.9_r2.3:  {contacts.grain_base.restitution: 0.9}
  egb0.5_r1.15: {grains.radius: 1.15e-3, contacts.grain_base.restitution: 0.5}
  egb0.6_r1.15: {grains.radius: 1.15e-3, contacts.grain_base.restitution: 0.6}
  egb0.8_r1.15: {grains.radius: 1.15e-3, contacts.grain_base.restitution: 0.8}
  egb0.9_r1.15: {grains.radius: 1.15e-3, contacts.grain_base.restitution: 0.9}
fixed:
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
