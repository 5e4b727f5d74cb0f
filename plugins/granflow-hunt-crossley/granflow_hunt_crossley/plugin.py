"""The entry-point module (group ``granflow.plugins``): registers the Hunt–Crossley law."""
from granflow import hookimpl


@hookimpl
def granflow_contact_laws():
    from granflow_hunt_crossley.law import HuntCrossley

    return (HuntCrossley,)
