# Low-frequency study (issue 18), hypothesis 5: the protocol. The paper settles for "10^6 collisions",
# then measures "10^6 grain-base collisions with at least 250 cycles"; it does not say whether its
# windows are whole cycles or where in the cycle the run starts. Here every point starts measuring
# at once (no settling) and measures 276 cycles (at least 0.512 s) from its start phase, so that the
# protocols can be cut from one run's per-interval series afterwards (flux_estimators'
# *_per_interval_per_replica and heat_flux's heat_flux, every output interval of T/32 at 15 Hz; the
# interaction table's start times for windows of a given number of grain-base collisions):
#   [0, 25 T)          no settling, a short measurement
#   [0, 25.5 T)        the same, not whole cycles
#   [0, 250 T)         no settling, 250 cycles
#   [25 T, 275 T)      settled 25 cycles, 250 cycles measured: the reference protocol
#   [25 T, 275.5 T)    settled, not whole cycles
# The start phase phi (driver.phase: z_b = -a (sin(omega t + phi) - 1)): 0, pi/2, pi, 3 pi/2 at the
# printed radius, 0 and pi at r = 1.15 mm. "10^6 grain-base collisions" is out of reach (at 100 Hz
# a 40-grain bed has about 280 per second: an hour of simulated time); windows of 200 and 500
# collisions per replica are cut instead (what the 276 periods at 100 Hz hold).
#   granflow sweep configs/studies/low_frequency/h5_protocol.yaml -o studies/low_frequency/h5_protocol
# SI units. The model as printed otherwise; 4 replicas; output.interval = T 2^n <= 4 ms.
# Estimated cost, from measured us/step: about 20 min on 2 free cores (docs/studies/low_frequency.md).
base: ../../sheikh2015.yaml
parameters:
  driver.frequency: [15.0, 20.0, 30.0, 50.0, 100.0, 300.0, 1000.0, 5000.0, 10000.0, 20000.0]   # Hz
variants:
  r2.3_phase0:      {driver.phase: 0.0}
  r2.3_phase0.5pi:  {driver.phase: 1.5707963267948966}
  r2.3_phase1pi:    {driver.phase: 3.141592653589793}
  r2.3_phase1.5pi:  {driver.phase: 4.71238898038469}
  r1.15_phase0:     {grains.radius: 1.15e-3, driver.phase: 0.0}
  r1.15_phase1pi:   {grains.radius: 1.15e-3, driver.phase: 3.141592653589793}
fixed:
  driver.rms_velocity: 0.54
  run.replicas: 4
  run.settle: 0.0                           # no settling: the windows above are cut afterwards
  output.checkpoint_interval: null          # a sweep reruns an unfinished point whole: no checkpoints
  diagnostics:
    - {type: heat_flux}
    - {type: collision_typing}
    - {type: flux_estimators}
timing:
  duration: {cycles: 276, minimum: 0.512}
  interval: {maximum: 4.0e-3}
