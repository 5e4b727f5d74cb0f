# Kernel fragment (see granflow/kernels/template/__init__.py): friction at the side wall and the
# base, the dissipation split and the release of contact histories. The per-contact update
# ``<tag>_CONTACT`` is generated into the header (granflow/contact/friction.py) from
# granflow/kernels/contact_friction.py and granflow/contact/slider.py.


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def surface_motion(grains, v, i, relative, overlap):
    """(motion, sizes) of grain i against a wall or the base, for ``<tag>_CONTACT``: its
    ``relative`` velocity to the surface (m/s) and spin, and its sizes (the surface has no
    radius and no spin; the lever is the grain's radius, as LAMMPS' walls)."""
    spin = 3 * grains.radius.shape[0] + 3 * i
    radius = grains.radius[i]
    motion = (relative, (v[spin], v[spin + 1], v[spin + 2]), (0.0, 0.0, 0.0))
    return motion, (radius, 0.0, radius, 0.0, radius, 1.0 / grains.inverse_mass[i], overlap)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def surface_friction(result, i, scratch, accounting):
    """Add a wall or base contact's friction ``result`` (of ``<tag>_CONTACT``) to grain i's force
    and torque sums, and its losses and stored energy to ``accounting`` = (per-replica sums,
    replica, pair-type index)."""
    force, torque, _, losses, energy = result
    per_replica, r, kind = accounting
    account_friction(per_replica, r, kind, losses, energy)
    for k in range(3):
        scratch.plus[3 * i + k] += force[k]
        scratch.torque[3 * i + k] += torque[k]


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def account_friction(per_replica, r, kind, losses, energy):
    """Add a contact's (tangential, rolling) losses (W) of pair type ``kind`` and its stored
    energy (J) to replica r's sums."""
    per_replica[r, POWER] += losses[0]
    per_replica[r, POWER] += losses[1]
    per_replica[r, POWER_SPLIT + 3 * kind + 1] += losses[0]
    per_replica[r, POWER_SPLIT + 3 * kind + 2] += losses[1]
    per_replica[r, ELASTIC] += energy


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def release(history, held, row, per_replica, r, kind, dt):
    """A contact of pair type ``kind`` that does not touch: ``unhold`` its history row; the
    energy its springs held is dissipated in this evaluation (replica r)."""
    was_held, losses = unhold(history, held, row, dt)
    if was_held:
        account_friction(per_replica, r, kind, losses, 0.0)


@njit(cache=True, error_model="numpy", inline="always", _nrt=False)
def unhold(history, held, row, dt):
    """(whether ``held[row]`` was set, the (tangential, rolling) power (W) that dissipates the
    energy its springs held: their last two columns, J, over dt) of a contact that does not
    touch; its history row is zeroed and no longer held. A row that is not held is all zero: one
    byte is read instead of the row."""
    if not held[row]:
        return False, (0.0, 0.0)
    held[row] = 0
    columns = history.shape[1]
    losses = (history[row, columns - 2] / dt, history[row, columns - 1] / dt)
    for c in range(columns):
        history[row, c] = 0.0
    return True, losses
