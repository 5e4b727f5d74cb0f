# Low-frequency study (issue 18), hypothesis 7: v_b read as the peak base speed. The paper's
# v_b = 0.54 m/s is called the RMS base velocity (a = sqrt(2) v_b / omega); read as the peak speed
# a omega = 0.54 m/s the RMS is 0.54 / sqrt(2) = 0.381838 m/s, the amplitude 1/sqrt(2) as large
# (5.73 mm at 15 Hz). The single-particle analysis (granflow single-particle) found the paper's
# 0.6 v_b onset of extended type II collisions under that reading. Both radii. The contact
# dampings stay calibrated at 0.54 m/s (the restitution targets are at "v_b", the number 0.54
# whatever it names). The RMS reading is h1_estimators.yaml.
#   granflow sweep configs/studies/low_frequency/h7_peak_velocity.yaml -o studies/low_frequency/h7_peak_velocity
# SI units. Timing and replicas as h1_estimators.yaml.
# Estimated cost, from measured us/step: about 7 min on 2 free cores (docs/studies/low_frequency.md).
base: ../../sheikh2015.yaml
parameters:
  driver.frequency: [15.0, 20.0, 30.0, 50.0, 100.0, 300.0, 1000.0, 5000.0, 10000.0, 20000.0]   # Hz
variants:
  peak_r2.3:  {}
  peak_r1.15: {grains.radius: 1.15e-3}
fixed:
  driver.rms_velocity: 0.381838             # m/s: a peak base speed a omega of 0.54 m/s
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
