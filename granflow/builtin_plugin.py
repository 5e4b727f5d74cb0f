"""The components granflow ships, registered through the same hooks as third-party plugins."""
from granflow.hookspecs import hookimpl


@hookimpl
def granflow_contact_laws():
    from granflow.contact import BUILTIN_CONTACT_LAWS
    from granflow.contact.material import MATERIAL_CONTACT_LAWS

    return (*BUILTIN_CONTACT_LAWS, *MATERIAL_CONTACT_LAWS)


@hookimpl
def granflow_tangential_models():
    from granflow.contact import BUILTIN_TANGENTIAL_MODELS

    return BUILTIN_TANGENTIAL_MODELS


@hookimpl
def granflow_rolling_models():
    from granflow.contact import BUILTIN_ROLLING_MODELS

    return BUILTIN_ROLLING_MODELS


@hookimpl
def granflow_integrators():
    from granflow.integrate import BUILTIN_INTEGRATORS

    return BUILTIN_INTEGRATORS


@hookimpl
def granflow_drivers():
    from granflow.drive import BUILTIN_DRIVERS

    return BUILTIN_DRIVERS


@hookimpl
def granflow_cells():
    from granflow.cells import BUILTIN_CELLS

    return BUILTIN_CELLS


@hookimpl
def granflow_diagnostics():
    from granflow.diagnostics import BUILTIN_DIAGNOSTICS

    return BUILTIN_DIAGNOSTICS


@hookimpl
def granflow_writers():
    from granflow.io import BUILTIN_WRITERS

    return BUILTIN_WRITERS
