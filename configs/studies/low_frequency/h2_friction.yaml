# Low-frequency study (issue 18), hypothesis 2: friction. The paper does not say its tangential
# force; the reference runs (h1_estimators.yaml) are frictionless, and frictionless grains orbit
# pressed against the side wall (at r = 1.15 mm about 3.7 grains touch it in an average frame of
# the 100 Hz run). Does friction make grains ride the base at low frequency?
#   granflow sweep configs/studies/low_frequency/h2_friction.yaml -o studies/low_frequency/h2_friction
# SI units. Normal law as printed (Kuwabara-Kono, K = 1.47e7 N m^-3/2, damping calibrated to e = 0.68
# grain-grain, 0.74 grain-wall, 0.71 grain-base at 0.54 m/s). Grains are solid spheres (I = 0.4 m r^2).
# Tangential linear_history: k_t = 1.0e4 N/m, no tangential damping, Coulomb limit mu F_n (as
# sheikh2015_friction.yaml; dt: auto = 0.308 us). mindlin: k_t = 8 G* sqrt(R_eff d), G* chosen per
# pair type so that k_t = 1.0e4 N/m at the largest overlap d of that pair's elastic impact at 0.54 m/s
# (as contact_model_comparison.yaml, recomputed for R_eff of r = 1.15 mm):
#   grain-base, grain-wall: R_eff = r = 1.15 mm, d = 7.75 um -> G* = 1.0e4 / (8 sqrt(R_eff d)) = 1.324e7 Pa
#   grain-grain: R_eff = r/2, d = 5.87 um -> G* = 2.152e7 Pa
# Rolling resistance sds as contact_model_comparison.yaml: k_r = 1.0e4 N/m, gamma_r = 0.1 N s/m,
# mu_r = 0.02 (its time scales do not depend on r: m_r = I / r^2 = 0.4 m; dt: auto = 0.270 us).
# The variants (r = 1.15 mm unless named r2.3; "off" for rolling is the mu0.3 variant):
#   mu0.1, mu0.3, mu0.5        linear_history on every pair type
#   mu0.3_base, mu0.3_wall     mu = 0.3 on grain-base alone, on grain-wall alone (frictionless elsewhere)
#   mindlin_mu0.3              mindlin on every pair type
#   mu0.3_rolling              linear_history mu = 0.3 plus rolling resistance on every pair type
#   r2.3_mu0.3                 the printed radius with linear_history mu = 0.3 on every pair type
# Timing as h1_estimators.yaml; 3 replicas per point (frictional steps cost about twice the
# frictionless ones: with 4 the sweep would take ~50 min on 2 cores).
# Estimated cost, from measured us/step: about 39 min on 2 free cores (docs/studies/low_frequency.md).
base: ../../sheikh2015.yaml
parameters:
  driver.frequency: [15.0, 20.0, 30.0, 50.0, 100.0, 300.0, 1000.0, 5000.0, 10000.0, 20000.0]   # Hz
variants:
  mu0.1:
    grains.radius: 1.15e-3
    contacts.grain_grain: {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.68, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.1}}
    contacts.grain_wall:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.74, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.1}}
    contacts.grain_base:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.71, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.1}}
  mu0.3:
    grains.radius: 1.15e-3
    contacts.grain_grain: {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.68, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
    contacts.grain_wall:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.74, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
    contacts.grain_base:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.71, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
  mu0.5:
    grains.radius: 1.15e-3
    contacts.grain_grain: {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.68, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.5}}
    contacts.grain_wall:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.74, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.5}}
    contacts.grain_base:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.71, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.5}}
  mu0.3_base:
    grains.radius: 1.15e-3
    contacts.grain_base:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.71, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
  mu0.3_wall:
    grains.radius: 1.15e-3
    contacts.grain_wall:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.74, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
  mindlin_mu0.3:
    grains.radius: 1.15e-3
    contacts.grain_grain: {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.68, reference_velocity: 0.54,
                           tangential: {type: mindlin, shear_modulus: 2.152e7, damping: 0.0, friction: 0.3}}
    contacts.grain_wall:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.74, reference_velocity: 0.54,
                           tangential: {type: mindlin, shear_modulus: 1.324e7, damping: 0.0, friction: 0.3}}
    contacts.grain_base:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.71, reference_velocity: 0.54,
                           tangential: {type: mindlin, shear_modulus: 1.324e7, damping: 0.0, friction: 0.3}}
  mu0.3_rolling:
    grains.radius: 1.15e-3
    contacts.grain_grain: {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.68, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3},
                           rolling: {type: sds, stiffness: 1.0e4, damping: 0.1, friction: 0.02}}
    contacts.grain_wall:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.74, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3},
                           rolling: {type: sds, stiffness: 1.0e4, damping: 0.1, friction: 0.02}}
    contacts.grain_base:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.71, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3},
                           rolling: {type: sds, stiffness: 1.0e4, damping: 0.1, friction: 0.02}}
  r2.3_mu0.3:
    contacts.grain_grain: {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.68, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
    contacts.grain_wall:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.74, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
    contacts.grain_base:  {type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.71, reference_velocity: 0.54,
                           tangential: {type: linear_history, stiffness: 1.0e4, damping: 0.0, friction: 0.3}}
fixed:
  driver.rms_velocity: 0.54
  run.replicas: 3                           # 3, not 4: 8 frictional variants in the 45 min budget
  output.checkpoint_interval: null          # a sweep reruns an unfinished point whole: no checkpoints
  diagnostics:
    - {type: heat_flux}
    - {type: collision_typing}
    - {type: flux_estimators}
timing:
  duration: {cycles: 256, minimum: 0.512}
  settle: {cycles: 20, minimum: 0.5}
  interval: {maximum: 4.0e-3}
