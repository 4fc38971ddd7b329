"""Matplotlib figures: floor plan with objects coloured by danger or class, fields, paths."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .._files import atomic_path
from ..grid import Grid

if TYPE_CHECKING:
    from matplotlib.figure import Figure

# Matplotlib is imported when a figure is drawn, not when this module is (a plan without
# figures never pays for it), and figures are plain ``Figure`` objects drawn on the Agg canvas
# when saved: no pyplot, no global backend switch (``matplotlib.use``), nothing left open.

PATH_COLOURS = ("#1f77b4", "#2ca02c", "#9467bd", "#d62728", "#ff7f0e", "#17becf")


@lru_cache(maxsize=1)
def _danger_cmap():
    import matplotlib

    return matplotlib.colormaps["YlOrRd"]


@lru_cache(maxsize=1)
def _class_colours() -> tuple:
    """tab20 without its greens, which are kept for open (passable) doors."""
    import matplotlib

    tab20 = matplotlib.colormaps["tab20"]
    return tuple(tab20(k) for k in range(20) if k not in (4, 5))


def _listed(colours):
    from matplotlib.colors import ListedColormap

    return ListedColormap(colours)


def _patch(**kwargs):
    from matplotlib.patches import Patch

    return Patch(**kwargs)


def new_figure(figsize: tuple[float, float]) -> Figure:
    """A matplotlib ``Figure`` not registered with pyplot (saved through the Agg canvas)."""
    from matplotlib.figure import Figure

    return Figure(figsize=figsize)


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


def _rgba(a: np.ndarray, cmap, vmin: float, vmax: float, reduce: str = "max") -> np.ndarray:
    """``a`` block-reduced (:func:`_coarse`) and coloured: float RGBA, NaN transparent."""
    import matplotlib
    from matplotlib.colors import Normalize

    cmap = matplotlib.colormaps[cmap] if isinstance(cmap, str) else cmap
    return cmap(Normalize(vmin, vmax, clip=True)(_coarse(a, reduce)))


def _over(top: np.ndarray, bottom: np.ndarray, alpha: float = 1.0) -> np.ndarray:
    """``top`` (RGBA, its alpha times ``alpha``) composited over ``bottom``, in place of a second image."""
    ta = top[..., 3:] * alpha
    ba = bottom[..., 3:]
    out_a = ta + ba * (1.0 - ta)
    rgb = top[..., :3] * ta + bottom[..., :3] * ba * (1.0 - ta)
    out = np.empty_like(bottom)
    np.divide(rgb, out_a, out=out[..., :3], where=out_a > 0)
    out[..., :3][np.broadcast_to(out_a <= 0, rgb.shape)] = 0.0
    out[..., 3:] = out_a
    return out


def _show_rgba(ax, grid: Grid, rgba: np.ndarray):
    """One ``imshow`` of a pre-composed RGBA picture (8-bit: resampling a colour image is cheap)."""
    return ax.imshow(np.round(rgba * 255).astype(np.uint8), extent=grid.extent, interpolation="nearest")


def _base_rgba(grid: Grid) -> np.ndarray:
    """Floor (white), outside/unknown (dark grey)."""
    return _rgba(grid.walkable | (grid.labels >= 0), _listed(["#3a3a3a", "#ffffff"]), 0, 1, reduce="min")


def _axes_labels(ax) -> None:
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")


#: Windows and curtain walls (roles drawn as ``"window"`` in :data:`bimnav.scene.ROLE_POLICY`).
WINDOW_COLOUR = "#4fc3f7"


def _window_cells(grid: Grid) -> np.ndarray:
    cells = np.zeros(grid.shape, bool)
    for i in grid.metadata.get("window_ids", []):
        cells |= grid.labels == i
    return cells & ~grid.walkable


def _windows_rgba(grid: Grid) -> np.ndarray | None:
    """Window and curtain-wall cells in :data:`WINDOW_COLOUR` (never white like floor), None if none."""
    cells = _window_cells(grid)
    if not cells.any():
        return None
    return _rgba(np.where(cells, 1.0, np.nan), _listed([WINDOW_COLOUR]), 0, 1)


def draw_windows(ax, grid: Grid) -> bool:
    """Window and curtain-wall cells in :data:`WINDOW_COLOUR`; True if any."""
    rgba = _windows_rgba(grid)
    if rgba is not None:
        _show_rgba(ax, grid, rgba)
    return rgba is not None


def _base(ax, grid: Grid) -> None:
    """Floor (white), outside/unknown (dark grey)."""
    _show_rgba(ax, grid, _base_rgba(grid))
    _axes_labels(ax)


def draw_objects_by_danger(ax, grid: Grid, coefficients: Mapping[int, float]) -> None:
    """Occupied cells coloured by their object's danger coefficient (yellow low .. red high), over the floor.

    Drawn as one pre-composed picture, not one image per layer.
    """
    lut = np.full(len(grid.objects) + 1, np.nan)
    for obj_id, c in coefficients.items():
        if obj_id < len(grid.objects):
            lut[obj_id] = c
    occupied = (grid.labels >= 0) & ~grid.walkable
    values = np.where(occupied, lut[np.clip(grid.labels, 0, len(grid.objects))], np.nan)
    rgba = _over(_rgba(values, _danger_cmap(), 0, 1), _base_rgba(grid))
    windows = _windows_rgba(grid)
    if windows is not None:
        rgba = _over(windows, rgba)
    _show_rgba(ax, grid, rgba)
    _axes_labels(ax)
    if windows is not None:
        ax.legend(handles=[_patch(color=WINDOW_COLOUR, label="window")], loc="lower left", fontsize=7,
                  frameon=False)


def danger_legend(ax, grid: Grid, coefficients: Mapping[int, float], most: int = 10,
                  intervals: Mapping[str, tuple[float, float]] | None = None):
    """A legend of the most dangerous families, keeping any legend the axes already has.

    ``intervals`` (family -> 90 % credible interval) is shown beside each family's coefficient.
    """
    if ax.get_legend() is not None:
        ax.add_artist(ax.get_legend())
    fams: dict[str, float] = {}
    for obj_id, c in coefficients.items():
        if obj_id < len(grid.objects):
            fam = grid.objects[obj_id].family
            fams[fam] = max(c, fams.get(fam, 0.0))
    top = sorted(fams.items(), key=lambda kv: -kv[1])[:most]
    def label(f: str, c: float) -> str:
        iv = (intervals or {}).get(f)
        return f"{_short(f)} ({c:.2f}" + (f", {iv[0]:.2f}-{iv[1]:.2f})" if iv else ")")

    handles = [_patch(color=_danger_cmap()(c), label=label(f, c)) for f, c in top]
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
    for i in [*grid.metadata.get("open_door_ids", []), *grid.metadata.get("opening_ids", [])]:
        door |= grid.labels == i
    _show(ax, grid, np.where(door, np.nan, values), cmap=_listed(
        [_class_colours()[k % len(_class_colours())] for k in range(max(1, len(classes)))]), vmin=-0.5,
        vmax=max(1, len(classes)) - 0.5)
    # classes drawn only as windows or passages get those legend entries, not their own
    overdrawn = set(grid.metadata.get("window_ids", [])) | set(grid.metadata.get("open_door_ids", [])) | set(
        grid.metadata.get("opening_ids", []))
    present = np.unique(grid.labels[grid.labels >= 0]).tolist()
    own = {names[i] for i in present if i not in overdrawn}
    handles = [_patch(color=_class_colours()[index[c] % len(_class_colours())], label=c) for c in classes if c in own]
    if door.any():
        _show(ax, grid, np.where(door, 1.0, np.nan), cmap=_listed(["#7fd37f"]), alpha=0.8)
        handles.append(_patch(color="#7fd37f", label="open door / opening (passable)"))
    if draw_windows(ax, grid):
        handles.append(_patch(color=WINDOW_COLOUR, label="window"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)


def draw_field(ax, grid: Grid, field: np.ndarray, title: str | None = None, vmax: float | None = None,
               *, obstacles: bool = False):
    """A potential field over the floor (turbo colour map, blue low .. red high).

    With ``obstacles`` the occupied cells are darkened in the same picture (as
    :func:`draw_obstacles` would in a second one). Returns a mappable for ``colorbar``.
    """
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    top = vmax if vmax is not None else float(np.nanmax(field)) or 1.0
    shown = np.where(grid.walkable | (grid.labels >= 0), field, np.nan)
    rgba = _rgba(shown, "turbo", 0, top)
    if obstacles:
        rgba = _over(_obstacles_rgba(grid), rgba, alpha=0.55)
    _show_rgba(ax, grid, rgba)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if title:
        ax.set_title(title, fontsize=9)
    return ScalarMappable(norm=Normalize(0, top), cmap="turbo")


def _obstacles_rgba(grid: Grid) -> np.ndarray:
    occupied = (grid.labels >= 0) & ~grid.walkable
    return _rgba(np.where(occupied, 1.0, np.nan), _listed(["#000000"]), 0, 1)


def draw_path(ax, waypoints: np.ndarray, label: str, colour: str) -> None:
    ax.plot(waypoints[:, 0], waypoints[:, 1], "-", color=colour, lw=1.8, label=label)
    ax.plot(*waypoints[0], "o", color="black", ms=5)
    ax.plot(*waypoints[-1], "*", color="black", ms=9)


def _short(text: str, n: int = 34) -> str:
    return text if len(text) <= n else text[: n - 1] + "…"


def save(fig, path: str | Path) -> Path:
    """Save a figure atomically and close it."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=130, format="png")  # layouts are set when drawn: one render, no bbox pass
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
                goal_distance: np.ndarray | None = None, reached: np.ndarray | None = None,
                intervals: Mapping[str, tuple[float, float]] | None = None) -> Figure:
    """The floor plan with objects coloured by danger, the potential field (if given) and paths.

    ``intervals`` (family -> 90 % credible interval of its danger) goes into the legend.

    ``goal_distance`` (metres, e.g. :attr:`bimnav.fields.PotentialFields.goal_distance`) is drawn
    as contour lines over the field, where ``reached`` (default: the walkable floor): what the
    attraction measures.
    """
    ncols = 2 if field is not None else 1
    rows, cols = grid.shape
    width = min(18.0, 5.5 * ncols * max(1.0, cols / max(rows, 1)) + 3.0)
    fig = new_figure((width, 5.6))
    # A fixed layout in inches (labels, the danger legend right of the first panel, the path
    # legend below): tight_layout would render the whole figure once more just to measure it.
    left, right, legend_in, label_in = 0.75, 0.2, 2.9, 0.7
    gap = legend_in + label_in if ncols == 2 else 0.0
    right_in = right + (legend_in if ncols == 1 else 0.0)
    axis_in = max(1.0, (width - left - right_in - gap) / ncols)
    axes = fig.subplots(1, ncols, squeeze=False, gridspec_kw={
        "left": left / width, "right": 1 - right_in / width, "bottom": 0.15 if paths else 0.1,
        "top": 0.9, "wspace": gap / axis_in})
    ax = axes[0][0]
    draw_objects_by_danger(ax, grid, coefficients)
    for k, (label, wp) in enumerate(paths):
        draw_path(ax, wp, label, PATH_COLOURS[k % len(PATH_COLOURS)])
    danger_legend(ax, grid, coefficients, intervals=intervals)
    ax.set_title("objects coloured by danger" + (" (90% interval)" if intervals else ""), fontsize=9)
    if field is not None:
        fax = axes[0][1]
        im = draw_field(fax, grid, field, "repulsive potential" if goal_distance is None
                        else "repulsive potential; lines: attraction's distance to goal (m)", obstacles=True)
        if goal_distance is not None:
            draw_goal_distance(fax, grid, goal_distance, reached)
        fig.colorbar(im, ax=fax, shrink=0.8)
        for k, (_, wp) in enumerate(paths):
            fax.plot(wp[:, 0], wp[:, 1], "-", color=PATH_COLOURS[k % len(PATH_COLOURS)], lw=1.4)
    if title:
        fig.suptitle(title, fontsize=10)
    if paths:
        fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=min(5, len(paths)), fontsize=9,
                   frameon=False)
    return fig


def draw_obstacles(ax, grid: Grid) -> None:
    """Occupied cells in translucent black, over a field."""
    occupied = (grid.labels >= 0) & ~grid.walkable
    _show(ax, grid, np.where(occupied, 1.0, np.nan), cmap=_listed(["#000000"]), alpha=0.55)


def field_figure(grid: Grid, field: np.ndarray, title: str, vmax: float | None = None) -> Figure:
    rows, cols = grid.shape
    fig = new_figure((min(12.0, 5.0 * max(1.0, cols / max(rows, 1)) + 1.5), 5.0))
    ax = fig.subplots()
    im = draw_field(ax, grid, field, title, vmax, obstacles=True)
    fig.colorbar(im, ax=ax, shrink=0.8, label="potential")
    fig.tight_layout()
    return fig


def floorplan_figure(grid: Grid, title: str = "") -> Figure:
    """The grid with objects coloured by IFC class and a legend (``floorplan.png``)."""
    rows, cols = grid.shape
    fig = new_figure((min(14.0, 6.0 * max(1.0, cols / max(rows, 1)) + 3.0), 6.0))
    ax = fig.subplots()
    draw_objects_by_class(ax, grid)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


def evaluation_figure(ev) -> Figure:
    """Length ratio against ADO ratio per mission, one colour per safe planner."""
    fig = new_figure((6.0, 4.5))
    ax = fig.subplots()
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


def tradeoff_figure(grid: Grid, front: Sequence[Any], coefficients: Mapping[int, float],
                    marks: Sequence[tuple[str, float, float, str]] = (), title: str = "") -> Figure:
    """Left: the length/exposure front coloured by detour, with marked plans ``(label, length, exposure,
    marker)``; right: the front's paths over the floor plan, coloured by detour."""
    import matplotlib.cm as cm
    from matplotlib.colors import Normalize

    rows, cols = grid.shape
    aspect = cols / max(rows, 1)
    fig = new_figure((min(20.0, 7.0 + 6.0 * max(1.0, aspect)), 6.4))
    ax, pax = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.0, max(1.0, aspect)]})
    detours = np.array([100 * p.detour for p in front]) if front else np.zeros(1)
    norm = Normalize(vmin=0.0, vmax=max(1.0, float(detours.max())))
    import matplotlib

    cmap = matplotlib.colormaps["viridis"]
    L = [p.length_m for p in front]
    X = [p.exposure for p in front]
    ax.plot(L, X, "-", color="#999999", lw=1, zorder=1)
    ax.scatter(L, X, c=detours, cmap=cmap, norm=norm, s=46, zorder=2, edgecolor="k", linewidth=0.5)
    span_l = (max(L) - min(L)) or 1.0 if front else 1.0
    span_x = (max(X) - min(X)) or 1.0 if front else 1.0
    last = None
    for p in front:  # label a point only where it does not crowd the last label
        at = (p.length_m / span_l, p.exposure / span_x)
        if last is not None and np.hypot(at[0] - last[0], at[1] - last[1]) < 0.12:
            continue
        last = at
        hz = "" if p.hazard_clearance_m is None else f"\nhazard {p.hazard_clearance_m:.2f} m"
        ax.annotate(f"+{100 * p.detour:.1f}%{hz}", (p.length_m, p.exposure), textcoords="offset points",
                    xytext=(6, 4), fontsize=7, color="#333333")
    mark_colours = ("#d62728", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2")
    for k, (label, length, exposure, marker) in enumerate(marks):
        ax.scatter([length], [exposure], marker=marker, s=150, facecolor="none",
                   edgecolor=mark_colours[k % len(mark_colours)], lw=1.8, zorder=3, label=label)
    ax.set_xlabel("path length (m)")
    ax.set_ylabel("danger exposure (m)  = ∫ Σ c_i exp(-d_i/λ) ds")
    ax.set_title("trade-off front: each point is optimal for length + w·exposure", fontsize=9)
    ax.grid(alpha=0.3)
    if marks:
        ax.legend(fontsize=8, loc="upper right")
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, label="detour over the shortest path (%)")
    draw_objects_by_danger(pax, grid, coefficients)
    for p in sorted(front, key=lambda p: -p.detour):
        wp = p.waypoints
        pax.plot(wp[:, 0], wp[:, 1], "-", color=cmap(norm(100 * p.detour)), lw=1.8)
    if front:
        wp = front[0].waypoints
        pax.plot(*wp[0], "o", color="#2ca02c", ms=8, label="start")
        pax.plot(*wp[-1], "*", color="#d62728", ms=12, label="goal")
        pax.legend(fontsize=8, loc="upper right")
    danger_legend(pax, grid, coefficients)
    pax.set_title("the front's paths, coloured by detour; objects by danger", fontsize=9)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def route_figure(panels: Sequence[tuple[str, Grid, Sequence[tuple[str, np.ndarray]], Mapping[int, float],
                                        Sequence[tuple[str, tuple[float, float]]]]], title: str = "") -> Figure:
    """One panel per storey of a route: its floor, objects by danger, its legs, its landings.

    ``panels`` holds ``(storey, grid, [(label, waypoints), ...], coefficients, [(landing label, (x, y)), ...])``.
    """
    n = max(1, len(panels))
    fig = new_figure((min(20.0, 6.0 * n + 1.0), 5.6))
    axes = fig.subplots(1, n, squeeze=False)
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
