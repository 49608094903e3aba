"""The simulated D435i colour stream: intrinsics, offscreen RGB + segmentation, effects.

A frame is rendered at its capture time and handed out after the configured latency;
effects (motion blur, exposure, sensor noise, drops) are applied to the RGB image only,
never to the segmentation used for ground truth.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import cv2
import mujoco
import numpy as np

from mpf.camera import CameraIntrinsics, d435i_intrinsics

CAMERA_NAME = "dingo/d435i_color"


@dataclass(frozen=True)
class CameraEffects:
    """Optional image effects, each off by default."""

    motion_blur: bool = field(default=False, metadata=dict(
        doc="smear along the image motion caused by camera rotation during the exposure"))
    exposure_time: float = field(default=0.02, metadata=dict(
        doc="exposure time used by motion blur", unit="s", range=(0.0, 0.1)))
    noise_std: float = field(default=0.0, metadata=dict(
        doc="Gaussian sensor noise, std in 8-bit grey levels", range=(0.0, 50.0)))
    auto_exposure: bool = field(default=False, metadata=dict(
        doc="gain adapts the mean brightness toward 110/255 with a 0.5 s time constant"))
    gain: float = field(default=1.0, metadata=dict(doc="fixed image gain (exposure x gain)", range=(0.1, 4.0)))
    drop_rate: float = field(default=0.0, metadata=dict(
        doc="probability that a frame is dropped", range=(0.0, 0.9)))


@dataclass(frozen=True)
class CameraConfig:
    """The colour stream as a scenario sets it."""

    resolution: tuple[int, int] = field(default=(640, 360), metadata=dict(
        doc="image width, height (16:9; 640x360 and 1280x720 use factory intrinsics)", unit="px"))
    fps: Literal[6, 15, 30] = field(default=15, metadata=dict(doc="frame rate", unit="Hz"))
    latency: float = field(default=0.066, metadata=dict(
        doc="delay from capture to delivery", unit="s", range=(0.0, 1.0)))
    effects: CameraEffects = field(default_factory=CameraEffects)

    def __post_init__(self):
        width, height = self.resolution
        if width < 64 or height < 36 or abs(width * 9 - height * 16) > 16:
            raise ValueError(f"resolution {width}x{height} is not allowed; need a 16:9 size "
                             "of at least 64x36, e.g. 640x360 or 1280x720")

    def intrinsics(self) -> CameraIntrinsics:
        return d435i_intrinsics(*self.resolution)


def add_camera(spec: mujoco.MjSpec, body_name: str, cfg: CameraConfig) -> None:
    """Attach the colour camera to ``body_name`` (a REP-103 camera_link body).

    MuJoCo cameras look along their -z with y up; focal length and principal point are
    given in pixels so the rendered image matches the pinhole model exactly.
    """
    k = cfg.intrinsics()
    body = spec.body(body_name)
    cam = body.add_camera(name=CAMERA_NAME, xyaxes=[0, -1, 0, 0, 0, 1])
    cam.resolution = [k.width, k.height]
    cam.focal_pixel = [k.fx, k.fy]
    # MuJoCo's principal offset is measured from the image centre, opposite in sign.
    cam.principal_pixel = [k.width / 2 - k.cx, k.height / 2 - k.cy]
    cam.sensor_size = [k.width * 1e-5, k.height * 1e-5]


class Renderer:
    """Offscreen RGB and segmentation renders of the robot camera (shadows only when the
    scenario's lighting asks for them; reflections always off).

    ``render(data) -> (rgb (H,W,3) uint8, geom_ids (H,W) int32)``; geom id -1 is
    background or a non-geom object.
    """

    def __init__(self, model: mujoco.MjModel, cfg: CameraConfig, shadows: bool = False):
        width, height = cfg.resolution
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        self._rgb = mujoco.Renderer(model, height, width)
        self._seg = mujoco.Renderer(model, height, width)
        self._seg.enable_segmentation_rendering()
        self._camera = model.camera(CAMERA_NAME).id
        for r in (self._rgb, self._seg):
            r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = shadows
            r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
            r.scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = False
        self._options = mujoco.MjvOption()  # geom groups 0-2 shown, collision group 3 hidden

    def render_rgb(self, data: mujoco.MjData) -> np.ndarray:
        """(H, W, 3) uint8 RGB image."""
        self._rgb.update_scene(data, self._camera, self._options)
        return self._rgb.render()

    def render_geom_ids(self, data: mujoco.MjData) -> np.ndarray:
        """(H, W) int32 geom id seen at each pixel, -1 for background or non-geoms."""
        self._seg.update_scene(data, self._camera, self._options)
        seg = self._seg.render()
        return np.where(seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM), seg[..., 0], -1).astype(np.int32)

    def render(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        return self.render_rgb(data), self.render_geom_ids(data)

    def close(self) -> None:
        self._rgb.close()
        self._seg.close()


class ImageEffects:
    """Applies CameraEffects to rendered RGB frames; holds the auto-exposure state."""

    def __init__(self, cfg: CameraEffects, intrinsics: CameraIntrinsics, rng: np.random.Generator):
        self.cfg = cfg
        self._k = intrinsics
        self._rng = rng
        self._gain = cfg.gain
        self._last_stamp: float | None = None

    def dropped(self) -> bool:
        """Draw whether the next frame is lost (one draw per captured frame)."""
        return self.cfg.drop_rate > 0.0 and bool(self._rng.random() < self.cfg.drop_rate)

    def apply(self, rgb: np.ndarray, stamp: float, yaw_rate: float) -> np.ndarray:
        """Effects on one frame; ``yaw_rate`` (rad/s) is the camera's rotation rate."""
        cfg = self.cfg
        image = rgb
        if cfg.motion_blur:
            image = _horizontal_blur(image, abs(yaw_rate) * cfg.exposure_time * self._k.fx)
        gain = self._update_gain(image, stamp) if cfg.auto_exposure else cfg.gain
        if gain != 1.0 or cfg.noise_std > 0.0:
            out = image.astype(np.float32) * gain
            if cfg.noise_std > 0.0:
                out += self._rng.normal(0.0, cfg.noise_std, size=out.shape).astype(np.float32)
            image = np.clip(out, 0, 255).astype(np.uint8)
        return image

    def _update_gain(self, image: np.ndarray, stamp: float) -> float:
        """Gain for this frame: the previous one, moved toward 110 grey levels of mean
        brightness with a 0.5 s time constant."""
        dt = 0.0 if self._last_stamp is None else stamp - self._last_stamp
        self._last_stamp = stamp
        mean = float(image.mean()) * self._gain + 1e-3
        wanted = min(max(self._gain * 110.0 / mean, 0.25), 4.0)
        self._gain += (1.0 - math.exp(-dt / 0.5)) * (wanted - self._gain)
        return self._gain


def _horizontal_blur(image: np.ndarray, length_px: float) -> np.ndarray:
    length = int(round(length_px))
    if length < 2:
        return image
    kernel = np.full((1, length), 1.0 / length, np.float32)
    return cv2.filter2D(image, -1, kernel, borderType=cv2.BORDER_REFLECT)
