"""Every granflow hook, documented in one place.

Registration hooks are called once, when the registry is built; each returns a sequence of
component classes. Lifecycle hooks are called once per run. There is deliberately no per-step or
per-pair hook: the step loop is a compiled kernel.
"""
import pluggy

hookspec = pluggy.HookspecMarker("granflow")
hookimpl = pluggy.HookimplMarker("granflow")


@hookspec
def granflow_contact_laws():
    """Return ContactLaw subclasses (granflow.contact.ContactLaw), each with a unique ``name``."""


@hookspec
def granflow_tangential_models():
    """Return TangentialModel subclasses (granflow.contact.TangentialModel): the sliding-friction
    sub-models a pair type takes as ``tangential: {type: <name>, <parameters>}``."""


@hookspec
def granflow_rolling_models():
    """Return RollingModel subclasses (granflow.contact.RollingModel): the rolling-resistance
    sub-models a pair type takes as ``rolling: {type: <name>, <parameters>}``."""


@hookspec
def granflow_integrators():
    """Return Integrator subclasses (granflow.integrate.Integrator)."""


@hookspec
def granflow_drivers():
    """Return Driver subclasses (granflow.drive.Driver): base motions z_b(t)."""


@hookspec
def granflow_cells():
    """Return Cell subclasses (granflow.cells.Cell): the cells a config takes as
    ``cell: {type: <name>, <parameters>}`` (walls built of wall primitives, periodic axes, a base
    and a lid)."""


@hookspec
def granflow_diagnostics():
    """Return Diagnostic subclasses (granflow.diagnostics.Diagnostic)."""


@hookspec
def granflow_writers():
    """Return Writer subclasses (granflow.io.Writer): output formats selected by ``output.format``."""


@hookspec
def granflow_run_start(simulation):
    """Called once when a run starts, after the state is built and before the first step."""


@hookspec
def granflow_run_end(simulation, summary):
    """Called once when a run ends, with the dict of summary values written to the output."""
