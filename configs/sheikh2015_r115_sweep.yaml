# The sweep of sheikh2015_sweep.yaml (Figure 1: heat flux against base frequency at v_b = 0.54 m/s,
# 16 frequencies log-spaced from 15 Hz to 20 kHz) with the other reading of the radius,
# r = 1.15 mm (2.3 mm diameter, a single layer; PHYSICS.md ambiguity 1).
#   granflow sweep configs/sheikh2015_r115_sweep.yaml -o sweep_r115
# SI units; the rules are those of sheikh2015_sweep.yaml (see the comments there).
base: sheikh2015_r115.yaml
parameters:
  driver.frequency: {start: 15.0, stop: 20000.0, num: 16, spacing: log}   # Hz
fixed:
  driver.rms_velocity: 0.54
  diagnostics:
    - {type: heat_flux, target_stderr: 0.03}   # min_cycles: set by timing.measure
    - {type: collision_typing}
    - {type: profiles}
timing:
  duration: {cycles: 250, minimum: 6.0}
  measure: {cycles: 250, minimum: 1.0}
  settle: {cycles: 20, minimum: 0.5}
  interval: {maximum: 2.0e-3}
