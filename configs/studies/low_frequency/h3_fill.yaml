# Low-frequency study (issue 18), hypothesis 3: the fill. The paper's 40 grains; does a heavier bed
# make grains ride the base at low frequency (the bed's weight on the bottom layer holds it down
# while the base rises)? 40, 80, 160 and 320 grains at r = 1.15 mm (40 grains: one layer of the
# 18 mm cell; 320: about eight), mass 6.74 mg each as printed.
#   granflow sweep configs/studies/low_frequency/h3_fill.yaml -o studies/low_frequency/h3_fill
# SI units. The model as printed otherwise (sheikh2015.yaml: Kuwabara-Kono, frictionless, open
# cylinder). The replicas fall as the bed grows so that each point costs about the same (the step's
# cost grows with the grains): 4 x 40, 4 x 80, 2 x 160, 2 x 320 (at least 2, for a scatter error);
# the larger beds have proportionally more grain-base collisions per run. The r = 2.3 mm reading
# (40 grains are already ~3 layers there) is not swept: its bed is the 120-grain-equivalent of this
# one. Timing as h1_estimators.yaml.
# Estimated cost, from measured us/step: about 31 min on 2 free cores (docs/studies/low_frequency.md).
base: ../../sheikh2015.yaml
parameters:
  driver.frequency: [15.0, 20.0, 30.0, 50.0, 100.0, 300.0, 1000.0, 5000.0, 10000.0, 20000.0]   # Hz
variants:
  n40:  {grains.count: 40,  run.replicas: 4}
  n80:  {grains.count: 80,  run.replicas: 4}
  n160: {grains.count: 160, run.replicas: 2}
  n320: {grains.count: 320, run.replicas: 2}
fixed:
  grains.radius: 1.15e-3
  driver.rms_velocity: 0.54
  output.checkpoint_interval: null          # a sweep reruns an unfinished point whole: no checkpoints
  diagnostics:
    - {type: heat_flux}
    - {type: collision_typing}
    - {type: flux_estimators}
timing:
  duration: {cycles: 256, minimum: 0.512}
  settle: {cycles: 20, minimum: 0.5}
  interval: {maximum: 4.0e-3}
