# Figure 1 of Sheikh, Manzoor & Ali (2015): the heat flux against the base frequency at a fixed
# RMS base velocity v_b = 0.54 m/s, 16 frequencies log-spaced from 15 Hz to 20 kHz, with the
# printed radius r = 2.3 mm (sheikh2015_r115_sweep.yaml is the same sweep with r = 1.15 mm).
#   granflow sweep configs/sheikh2015_sweep.yaml -o sweep_r230 [--workers N] [--scheduler ADDRESS]
#   granflow plot flux sweep_r230/summary.nc sweep_r115/summary.nc -o fig1.png
# SI units. Each point settles, then measures for at least 250 base cycles and on until the heat
# flux's relative standard error is <= 3% (the heat_flux diagnostic stops the run then), for at
# most max(250 cycles, 6 s): a point whose flux has not reached 3% by then (near 20 kHz, where the
# flux is close to zero) reports the error it has. See granflow/analysis/sweep.py for the rules.
base: sheikh2015.yaml
parameters:
  driver.frequency: {start: 15.0, stop: 20000.0, num: 16, spacing: log}   # Hz
fixed:
  driver.rms_velocity: 0.54                # m/s; the amplitude a = sqrt(2) v_b / omega follows
  diagnostics:
    - {type: heat_flux, target_stderr: 0.03}   # min_cycles: set by timing.measure
    - {type: collision_typing}
    - {type: profiles}
timing:
  duration: {cycles: 250, minimum: 6.0}    # run.duration, the ceiling: max(250 T, 6 s)
  measure: {cycles: 250, minimum: 1.0}     # the heat flux may stop the run after max(250 T, 1 s)
  settle: {cycles: 20, minimum: 0.5}       # run.settle: max(20 T, 0.5 s)
  interval: {maximum: 2.0e-3}              # output.interval = T 2^n <= 2 ms (T/64 = 1.04 ms at 15 Hz,
                                           #   32 T = 1.6 ms at 20 kHz)
