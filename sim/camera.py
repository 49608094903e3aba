"""The simulated D435i colour stream: intrinsics, offscreen RGB + segmentation, effects.

A frame is rendered at its capture time and handed out after the configured latency;
effects (motion blur, exposure, sensor noise, drops) are applied to the RGB image only,
never to the segmentation used for ground truth.
"""
from __future__ import annotations

import math
import sys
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

    The segmentation can be rendered for a rectangle of the image only (the off-axis
    frustum of that rectangle at the same pixel pitch), so its cost scales with the
    rectangle's area; the pixels it returns are those of the whole-image render.
    """

    def __init__(self, model: mujoco.MjModel, cfg: CameraConfig, shadows: bool = False):
        width, height = cfg.resolution
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        self._model, self._size = model, (width, height)
        self._rgb = mujoco.Renderer(model, height, width)
        self._camera = model.camera(CAMERA_NAME).id
        self._gl = mujoco.GLContext(width, height)
        self._gl.make_current()
        samples, model.vis.quality.offsamples = model.vis.quality.offsamples, 0
        try:  # one sample per pixel: ids are not blended (MuJoCo draws them unsmoothed anyway)
            self._context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_50)
        finally:
            model.vis.quality.offsamples = samples
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self._seg_scene = mujoco.MjvScene(model, maxgeom=self._rgb.scene.maxgeom)
        self._seg_camera = mujoco.MjvCamera()
        self._seg_camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._seg_camera.fixedcamid = self._camera
        self._perturb = mujoco.MjvPerturb()
        for scene in (self._rgb.scene, self._seg_scene):
            scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = shadows
            scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
            scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = False
        self._seg_scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = True
        self._seg_scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = True
        self._options = mujoco.MjvOption()  # geom groups 0-2 shown, collision group 3 hidden

    def render_rgb(self, data: mujoco.MjData) -> np.ndarray:
        """(H, W, 3) uint8 RGB image."""
        self._rgb.update_scene(data, self._camera, self._options)
        return self._rgb.render()

    def render_geom_ids(self, data: mujoco.MjData) -> np.ndarray:
        """(H, W) int32 geom id seen at each pixel, -1 for background or non-geoms."""
        width, height = self._size
        return self.segment(data, [(0, 0, width, height)])[0]

    def segment(self, data: mujoco.MjData, regions: list[tuple[int, int, int, int]]) -> list[np.ndarray]:
        """Per region [u0, v0, u1, v1) (px, inside the image) the (v1 - v0, u1 - u0) int32
        geom id seen at each of its pixels, -1 for background or non-geoms; one scene
        update, one render per region."""
        if not regions:
            return []
        width, height = self._size
        scene = self._seg_scene
        self._gl.make_current()
        mujoco.mjv_updateScene(self._model, data, self._options, self._perturb, self._seg_camera,
                               mujoco.mjtCatBit.mjCAT_ALL, scene)
        lut = np.full(scene.ngeom + 1, -1, np.int32)  # segid + 1 -> geom id
        for geom in scene.geoms[:scene.ngeom]:
            if geom.segid >= 0 and geom.objtype == mujoco.mjtObj.mjOBJ_GEOM:
                lut[geom.segid + 1] = geom.objid
        frusta = [(c.frustum_center - c.frustum_width, c.frustum_center + c.frustum_width,
                   c.frustum_top, c.frustum_bottom) for c in scene.camera]
        out = []
        for u0, v0, u1, v1 in regions:
            for cam, (left, right, top, bottom) in zip(scene.camera, frusta):
                # the frustum of the region: pixel edges map linearly onto the image's
                new_left, new_right = left + (right - left) * u0 / width, left + (right - left) * u1 / width
                cam.frustum_center, cam.frustum_width = 0.5 * (new_left + new_right), 0.5 * (new_right - new_left)
                cam.frustum_top = top - (top - bottom) * v0 / height
                cam.frustum_bottom = top - (top - bottom) * v1 / height
            rect = mujoco.MjrRect(0, 0, u1 - u0, v1 - v0)
            mujoco.mjr_render(rect, scene, self._context)
            colour = np.empty((v1 - v0, u1 - u0, 3), np.uint8)
            mujoco.mjr_readPixels(colour, None, rect, self._context)
            colour = colour[::-1]  # OpenGL rows run bottom-up
            if len(lut) <= 256:  # every segid + 1 fits the red byte; green and blue are 0
                out.append(lut[colour[..., 0]])
            else:
                colour = colour.astype(np.int32)
                out.append(lut[colour[..., 0] | (colour[..., 1] << 8) | (colour[..., 2] << 16)])
        return out

    def close(self) -> None:
        """Free both GL contexts (idempotent). The segmentation context is made current
        first: freeing an MjrContext deletes its GL objects in whichever context is
        current, which could be another renderer's."""
        self._rgb.close()
        if self._gl is not None:
            self._gl.make_current()
            self._context.free()
            self._gl.free()
            self._gl = None

    def __del__(self, _finalizing=sys.is_finalizing):  # (bound now: module globals go at exit)
        # not when __init__ failed, nor at interpreter exit (EGL may be gone; so is the process)
        if hasattr(self, "_context") and not _finalizing():
            self.close()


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
