"""Grain–base collision types (paper section 2.3; Warr & Huntley 1995), shared by the DEM
collision-typing diagnostic and the single-particle analysis.

An interaction is one or more contact *episodes* (stretches of positive overlap with the base):
one episode is type I; two (the grain separates and the same stroke catches it again) type II;
``EXTENDED_MIN_EPISODES`` or more, or a total contact time above ``EXTENDED_CONTACT_TIME_FACTOR``
times the Hertz contact time at the incoming speed (the grain riding on the rising base),
extended type II.
"""

TYPE_II_EPISODES = 2
"""Number of contact episodes of a type II collision (one episode is type I)."""

EXTENDED_MIN_EPISODES = 3
"""An interaction with at least this many contact episodes is extended type II."""

EXTENDED_CONTACT_TIME_FACTOR = 3.0
"""An interaction whose total contact time exceeds this multiple of the Hertz contact time at the
incoming speed (``law.contact_time(mass, v)``) is extended type II, whatever its episode count."""

COLLISION_TYPES = ("I", "II", "extended_II")
"""The collision types, in the order of their integer codes 1, 2, 3 (netCDF flag values)."""

FLAG_ATTRIBUTES = {"flag_values": [1, 2, 3], "flag_meanings": "type_I type_II extended_type_II"}
"""CF flag attributes of a variable holding collision-type codes."""


def collision_type(episodes, contact_time, reference_contact_time, captured=False,
                   extended_episodes=EXTENDED_MIN_EPISODES, extended_factor=EXTENDED_CONTACT_TIME_FACTOR):
    """"I", "II" or "extended_II" for an interaction of ``episodes`` contact episodes lasting
    ``contact_time`` s in all, against the Hertz contact time ``reference_contact_time`` (s);
    a grain still held (``captured``) is extended type II."""
    if captured or episodes >= extended_episodes or contact_time > extended_factor * reference_contact_time:
        return "extended_II"
    return "II" if episodes == TYPE_II_EPISODES else "I"
