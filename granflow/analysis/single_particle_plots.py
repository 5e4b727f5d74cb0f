"""Figures of the single-particle study, drawn from the netCDF file of ``granflow single-particle``.

Fig. 3 analogue: grain height z(t) and base height z_b(t) for several incoming speeds; Fig. 4
analogue: e_a against v/v_b for each start convention, the collision type marked and its changes
drawn as vertical lines; phase maps of e_a and of the collision type over (v/v_b, φ), with the
phase averages. Heights in mm, times in ms, phases in degrees.
"""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import netCDF4  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import BoundaryNorm, ListedColormap  # noqa: E402

from granflow.io.netcdf_lock import LOCK  # noqa: E402

TYPE_COLOURS = ("tab:blue", "tab:orange", "tab:red")
"""Colours of collision types I, II and extended II."""

TYPE_LABELS = ("type I", "type II", "extended type II")
"""Legend labels of the collision types (codes 1, 2, 3)."""

DPI = 130
"""Resolution of the PNG files."""


def plot_single_particle(path_nc, out_dir):
    """Draw every figure from the netCDF file ``path_nc`` into ``out_dir``; returns the PNG paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with LOCK, netCDF4.Dataset(path_nc) as ds:
        ds.set_auto_mask(False)
        conventions = [str(name) for name in ds["convention"][:]]
        paths = [plot_trajectories(ds, conventions, out_dir / "single_particle_trajectories.png"),
                 plot_restitution(ds, conventions, out_dir / "single_particle_restitution.png")]
        paths += [plot_phase_map(ds, index, name, out_dir / f"single_particle_phase_map_{name}.png")
                  for index, name in enumerate(conventions)]
    return paths


def plot_trajectories(ds, conventions, path):
    """Fig. 3 analogue: z(t) for each incoming speed and z_b(t), one panel per convention."""
    ratios = ds["trajectory_velocity_ratio"][:]
    figure, axes = plt.subplots(1, len(conventions), figsize=(6.0 * len(conventions), 4.5), squeeze=False)
    for index, (axis, name) in enumerate(zip(axes[0], conventions)):
        times = ds["trajectory_time"][index]
        for j, ratio in enumerate(ratios):
            kind = TYPE_LABELS[ds["trajectory_collision_type"][index, j] - 1]
            axis.plot(times[j] * 1e3, ds["trajectory_z"][index, j] * 1e3, lw=1.2,
                      label=f"v = {ratio:.2g} v_b: {kind}, e_a = {ds['trajectory_apparent_restitution'][index, j]:.2f}")
        longest = int(np.nanargmax(np.nanmax(times, axis=1)))
        axis.plot(times[longest] * 1e3, ds["trajectory_base_z"][index, longest] * 1e3, color="black", lw=2.0,
                  label="base z_b")
        axis.set(xlabel="time t (ms)", ylabel="height (mm)",
                 title=f"start: {name}, phase {np.degrees(float(ds['trajectory_phase'][...])):.0f}°")
        axis.legend(fontsize=7, loc="upper left")
        axis.grid(alpha=0.3)
    return _save(figure, path)


def plot_restitution(ds, conventions, path):
    """Fig. 4 analogue: e_a against v/v_b for each convention, points coloured by collision type,
    dotted vertical lines where the type changes."""
    ratios = ds["sweep_velocity_ratio"][:]
    figure, axis = plt.subplots(figsize=(7.5, 5.0))
    for index, (name, style) in enumerate(zip(conventions, ("-", "--"))):
        restitution, types = ds["sweep_apparent_restitution"][index], ds["sweep_collision_type"][index]
        axis.plot(ratios, restitution, style, color="grey", lw=1.0, label=f"start: {name}")
        for code, (colour, label) in enumerate(zip(TYPE_COLOURS, TYPE_LABELS), start=1):
            chosen = types == code
            axis.scatter(ratios[chosen], restitution[chosen], s=12, color=colour,
                         label=label if index == 0 else None, zorder=3)
        for change in np.flatnonzero(np.diff(types)) + 1:
            axis.axvline(0.5 * (ratios[change - 1] + ratios[change]), color=TYPE_COLOURS[types[change] - 1],
                         ls=":", lw=1.0)
            axis.annotate(f"{name}: {ratios[change]:.2f}", (ratios[change], axis.get_ylim()[1]), fontsize=7,
                          rotation=90, va="top", ha="right")
    axis.axhline(1.0, color="black", lw=0.5)
    axis.set(xlabel="incoming speed v / v_b (v_b = RMS base velocity)", ylabel="apparent restitution e_a",
             yscale="log", title=f"{float(ds['frequency'][...]):g} Hz, phase "
                                 f"{np.degrees(float(ds['sweep_phase'][...])):.0f}°")
    axis.legend(fontsize=8)
    axis.grid(alpha=0.3, which="both")
    return _save(figure, path)


def plot_phase_map(ds, index, name, path):
    """e_a (log colour scale) and collision type over (v/v_b, φ) for one convention, with the
    uniform and flux-weighted phase averages of e_a."""
    ratios, phases = ds["map_velocity_ratio"][:], np.degrees(ds["map_phase"][:])
    restitution, types = ds["map_apparent_restitution"][index], ds["map_collision_type"][index]
    figure, axes = plt.subplots(1, 3, figsize=(16.0, 4.8))
    image = axes[0].pcolormesh(ratios, phases, restitution.T, shading="nearest", cmap="viridis",
                               norm=matplotlib.colors.LogNorm(vmin=np.nanmin(restitution), vmax=np.nanmax(restitution)))
    figure.colorbar(image, ax=axes[0], label="e_a")
    kinds = axes[1].pcolormesh(ratios, phases, types.T, shading="nearest", cmap=ListedColormap(TYPE_COLOURS),
                               norm=BoundaryNorm([0.5, 1.5, 2.5, 3.5], 3))
    colourbar = figure.colorbar(kinds, ax=axes[1], ticks=[1, 2, 3])
    colourbar.ax.set_yticklabels(TYPE_LABELS)
    for axis, title in zip(axes[:2], ("apparent restitution e_a", "collision type")):
        axis.set(xlabel="v / v_b", ylabel="base phase at start φ (°)", title=f"{title} (start: {name})")
    axes[2].plot(ratios, ds["phase_averaged_restitution"][index], label="uniform in φ")
    axes[2].plot(ratios, ds["flux_weighted_restitution"][index], "--", label="flux-weighted")
    axes[2].set(xlabel="v / v_b", ylabel="phase-averaged e_a", yscale="log", title=f"phase average (start: {name})")
    axes[2].legend(fontsize=8)
    axes[2].grid(alpha=0.3, which="both")
    return _save(figure, path)


def _save(figure, path):
    figure.tight_layout()
    figure.savefig(path, dpi=DPI)
    plt.close(figure)
    return Path(path)
