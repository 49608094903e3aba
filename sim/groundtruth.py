"""Ground truth seen by the camera: visible person boxes and visible fractions.

The visible box comes from the segmentation render (pixels of the person's geoms that
the camera sees), rendered only for the image rectangles the people's projected outlines
can cover (``render_regions``). The visible fraction divides that pixel count by the
person's unoccluded, unclipped silhouette, rasterised from the projected convex hulls of
its body parts (only for people in view), so occlusion by people or walls and leaving
the image both lower it.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage

from mpf.camera import CameraIntrinsics


@dataclass(frozen=True)
class PersonView:
    """One person in one frame.

    box : visible box [u_tl, v_tl, u_br, v_br] (px) from segmentation, or None.
    visible_fraction : visible pixels / unoccluded, unclipped silhouette pixels, in [0, 1]
                       (lowered by occlusion and by leaving the image).
    unoccluded_fraction : visible pixels / silhouette pixels inside the image, in [0, 1]
                          (lowered by occlusion only: what matters to a detector).
    full_box : box of the unoccluded, unclipped silhouette (px), or None when the person
               is behind the camera.
    """

    box: np.ndarray | None
    visible_fraction: float
    pixels: int
    full_box: np.ndarray | None = None
    unoccluded_fraction: float = 0.0


@dataclass(frozen=True)
class CameraPose:
    """World pose of the optical frame: ``rotation`` (3,3) columns are the optical axes."""

    position: np.ndarray
    rotation: np.ndarray

    @staticmethod
    def from_mujoco(cam_xpos: np.ndarray, cam_xmat: np.ndarray) -> "CameraPose":
        """From MuJoCo camera axes (x right, y up, looking along -z)."""
        axes = cam_xmat.reshape(3, 3)
        return CameraPose(cam_xpos.copy(), axes * np.array([1.0, -1.0, -1.0]))

    def to_optical(self, points_world: np.ndarray) -> np.ndarray:
        """(N, 3) world points -> (N, 3) optical-frame points (m)."""
        return (points_world - self.position) @ self.rotation


def label_image(geom_ids: np.ndarray, geom_to_person: np.ndarray) -> np.ndarray:
    """(H, W) person index per pixel, -1 elsewhere, from (H, W) geom ids (-1 = none)."""
    lut = np.append(geom_to_person, -1)  # index -1 maps to the appended -1
    return lut[geom_ids]


def visible_boxes(labels: np.ndarray, n_people: int) -> tuple[list[np.ndarray | None], np.ndarray]:
    """Boxes (px, pixel-edge convention) and pixel counts per person from a label image."""
    counts = np.bincount(labels.ravel() + 1, minlength=n_people + 1)[1:n_people + 1]
    slices = ndimage.find_objects(labels + 1, max_label=n_people)  # label k + 1 is person k
    boxes: list[np.ndarray | None] = []
    for s in slices:
        if s is None:
            boxes.append(None)
        else:
            boxes.append(np.array([s[1].start, s[0].start, s[1].stop, s[0].stop], dtype=float))
    return boxes, counts


@dataclass(frozen=True)
class Outline:
    """A person's body parts projected into the image, occlusion ignored.

    hulls : (K_i, 2) float32 convex hulls (u, v px) of the parts in front of the camera.
    box : [u_tl, v_tl, u_br, v_br] (px) of the hulls, not clipped to the image; None when
          nothing is in front of the camera.
    bounded : False when a part reaches within ``near`` of the camera plane, where its
              rendered image may extend beyond ``box``.
    """

    hulls: list[np.ndarray]
    box: np.ndarray | None
    bounded: bool


def outline(parts_world: list[np.ndarray], pose: CameraPose, k: CameraIntrinsics,
            near: float = 0.05) -> Outline:
    """Outline of the (N_i, 3) world-vertex convex parts of one person (projected in one
    batch, one hull per part)."""
    if not parts_world:
        return Outline([], None, True)
    opt = pose.to_optical(np.concatenate(parts_world))
    depth = opt[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = np.stack([k.fx * opt[:, 0] / depth + k.cx, k.fy * opt[:, 1] / depth + k.cy], 1).astype(np.float32)
    sizes = np.array([len(p) for p in parts_world])
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    front = depth > near
    n_front = np.add.reduceat(front, starts)
    n_ahead = np.add.reduceat(depth > 0.0, starts)
    bounded = not np.any((n_front < sizes) & (n_ahead > 0))
    hulls = []
    for start, size, count in zip(starts.tolist(), sizes.tolist(), n_front.tolist()):
        if count < 3:
            continue
        part = uv[start:start + size]
        hulls.append(cv2.convexHull(part if count == size else part[front[start:start + size]]).reshape(-1, 2))
    if not hulls:
        return Outline([], None, bounded)
    allpts = np.concatenate(hulls)
    return Outline(hulls, np.concatenate([allpts.min(0), allpts.max(0)]).astype(float), bounded)


def silhouette_area(shape: Outline, k: CameraIntrinsics) -> tuple[int, int]:
    """Pixel area of the union of the outline's hulls, all of it and inside the image
    ((0, 0) without hulls)."""
    if not shape.hulls:
        return 0, 0
    allpts = np.concatenate(shape.hulls)
    lo = np.floor(allpts.min(0)).astype(int)
    size = np.ceil(allpts.max(0)).astype(int) - lo + 1
    if size.prod() > 64 * k.width * k.height:  # absurdly close: count hull areas
        return int(sum(cv2.contourArea(h) for h in shape.hulls)), k.width * k.height
    canvas = np.zeros((size[1], size[0]), np.uint8)
    for hull in shape.hulls:
        cv2.fillConvexPoly(canvas, np.round(hull - lo).astype(np.int32), 1)
    u0, v0 = max(-lo[0], 0), max(-lo[1], 0)
    inside = canvas[v0:max(k.height - lo[1], 0), u0:max(k.width - lo[0], 0)]
    return int(np.count_nonzero(canvas)), int(np.count_nonzero(inside))


Rect = tuple[int, int, int, int]
"""[u0, v0, u1, v1) (px) of an image rectangle."""

REGION_MARGIN = 2
"""Pixels added around the outlines' boxes in ``render_regions`` (rounding of the raster)."""
MERGE_PIXELS = 30000
"""Two regions are rendered as one when their bounding rectangle adds at most this many
pixels: about the fixed cost of one more segmentation render (every geom is drawn again)
in pixels, as measured on llvmpipe with 96 and 194 geoms (default, crowd)."""


def _area(r: Rect) -> int:
    return (r[2] - r[0]) * (r[3] - r[1])


def _union(a: Rect, b: Rect) -> Rect:
    return min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3])


def _mergeable(regions: list[Rect]) -> tuple[int, int] | None:
    """The first pair (a < b) whose bounding rectangle adds at most MERGE_PIXELS, or None."""
    for a, b in itertools.combinations(range(len(regions)), 2):
        if _area(_union(regions[a], regions[b])) <= _area(regions[a]) + _area(regions[b]) + MERGE_PIXELS:
            return a, b
    return None


def render_regions(shapes: list[Outline], k: CameraIntrinsics) -> tuple[list[Rect], list[int]]:
    """Image rectangles that hold every pixel a person can cover, and per person the
    index of the one holding her outline's box plus REGION_MARGIN (-1: not in view).

    Each person's box is clipped to the image; boxes whose bounding rectangle adds at
    most MERGE_PIXELS to their areas are merged. The whole image when an outline is not
    bounded.
    """
    if not all(s.bounded for s in shapes):
        return [(0, 0, k.width, k.height)], [0] * len(shapes)
    regions: list[Rect] = []
    members: list[list[int]] = []
    for i, shape in enumerate(shapes):
        if shape.box is None:
            continue
        u0, v0 = (np.floor(shape.box[:2]).astype(int) - REGION_MARGIN).tolist()
        u1, v1 = (np.ceil(shape.box[2:]).astype(int) + REGION_MARGIN).tolist()
        rect = max(u0, 0), max(v0, 0), min(u1, k.width), min(v1, k.height)
        if rect[0] < rect[2] and rect[1] < rect[3]:
            regions.append(rect)
            members.append([i])
    while (pair := _mergeable(regions)) is not None:
        a, b = pair
        regions[a], members[a] = _union(regions[a], regions[b]), members[a] + members[b]
        del regions[b], members[b]
    owner = [-1] * len(shapes)
    for r, people in enumerate(members):
        for i in people:
            owner[i] = r
    return regions, owner


def person_views(labels: np.ndarray, shapes: list[Outline], k: CameraIntrinsics) -> list[PersonView]:
    """PersonView per person (order of ``shapes``) from the (H, W) label image of a frame."""
    boxes, counts = visible_boxes(labels, len(shapes))
    return [_view(box, count, shape, k) for box, count, shape in zip(boxes, counts, shapes)]


def _view(box: np.ndarray | None, count: int, shape: Outline, k: CameraIntrinsics) -> PersonView:
    if box is None:
        return PersonView(None, 0.0, 0, shape.box, 0.0)
    full, inside = silhouette_area(shape, k)
    fraction = min(1.0, count / full) if full > 0 else 1.0
    unoccluded = min(1.0, count / inside) if inside > 0 else 1.0
    return PersonView(box, float(fraction), int(count), shape.box, float(unoccluded))


def frame_views(geom_ids: list[np.ndarray], regions: list[Rect], owner: list[int],
                shapes: list[Outline], geom_to_person: np.ndarray,
                k: CameraIntrinsics) -> tuple[np.ndarray, list[PersonView]]:
    """(H, W) int16 label image (person index, -1 elsewhere) and PersonView per person of
    one frame, from the (v1 - v0, u1 - u0) geom ids rendered for each of ``regions``
    and ``owner``, the region of each person (``render_regions``)."""
    labels = np.full((k.height, k.width), -1, np.int16)
    for (u0, v0, u1, v1), ids in zip(regions, geom_ids):
        labels[v0:v1, u0:u1] = label_image(ids, geom_to_person)
    views = [PersonView(None, 0.0, 0, s.box, 0.0) for s in shapes]
    for r, (u0, v0, u1, v1) in enumerate(regions):
        boxes, counts = visible_boxes(labels[v0:v1, u0:u1], len(shapes))
        offset = np.array([u0, v0, u0, v0], dtype=float)
        for i in (i for i, o in enumerate(owner) if o == r):
            box = None if boxes[i] is None else boxes[i] + offset
            views[i] = _view(box, counts[i], shapes[i], k)
    return labels, views
