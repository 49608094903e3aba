"""Rendering a re-ID data set of identities and storing it as a compressed .npz.

Identities are packed group by group (look-alikes with their base) onto stages of at
most ``STAGE_PEOPLE`` people in a random arena; each stage renders frames until every
one of its identities has ``views`` kept views. One model compile per stage; the
camera, people and lights move per frame. Deterministic from the seed on one machine.
"""
from __future__ import annotations

import dataclasses
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mpf.perception.boxes import crop_resize
from sim.arenas import ArenaConfig
from sim.reid_data.floor import FreeFloor
from sim.reid_data.identities import Identity
from sim.reid_data.shots import LIGHT_RANGE, camera_pose, kept_views, placements
from sim.reid_data.stage import Stage

CROP_SIZE = (64, 128)
"""Stored crop (width, height) px: the pipeline's descriptor input."""
STAGE_PEOPLE = 16
ARENAS = ("open", "corridor", "room", "lab_corridor")
ARENA_WEIGHTS = (0.15, 0.3, 0.3, 0.25)
META_FIELDS = ("distance", "bearing", "heading", "light", "unoccluded", "side_cut", "vertical_cut")
"""Per-crop fields of ``View`` stored next to the crops."""


@dataclass
class ReidData:
    """A rendered data set.

    crops : (N, 128, 64, 3) uint8 RGB. labels : (N,) int identity labels.
    meta : per-crop arrays named META_FIELDS, plus ``box_height`` (px) and ``arena``.
    identities : the identities, index = label. info : how it was made (JSON-able).
    """

    crops: np.ndarray
    labels: np.ndarray
    meta: dict[str, np.ndarray]
    identities: list[Identity]
    info: dict

    @property
    def groups(self) -> np.ndarray:
        """(N,) group label of each crop (its identity's base)."""
        return np.array([i.group for i in self.identities])[self.labels]


def _stages(identities: list[Identity]) -> list[list[Identity]]:
    """Consecutive groups packed into stages of at most STAGE_PEOPLE identities."""
    groups: dict[int, list[Identity]] = {}
    for ident in identities:
        groups.setdefault(ident.group, []).append(ident)
    out: list[list[Identity]] = [[]]
    for members in groups.values():
        if out[-1] and len(out[-1]) + len(members) > STAGE_PEOPLE:
            out.append([])
        out[-1].extend(members)
    return [s for s in out if s]


def render_stage(identities: list[Identity], views: int, rng: np.random.Generator
                 ) -> tuple[list[np.ndarray], list[int], list[dict]]:
    """Crops, labels and meta rows of ``views`` kept views of each identity on one stage."""
    arena = ArenaConfig(type=str(rng.choice(ARENAS, p=ARENA_WEIGHTS)),
                        texture_seed=int(rng.integers(1 << 16)))
    stage = Stage(identities, arena)
    floor = FreeFloor(stage.layout)
    k = stage.intrinsics
    counts = np.zeros(len(identities), int)
    crops, labels, meta = [], [], []
    try:
        for _ in range(8 * views * len(identities)):
            needy = np.flatnonzero(counts < views)
            if len(needy) == 0:
                break
            rest = np.flatnonzero(counts >= views)
            order = list(rng.permutation(needy)) + list(rng.permutation(rest))
            camera = camera_pose(floor, rng)
            placed = placements(floor, camera, order, rng)
            if not placed:
                continue
            light = float(rng.uniform(*LIGHT_RANGE))
            image, person_views = stage.shoot(camera, placed, light)
            kept = [v for v in kept_views(camera, placed, person_views, light, k.width, k.height, rng)
                    if counts[v.index] < views]
            if not kept:
                continue
            for view, crop in zip(kept, crop_resize(image, np.stack([v.box for v in kept]), CROP_SIZE)):
                counts[view.index] += 1
                crops.append(crop)
                labels.append(identities[view.index].label)
                row = {f: getattr(view, f) for f in META_FIELDS}
                row.update(box_height=float(view.box[3] - view.box[1]), arena=ARENAS.index(arena.type))
                meta.append(row)
    finally:
        stage.close()
    return crops, labels, meta


def _render_numbered_stage(job: tuple[int, list[Identity], int, int]) -> tuple[list, list, list]:
    n, members, views, seed = job
    return render_stage(members, views, np.random.default_rng([seed, n, 0x57A6E]))


def render_dataset(identities: list[Identity], views: int, seed: int,
                   progress: bool = True, jobs: int = 1) -> ReidData:
    """Render ``views`` views of every identity (labels must be 0..N-1 in order), in
    ``jobs`` processes; each stage has its own generator, so the bytes do not depend on
    ``jobs``."""
    from tqdm import tqdm

    start = time.perf_counter()
    crops, labels, rows = [], [], []
    work = [(n, members, views, seed) for n, members in enumerate(_stages(identities))]
    bar = tqdm(total=len(identities), unit="id", disable=not progress, desc="rendering")
    pool = None
    if jobs > 1:
        import multiprocessing

        from sim.regress.runner import init_worker

        pool = multiprocessing.get_context("spawn").Pool(jobs, initializer=init_worker)
    try:
        results = pool.imap(_render_numbered_stage, work) if pool else map(_render_numbered_stage, work)
        for (_, members, _, _), (c, lab, m) in zip(work, results):
            crops += c
            labels += lab
            rows += m
            bar.update(len(members))
    finally:
        if pool is not None:
            pool.terminate()
        bar.close()
    meta = {f: np.array([r[f] for r in rows]) for f in (*META_FIELDS, "box_height", "arena")}
    info = dict(seed=seed, identities=len(identities), views=views, crops=len(crops),
                crop_size=list(CROP_SIZE), render_seconds=round(time.perf_counter() - start, 1),
                render_jobs=jobs)
    return ReidData(np.stack(crops), np.array(labels, np.int32), meta, list(identities), info)


def save(data: ReidData, path: Path) -> None:
    """Write ``data`` to ``path`` (.npz, compressed), atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp.npz")
    idents = json.dumps([dataclasses.asdict(i) for i in data.identities])
    np.savez_compressed(tmp, crops=data.crops, labels=data.labels, identities=np.array(idents),
                        info=np.array(json.dumps(data.info)),
                        **{"meta_" + k: v for k, v in data.meta.items()})
    os.replace(tmp, path)


def load(path: Path) -> ReidData:
    """Read a data set written by ``save``."""
    from sim.humans.config import Appearance

    with np.load(Path(path)) as z:
        idents = []
        for d in json.loads(str(z["identities"])):
            look = {k: tuple(v) if isinstance(v, list) else v for k, v in d.pop("appearance").items()}
            idents.append(Identity(appearance=Appearance(**look), **d))
        meta = {k[5:]: z[k] for k in z.files if k.startswith("meta_")}
        return ReidData(z["crops"], z["labels"], meta, idents, json.loads(str(z["info"])))


def training_set(n_identities: int, views: int, seed: int, progress: bool = True,
                 jobs: int = 1) -> ReidData:
    """The training data set: ``training_identities(n_identities, seed)``, ``views`` each."""
    from sim.reid_data.identities import training_identities

    return render_dataset(training_identities(n_identities, seed), views, seed, progress, jobs)


def heldout_set(n_base: int, views: int, seed: int, progress: bool = True) -> ReidData:
    """The evaluation data set: ``heldout_identities(n_base, seed)`` (a base and one
    look-alike per band each), ``views`` each."""
    from sim.reid_data.identities import heldout_identities

    return render_dataset(heldout_identities(n_base, seed), views, seed, progress)
