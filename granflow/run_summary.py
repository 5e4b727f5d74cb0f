"""The columns of a run's own summary (besides its diagnostics' and its driver's), declared once:
the run writes them (``Simulation._summary``, ``granflow.energy_balance``) and a sweep tabulates
them (``granflow.analysis.sweep_summary``)."""
from granflow.variable import Column

MEASUREMENT_TIME = Column("measurement_time", "f8", "s", "length of the measurement window")
TIME_STEP = Column("time_step", "f8", "s", "time step")
ENERGY_BALANCE_RESIDUAL = Column("energy_balance_residual", "f8", "1",
                                 "(base work + moving lid's work - dissipation - energy change) / base work "
                                 "(/ dissipation in a cell without a base)")
RUN_COLUMNS = (MEASUREMENT_TIME, TIME_STEP, ENERGY_BALANCE_RESIDUAL)
"""The run's columns of a sweep's summary."""
