"""A pair type whose species pairs differ in contact-law or sub-model types: what both backends need.

The species pairs of a pair type (``granflow.config.contacts.PairModels.table``) fall into
*variants*: the distinct contact-law classes, and the distinct sets of sub-model types
(``ContactFriction`` layouts: the tangential and the rolling model's class, None when absent),
each numbered in table order of first use. With one variant a pair type's tables and generated
code are what they were before variants existed. With several:

- the law's parameter table has the widest law's parameter count, each row its own law's
  parameters padded with zeros, then one column: the row's law index (``law_table``); the
  compiled kernel's ``<tag>_FORCE``/``<tag>_ENERGY`` branch on it (``dispatch_lines``);
- the tangential parameter table is padded likewise and ends with the row's sub-model index,
  the rolling one padded (``friction_tables``); ``<tag>_SLIDERS`` branches on that index. Every
  contact's history row has the widest variant's columns, the stored energies E_t, E_r in the
  last two (``history_columns``), so releasing a row reads them where every variant writes them;
- the numpy reference evaluates the contacts variant by variant and scatters the results back
  in contact order (``grouped``), so every contact sees the same operations in both backends.
"""
import numpy as np


def variants(items, key):
    """(representatives, index): the first item of each distinct ``key(item)``, in order of first
    use, and each item's variant (its key's position), an int array."""
    first = {}
    for item in items:
        first.setdefault(key(item), item)
    keys = list(first)
    return tuple(first.values()), np.array([keys.index(key(item)) for item in items], dtype=np.intp)


def variant_members(items, variant):
    """(the items of each variant, in order; each item's row among its variant's items, an int
    array) for ``items`` of variants ``variant`` (of ``variants``)."""
    groups = [[item for item, k in zip(items, variant) if k == kind] for kind in range(int(variant.max()) + 1)]
    row = np.array([np.count_nonzero(variant[:position] == kind) for position, kind in enumerate(variant)],
                   dtype=np.intp)
    return groups, row


def friction_key(friction):
    """A ``ContactFriction``'s layout: its (tangential, rolling) sub-model classes (NoneType: absent)."""
    return type(friction.tangential), type(friction.rolling)


def law_variants(contacts):
    """(law classes, law index per species pair) of a pair type's ``PairContact`` per species pair."""
    laws, index = variants([contact.law for contact in contacts], type)
    return tuple(type(law) for law in laws), index


def friction_variants(contacts):
    """(``ContactFriction`` per variant, variant per species pair) of a pair type's ``PairContact``
    per species pair."""
    return variants([contact.friction for contact in contacts], friction_key)


def history_columns(frictions):
    """The width of a contact's history row for these ``ContactFriction`` variants: the widest's."""
    return max(friction.columns() for friction in frictions)


def rows(values):
    """A parameter table: one row per species pair (floats), shape (species pairs, parameters)."""
    return np.array(values, dtype=float).reshape(len(values), -1)


def padded(values):
    """Rows of parameters, each padded with zeros to the widest's length."""
    width = max(len(row) for row in values)
    return [[*row, *(0.0,) * (width - len(row))] for row in values]


def tagged_rows(values, index):
    """``rows(values)`` for rows of one variant; else each row padded (``padded``) and followed
    by its variant ``index`` (the column the compiled kernel dispatches on)."""
    if not index.any():
        return rows(values)
    return rows([[*row, float(k)] for row, k in zip(padded(values), index)])


def law_table(contacts):
    """A pair type's contact-law parameter table (module docstring)."""
    _, index = law_variants(contacts)
    return tagged_rows([contact.law.parameters() for contact in contacts], index)


def friction_tables(contacts):
    """A pair type's (tangential, rolling) sub-model parameter tables (module docstring)."""
    _, index = friction_variants(contacts)
    tangential, rolling = ([contact.friction.parameters()[k] for contact in contacts] for k in (0, 1))
    return tagged_rows(tangential, index), rows(padded(rolling))


def dispatch_lines(selector, calls):
    """Generated lines (in a function body) that return ``calls[k]`` when ``selector`` == k, the
    last call unconditionally (one call: just its return)."""
    lines = []
    for k, call in enumerate(calls[:-1]):
        lines += [f"    if {selector} == {float(k)!r}:", f"        return {call}"]
    return lines + [f"    return {calls[-1]}"]


def grouped(groups, evaluate):
    """``evaluate(k, members)`` for each variant k among ``groups`` (each contact's variant, (P,),
    P > 0), its results (arrays over ``members``, the contacts of variant k; or scalars, or
    single rows, for all of them) scattered back into arrays over all the contacts."""
    results = None
    for k in np.unique(groups):
        members = np.flatnonzero(groups == k)
        parts = evaluate(int(k), members)
        if results is None:
            results = tuple(np.empty((len(groups), *np.shape(part)[1:])) for part in parts)
        for result, part in zip(results, parts):
            result[members] = part
    return results


def members_of(value, members):
    """``value`` restricted to the contacts ``members``: arrays indexed (a number, a scalar shared
    by all, is kept), tuples, lists and dicts element by element; None stays None."""
    if isinstance(value, np.ndarray) and value.ndim:
        return value[members]
    if isinstance(value, (tuple, list)):
        return tuple(members_of(item, members) for item in value)
    if isinstance(value, dict):
        return {key: members_of(item, members) for key, item in value.items()}
    return value
