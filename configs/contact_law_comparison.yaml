# The paper's bed (sheikh2015.yaml: 40 grains, r = 2.3 mm, 100 Hz, v_b = 0.54 m/s) with three
# normal contact laws side by side: heat flux, granular temperature profile, collision types.
#   granflow sweep configs/contact_law_comparison.yaml -o laws
#   granflow plot contact-laws laws/summary.nc -o contact_laws.png
# SI units. The variants:
# - kuwabara_kono: the paper's law, K = 1.47e7 N m^-3/2, damping calibrated per pair type to the
#   paper's restitutions at v_b (0.68 grain-grain, 0.74 grain-wall, 0.71 grain-base), as in the base.
# - hertz: elastic Hertz with the same K. The law has no damping, so e = 1 for every pair type and
#   nothing dissipates energy: the bed has no steady state. The grains heat up and the base's net
#   work falls as they do; its flux is that of this transient after the same settling, and it will
#   usually not reach the 3% target (the run goes to the 6 s ceiling).
# - linear: spring-dashpot with one k for every pair type (as the paper has one K), the dashpot
#   calibrated per pair type to the same restitutions. k makes the linear grain-base contact time
#   at 0.54 m/s, with its calibrated e = 0.71 and the force-returns-to-zero end (Schwager-Poschel,
#   granflow.contact.linear.linear_closed_form), equal the elastic Hertz grain-base contact time
#   t_H = 3.2181 (m^2 / (K^2 v))^(1/5) = 42.23 us: e = 0.71 fixes the damping ratio zeta/omega0 =
#   0.117, hence omega0 t_c = 2.9272, so k = m (2.9272 / t_H)^2 = 3.238e4 N/m (pi sqrt(m/k) = 45.3 us
#   undamped). With that k the grain-grain contact (m/2, e = 0.68) lasts 29.6 us (Hertz: 32.0 us).
base: sheikh2015.yaml
variants:
  kuwabara_kono: {}
  hertz:
    contacts.grain_grain: {type: hertz, stiffness: 1.47e7, reference_velocity: 0.54}
    contacts.grain_wall:  {type: hertz, stiffness: 1.47e7, reference_velocity: 0.54}
    contacts.grain_base:  {type: hertz, stiffness: 1.47e7, reference_velocity: 0.54}
  linear:
    contacts.grain_grain: {type: linear, stiffness: 3.238e4, restitution: 0.68, reference_velocity: 0.54}
    contacts.grain_wall:  {type: linear, stiffness: 3.238e4, restitution: 0.74, reference_velocity: 0.54}
    contacts.grain_base:  {type: linear, stiffness: 3.238e4, restitution: 0.71, reference_velocity: 0.54}
fixed:
  driver.frequency: 100.0                  # Hz
  driver.rms_velocity: 0.54                # m/s
  diagnostics:
    - {type: heat_flux, target_stderr: 0.03}   # min_cycles: set by timing.measure
    - {type: collision_typing}
    - {type: profiles}
timing:                                    # as in sheikh2015_sweep.yaml
  duration: {cycles: 250, minimum: 6.0}
  measure: {cycles: 250, minimum: 1.0}
  settle: {cycles: 20, minimum: 0.5}
  interval: {maximum: 2.0e-3}
