"""Ground truth seen by the camera: visible person boxes and visible fractions.

The visible box comes from the segmentation render (pixels of the person's geoms that
the camera sees). The visible fraction divides that pixel count by the person's
unoccluded, unclipped silhouette, rasterised from the projected convex hulls of its
body parts, so occlusion by people or walls and leaving the image both lower it.
"""
from __future__ import annotations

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


def silhouette(parts_world: list[np.ndarray], pose: CameraPose, k: CameraIntrinsics,
               near: float = 0.05) -> tuple[int, int, np.ndarray | None]:
    """Pixel area (all, and inside the image) and box [u_tl, v_tl, u_br, v_br] of the
    union of the projected convex parts, not clipped to the image; (0, 0, None) when
    nothing is in front of the camera."""
    hulls = []
    for part in parts_world:
        opt = pose.to_optical(part)
        opt = opt[opt[:, 2] > near]
        if len(opt) < 3:
            continue
        u = k.fx * opt[:, 0] / opt[:, 2] + k.cx
        v = k.fy * opt[:, 1] / opt[:, 2] + k.cy
        hulls.append(cv2.convexHull(np.stack([u, v], 1).astype(np.float32)).reshape(-1, 2))
    if not hulls:
        return 0, 0, None
    allpts = np.concatenate(hulls)
    box = np.concatenate([allpts.min(0), allpts.max(0)]).astype(float)
    lo = np.floor(allpts.min(0)).astype(int)
    size = np.ceil(allpts.max(0)).astype(int) - lo + 1
    if size.prod() > 64 * k.width * k.height:  # absurdly close: count hull areas
        return int(sum(cv2.contourArea(h) for h in hulls)), k.width * k.height, box
    canvas = np.zeros((size[1], size[0]), np.uint8)
    for hull in hulls:
        cv2.fillConvexPoly(canvas, np.round(hull - lo).astype(np.int32), 1)
    u0, v0 = max(-lo[0], 0), max(-lo[1], 0)
    inside = canvas[v0:max(k.height - lo[1], 0), u0:max(k.width - lo[0], 0)]
    return int(np.count_nonzero(canvas)), int(np.count_nonzero(inside)), box


def person_views(labels: np.ndarray, parts: list[list[np.ndarray]], pose: CameraPose,
                 k: CameraIntrinsics) -> list[PersonView]:
    """PersonView per person (order of ``parts``) for one frame."""
    boxes, counts = visible_boxes(labels, len(parts))
    views = []
    for box, count, person_parts in zip(boxes, counts, parts):
        full, inside, full_box = silhouette(person_parts, pose, k)
        if box is None:
            views.append(PersonView(None, 0.0, 0, full_box, 0.0))
            continue
        fraction = min(1.0, count / full) if full > 0 else 1.0
        unoccluded = min(1.0, count / inside) if inside > 0 else 1.0
        views.append(PersonView(box, float(fraction), int(count), full_box, float(unoccluded)))
    return views
