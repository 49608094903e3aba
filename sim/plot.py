"""plot.png of a run: where everyone went, and what the follower estimated and chose.

Drawn once, at the end, from the run's own logs (groundtruth.csv, and frames.csv when a
pipeline ran) with matplotlib's Agg backend; written atomically. Panels, top to bottom:
- map (world frame, m): obstacles, the robot's path, the target's (bold where she is
  occluded: visible fraction below ``min_visible``), the other people's, and contact
  onsets (x at the robot's position);
- distance (m) robot - target over time: true, estimated (pipeline), and the set
  following distance; occlusion spans shaded;
- with a pipeline: its Re-ID state, and who its target was (frames.csv ``target_is``).
"""
from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from mpf.logio import write_bytes_atomic
from sim.contacts import ContactLog
from sim.world import World

SIZE_PX = (900, 1100)
"""plot.png's width and height (px)."""
DPI = 100
STATES = ("INITIAL", "INITIAL_TRAINING", "TRACKING", "REID")
NONE = "(none)"


def read_columns(path: Path) -> dict[str, np.ndarray]:
    """A CSV log as column name -> (N,) float array (empty cells NaN) or, for columns
    that are not numbers, (N,) str array."""
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    columns = {}
    for i, name in enumerate(header):
        values = [row[i] for row in rows]
        try:
            columns[name] = np.array([float(v) if v != "" else np.nan for v in values])
        except ValueError:
            columns[name] = np.array(values, dtype=str)
    return columns


def spans(t: np.ndarray, mask: np.ndarray) -> list[tuple[float, float]]:
    """[start, end] times (s) of the runs of True in ``mask`` over samples ``t``."""
    out, start = [], None
    for ti, m in zip(t, mask):
        if m and start is None:
            start = ti
        elif not m and start is not None:
            out.append((start, ti))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def draw_plot(groundtruth: dict[str, np.ndarray], frames: dict[str, np.ndarray] | None, names: list[str],
              target: str, obstacles: list[np.ndarray], contacts: list[dict], follow_distance: float,
              min_visible: float) -> bytes:
    """The PNG (SIZE_PX) of a run's logs (``read_columns``), its people's ``names`` with
    the ``target``'s, obstacle outlines ((K, 2) world points) and contact onsets
    (metrics.json ``contacts``)."""
    from matplotlib.figure import Figure

    gt = groundtruth
    t = gt["t"]
    rows = 4 if frames is not None else 2
    fig = Figure(figsize=(SIZE_PX[0] / DPI, SIZE_PX[1] / DPI), dpi=DPI)
    grid = fig.add_gridspec(rows, 1, height_ratios=[3.0] + [1.0] * (rows - 1), hspace=0.35, left=0.17, right=0.97,
                            top=0.96, bottom=0.05)
    ax = fig.add_subplot(grid[0])
    for polygon in obstacles:
        ax.fill(polygon[:, 0], polygon[:, 1], color="0.8", zorder=0)
    ax.plot(gt["robot_x"], gt["robot_y"], color="k", lw=2, label="robot")
    occluded = ~(gt[f"{target}.visible_fraction"] >= min_visible)
    for name in names:
        x, y = gt[f"{name}.x"], gt[f"{name}.y"]
        if name == target:
            line, = ax.plot(x, y, color="tab:red", lw=2, label=f"{name} (target)")
            ax.plot(np.where(occluded, x, np.nan), np.where(occluded, y, np.nan), color="tab:red", lw=5,
                    alpha=0.4, label="target occluded")
        else:
            line, = ax.plot(x, y, lw=1, alpha=0.7, label=name)
        ax.plot(x[:1], y[:1], "o", color=line.get_color(), ms=4)  # where she starts
    for contact in contacts:
        i = min(int(np.searchsorted(t, contact["t"])), len(t) - 1)
        ax.plot(gt["robot_x"][i], gt["robot_y"][i], "x", color="m", ms=10, mew=2)
        ax.annotate(f"{contact['person']} {contact['t']:.1f} s" + (" at fault" if contact["at_fault"] else ""),
                    (gt["robot_x"][i], gt["robot_y"][i]), fontsize=7, color="m")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"map: {len(contacts)} contacts (x)", fontsize=9)
    ax.legend(fontsize=7, loc="best", ncol=2)

    hidden = spans(t, occluded)
    ax = fig.add_subplot(grid[1])
    true = np.hypot(gt[f"{target}.x"] - gt["robot_x"], gt[f"{target}.y"] - gt["robot_y"])
    ax.plot(t, true, color="k", label="true")
    if frames is not None:
        odom = {ti: i for i, ti in enumerate(t)}
        at = np.array([odom.get(ti, -1) for ti in frames["t"]], dtype=int)
        ok = at >= 0
        est = np.hypot(frames["target_x"][ok] - gt["odom_x"][at[ok]], frames["target_y"][ok] - gt["odom_y"][at[ok]])
        ax.plot(frames["t"][ok], est, ".", color="tab:blue", ms=3, label="estimated")
    ax.axhline(follow_distance, color="0.5", ls="--", lw=1, label="following distance")
    ax.set_ylim(0.0, max(np.nanmax(true), follow_distance) * 1.1)
    shade(ax, hidden)
    ax.set_ylabel("distance (m)")
    ax.legend(fontsize=7, loc="upper right")
    if frames is not None:
        ax = fig.add_subplot(grid[2], sharex=ax)
        ax.plot(frames["t"], [STATES.index(s) if s in STATES else np.nan for s in frames["state"]], drawstyle="steps-post")
        ax.set_yticks(range(len(STATES)), STATES, fontsize=7)
        ax.set_ylabel("Re-ID")
        shade(ax, hidden)
        ax = fig.add_subplot(grid[3], sharex=ax)
        who = [NONE] + list(names)
        followed = np.array([who.index(n) if n in who else 0 for n in
                             (s if s else NONE for s in frames["target_is"])])
        colours = np.where(followed == who.index(target), "tab:green", np.where(followed == 0, "0.6", "tab:red"))
        ax.scatter(frames["t"], followed, c=colours, s=6)
        ax.set_yticks(range(len(who)), who, fontsize=7)
        ax.set_ylabel("followed")
        shade(ax, hidden)
    ax.set_xlabel("t (s)")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    return buffer.getvalue()


def shade(ax, intervals: list[tuple[float, float]]) -> None:
    """Grey bands over the time ``intervals`` (s): the target occluded."""
    for a, b in intervals:
        ax.axvspan(a, b, color="0.85", zorder=0)


def write_plot(out: Path, world: World, contacts: ContactLog, with_frames: bool, min_visible: float) -> None:
    """plot.png in ``out`` from groundtruth.csv there (and frames.csv ``with_frames``);
    ``world``: the people, target, obstacles and following distance; ``contacts``: the
    run's ``sim.contacts.ContactLog``; ``min_visible``: the detector's smallest visible
    fraction (below it the target counts as occluded)."""
    png = draw_plot(read_columns(out / "groundtruth.csv"),
                    read_columns(out / "frames.csv") if with_frames else None, list(world.names),
                    world.names[world.target_index], world.layout.polygons(), contacts.summary()["contacts"],
                    world.scenario.follow.distance, min_visible)
    write_bytes_atomic(out / "plot.png", png)
