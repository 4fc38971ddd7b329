"""Matplotlib figures: floor plan with objects coloured by danger or class, fields, paths."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from ..grid import Grid  # noqa: E402
from .._files import atomic_path  # noqa: E402

PATH_COLOURS = ("#1f77b4", "#2ca02c", "#9467bd", "#d62728", "#ff7f0e", "#17becf")
DANGER_CMAP = plt.get_cmap("YlOrRd")
#: tab20 without its greens, which are kept for open (passable) doors
CLASS_COLOURS = tuple(plt.get_cmap("tab20")(k) for k in range(20) if k not in (4, 5))


#: larger grids are drawn block-reduced to at most this many cells a side (memory, speed)
MAX_DRAWN_CELLS = 1200


def _coarse(a: np.ndarray, reduce: str = "max") -> np.ndarray:
    """``a`` as float32, block-reduced (NaN-aware max or min) when it is larger than the figure needs.

    Max keeps thin obstacles and peaks visible; min keeps walls visible in a floor mask.
    """
    a = np.asarray(a, dtype=np.float32)
    step = int(np.ceil(max(a.shape) / MAX_DRAWN_CELLS))
    if step <= 1:
        return a
    rows, cols = (-(-n // step) * step for n in a.shape)
    padded = np.full((rows, cols), np.nan, dtype=np.float32)
    padded[: a.shape[0], : a.shape[1]] = a
    blocks = padded.reshape(rows // step, step, cols // step, step)
    ufunc = np.fmax if reduce == "max" else np.fmin
    return ufunc.reduce(ufunc.reduce(blocks, axis=3), axis=1)


def _show(ax, grid: Grid, a: np.ndarray, reduce: str = "max", **kwargs):
    """``imshow`` of a per-cell array (NaN = transparent) over the grid's extent in metres."""
    return ax.imshow(_coarse(a, reduce), extent=grid.extent, interpolation="nearest", **kwargs)


def _base(ax, grid: Grid) -> None:
    """Floor (white), outside/unknown (dark grey)."""
    _show(ax, grid, grid.walkable | (grid.labels >= 0), reduce="min", cmap=ListedColormap(["#3a3a3a", "#ffffff"]),
          vmin=0, vmax=1)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")


def draw_objects_by_danger(ax, grid: Grid, coefficients: Mapping[int, float]) -> None:
    """Occupied cells coloured by their object's danger coefficient (yellow low .. red high)."""
    _base(ax, grid)
    lut = np.full(len(grid.objects) + 1, np.nan)
    for obj_id, c in coefficients.items():
        if obj_id < len(grid.objects):
            lut[obj_id] = c
    occupied = (grid.labels >= 0) & ~grid.walkable
    values = np.where(occupied, lut[np.clip(grid.labels, 0, len(grid.objects))], np.nan)
    _show(ax, grid, values, cmap=DANGER_CMAP, vmin=0, vmax=1)


def danger_legend(ax, grid: Grid, coefficients: Mapping[int, float], most: int = 10):
    """A legend of the most dangerous families, keeping any legend the axes already has."""
    if ax.get_legend() is not None:
        ax.add_artist(ax.get_legend())
    fams: dict[str, float] = {}
    for obj_id, c in coefficients.items():
        if obj_id < len(grid.objects):
            fam = grid.objects[obj_id].family
            fams[fam] = max(c, fams.get(fam, 0.0))
    top = sorted(fams.items(), key=lambda kv: -kv[1])[:most]
    handles = [Patch(color=DANGER_CMAP(c), label=f"{_short(f)} ({c:.2f})") for f, c in top]
    if handles:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7,
                  title="danger", title_fontsize=8, frameon=False)


def draw_objects_by_class(ax, grid: Grid) -> None:
    """Occupied cells coloured by IFC class (or family where there is none), with a legend."""
    _base(ax, grid)
    names = [o.ifc_class or o.family for o in grid.objects]
    classes = sorted({names[i] for i in np.unique(grid.labels[grid.labels >= 0]).tolist()})
    index = {c: k for k, c in enumerate(classes)}
    lut = np.array([index.get(n, -1) for n in names] + [-1], dtype=float)
    values = np.where(grid.labels >= 0, lut[np.clip(grid.labels, 0, len(grid.objects))], np.nan)
    values[values < 0] = np.nan
    door = np.zeros(grid.shape, bool)
    for i in grid.metadata.get("open_door_ids", []):
        door |= grid.labels == i
    _show(ax, grid, np.where(door, np.nan, values), cmap=ListedColormap(
        [CLASS_COLOURS[k % len(CLASS_COLOURS)] for k in range(max(1, len(classes)))]), vmin=-0.5,
        vmax=max(1, len(classes)) - 0.5)
    handles = [Patch(color=CLASS_COLOURS[index[c] % len(CLASS_COLOURS)], label=c) for c in classes]
    if door.any():
        _show(ax, grid, np.where(door, 1.0, np.nan), cmap=ListedColormap(["#7fd37f"]), alpha=0.8)
        handles.append(Patch(color="#7fd37f", label="open door (passable)"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)


def draw_field(ax, grid: Grid, field: np.ndarray, title: str | None = None, vmax: float | None = None):
    """A potential field over the floor (turbo colour map, blue low .. red high)."""
    shown = np.where(grid.walkable | (grid.labels >= 0), field, np.nan)
    im = _show(ax, grid, shown, cmap="turbo", vmin=0, vmax=vmax if vmax is not None else float(np.nanmax(field)) or 1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if title:
        ax.set_title(title, fontsize=9)
    return im


def draw_path(ax, waypoints: np.ndarray, label: str, colour: str) -> None:
    ax.plot(waypoints[:, 0], waypoints[:, 1], "-", color=colour, lw=1.8, label=label)
    ax.plot(*waypoints[0], "o", color="black", ms=5)
    ax.plot(*waypoints[-1], "*", color="black", ms=9)


def _short(text: str, n: int = 34) -> str:
    return text if len(text) <= n else text[: n - 1] + "…"


def save(fig, path: str | Path) -> Path:
    """Save a figure atomically and close it."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=130, bbox_inches="tight", format="png")
    plt.close(fig)
    return Path(path)


def draw_goal_distance(ax, grid: Grid, distance: np.ndarray, reached: np.ndarray | None = None,
                       levels: int = 12) -> None:
    """Contour lines of the attraction's distance to the goal (metres) where the robot can walk."""
    shown = _coarse(np.where(grid.walkable if reached is None else reached, distance, np.nan), reduce="min")
    top = float(np.nanmax(shown)) if np.isfinite(shown).any() else 0.0
    if top <= 0:
        return
    x0, x1, y0, y1 = grid.extent
    ny, nx = shown.shape
    xs = np.linspace(x0, x1, nx, endpoint=False) + (x1 - x0) / (2 * nx)
    ys = np.linspace(y1, y0, ny, endpoint=False) - (y1 - y0) / (2 * ny)
    step = _nice_step(top / levels)
    lines = ax.contour(xs, ys, shown, levels=np.arange(step, top, step), colors="white", linewidths=0.6, alpha=0.8)
    ax.clabel(lines, fontsize=6, fmt="%g")


def _nice_step(raw: float) -> float:
    """1, 2 or 5 times a power of ten, at least ``raw``."""
    power = 10 ** np.floor(np.log10(raw))
    return float(next(m * power for m in (1, 2, 5, 10) if m * power >= raw))


def plan_figure(grid: Grid, paths: Sequence[tuple[str, np.ndarray]], coefficients: Mapping[int, float],
                field: np.ndarray | None = None, title: str = "",
                goal_distance: np.ndarray | None = None, reached: np.ndarray | None = None) -> plt.Figure:
    """The floor plan with objects coloured by danger, the potential field (if given) and paths.

    ``goal_distance`` (metres, e.g. :attr:`bimnav.fields.PotentialFields.goal_distance`) is drawn
    as contour lines over the field, where ``reached`` (default: the walkable floor): what the
    attraction measures.
    """
    ncols = 2 if field is not None else 1
    rows, cols = grid.shape
    width = min(18.0, 5.5 * ncols * max(1.0, cols / max(rows, 1)) + 3.0)
    fig, axes = plt.subplots(1, ncols, figsize=(width, 5.6), squeeze=False)
    ax = axes[0][0]
    draw_objects_by_danger(ax, grid, coefficients)
    for k, (label, wp) in enumerate(paths):
        draw_path(ax, wp, label, PATH_COLOURS[k % len(PATH_COLOURS)])
    danger_legend(ax, grid, coefficients)
    ax.set_title("objects coloured by danger", fontsize=9)
    if field is not None:
        fax = axes[0][1]
        im = draw_field(fax, grid, field, "repulsive potential" if goal_distance is None
                        else "repulsive potential; lines: attraction's distance to goal (m)")
        draw_obstacles(fax, grid)
        if goal_distance is not None:
            draw_goal_distance(fax, grid, goal_distance, reached)
        fig.colorbar(im, ax=fax, shrink=0.8)
        for k, (_, wp) in enumerate(paths):
            fax.plot(wp[:, 0], wp[:, 1], "-", color=PATH_COLOURS[k % len(PATH_COLOURS)], lw=1.4)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.06 if paths else 0, 1, 1))
    if paths:
        fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=min(5, len(paths)), fontsize=9,
                   frameon=False)
    return fig


def draw_obstacles(ax, grid: Grid) -> None:
    """Occupied cells in translucent black, over a field."""
    occupied = (grid.labels >= 0) & ~grid.walkable
    _show(ax, grid, np.where(occupied, 1.0, np.nan), cmap=ListedColormap(["#000000"]), alpha=0.55)


def field_figure(grid: Grid, field: np.ndarray, title: str, vmax: float | None = None) -> plt.Figure:
    rows, cols = grid.shape
    fig, ax = plt.subplots(figsize=(min(12.0, 5.0 * max(1.0, cols / max(rows, 1)) + 1.5), 5.0))
    im = draw_field(ax, grid, field, title, vmax)
    draw_obstacles(ax, grid)
    fig.colorbar(im, ax=ax, shrink=0.8, label="potential")
    fig.tight_layout()
    return fig


def floorplan_figure(grid: Grid, title: str = "") -> plt.Figure:
    """The grid with objects coloured by IFC class and a legend (``floorplan.png``)."""
    rows, cols = grid.shape
    fig, ax = plt.subplots(figsize=(min(14.0, 6.0 * max(1.0, cols / max(rows, 1)) + 3.0), 6.0))
    draw_objects_by_class(ax, grid)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


def evaluation_figure(ev) -> plt.Figure:
    """Length ratio against ADO ratio per mission, one colour per safe planner."""
    fig, ax = plt.subplots(figsize=(6.0, 4.5))
    for k, (name, summary) in enumerate(ev.planners.items()):
        rows = [m["results"][name] for m in ev.missions]
        ax.scatter([r["length_ratio"] for r in rows], [r["ado_ratio"] for r in rows], s=18,
                   color=PATH_COLOURS[k % len(PATH_COLOURS)], label=summary["label"], alpha=0.8)
    ax.axvline(1.0, color="grey", lw=0.8)
    ax.axhline(1.0, color="grey", lw=0.8)
    ax.set_xlabel("path length / naive A*")
    ax.set_ylabel("ADO / naive A*")
    ax.set_title(f"{len(ev.missions)} random missions ({len(ev.failures)} failed)", fontsize=9)
    ax.legend(fontsize=8, frameon=False)
    fig.tight_layout()
    return fig


def route_figure(panels: Sequence[tuple[str, Grid, Sequence[tuple[str, np.ndarray]], Mapping[int, float],
                                        Sequence[tuple[str, tuple[float, float]]]]], title: str = "") -> plt.Figure:
    """One panel per storey of a route: its floor, objects by danger, its legs, its landings.

    ``panels`` holds ``(storey, grid, [(label, waypoints), ...], coefficients, [(landing label, (x, y)), ...])``.
    """
    n = max(1, len(panels))
    fig, axes = plt.subplots(1, n, figsize=(min(20.0, 6.0 * n + 1.0), 5.6), squeeze=False)
    for ax, (storey, grid, paths, coefficients, landings) in zip(axes[0], panels):
        draw_objects_by_danger(ax, grid, coefficients)
        for k, (label, wp) in enumerate(paths):
            draw_path(ax, wp, label, PATH_COLOURS[k % len(PATH_COLOURS)])
        for label, (x, y) in landings:
            ax.plot(x, y, "s", color="#17becf", ms=8, mec="black")
            ax.annotate(_short(label, 24), (x, y), xytext=(4, 4), textcoords="offset points", fontsize=7)
        ax.set_title(f"storey {storey}", fontsize=9)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
