# Low-frequency study (issue 18), hypothesis 1: the estimators. The model as printed (sheikh2015.yaml:
# 40 grains, Kuwabara-Kono, frictionless, open cylinder) at both readings of the radius, with every
# heat-flux estimator of the flux_estimators diagnostic beside the collision typing: does the paper's
# ~30% loss below 50 Hz appear in one of the forms a reader could have computed (gross base work,
# net of the grain-base dissipation, collision-based 1/2 m (v_out^2 - v_in^2) over interactions or
# over their first contact only, with or without the work against gravity while carried)?
#   granflow sweep configs/studies/low_frequency/h1_estimators.yaml -o studies/low_frequency/h1_estimators
# (see docs/studies/low_frequency.md for the whole study and its figures)
# SI units. Each point: 4 replicas (run.replicas: independent beds, seeds 2015..2018, under one
# base; the *_replica_stderr columns are their scatter / sqrt(4)), settles max(20 T, 0.5 s), then
# measures max(256 T, 0.512 s): a fixed length (no target_stderr stop), so every point has >= 256
# cycles. output.interval = T 2^n <= 4 ms (T/32 at 15 Hz, 64 T at 20 kHz): block means span whole
# cycles, and 256 T and 0.512 s are whole numbers of intervals at every frequency of the list.
# Why 0.512 s and not more at high frequency: a bed resting on a 10-20 kHz base has one grain-base
# contact episode per bottom grain and cycle, which collision_typing keeps in memory (about 1.5 kB
# each: ~10^6 per point here); the replicas give the error bars.
# Estimated cost, from measured us/step: about 7 min on 2 free cores (docs/studies/low_frequency.md).
base: ../../sheikh2015.yaml
parameters:
  driver.frequency: [15.0, 20.0, 30.0, 50.0, 100.0, 300.0, 1000.0, 5000.0, 10000.0, 20000.0]   # Hz
variants:
  r2.3: {}                                  # the printed radius: about three layers
  r1.15: {grains.radius: 1.15e-3}           # 2.3 mm read as the diameter: a single layer
fixed:
  driver.rms_velocity: 0.54                 # m/s, RMS: a = sqrt(2) v_b / omega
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
