"""Per-pixel fire probability from an RGB image and a registered thermal image.

Cues (each a soft probability in [0, 1]):

- thermal: ``sigmoid((T - hot_c) / hot_scale_c)``, gated by contrast over the scene's median;
- flame colour: hue in [0, ``flame_hue_max``], high saturation and value (HSV).

Modes (one class each, chosen by ``make_detector``): ``thermal_only`` (warm is fire: it must be
sensitive enough for weak fires behind smoke, so it takes radiators for fires), ``rgb_only``
(blinded by smoke), ``fused`` = warm AND (flame-coloured OR hotter than any radiator), ``none``
(no camera channel: the LiDAR-only ablation).
"""

from __future__ import annotations

import cv2
import numpy as np

from ..config import PerceptionConfig

MODES = ("fused", "thermal_only", "rgb_only", "none")


def _sigmoid(x):
    return 1.0 / (1.0 + np.exp(-x))


def thermal_cue(temp: np.ndarray, cfg: PerceptionConfig) -> np.ndarray:
    """(H, W) probability that a pixel is hot enough, and hotter than the scene, to burn."""
    hot = _sigmoid((temp - cfg.hot_c) / cfg.hot_scale_c)
    background = np.percentile(temp, 20)  # not the median: a close fire may fill half the view
    contrast = _sigmoid((temp - background - cfg.contrast_c) / cfg.hot_scale_c)
    return (hot * contrast).astype(np.float32)


def flame_cue(rgb: np.ndarray, cfg: PerceptionConfig) -> np.ndarray:
    """(H, W) probability that a pixel has flame colour (yellow-orange-red, saturated, bright)."""
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV_FULL).astype(np.float32)
    hue = hsv[..., 0] * (360.0 / 256.0)
    sat, val = hsv[..., 1] / 255.0, hsv[..., 2] / 255.0
    hue_ok = _sigmoid((cfg.flame_hue_max - hue) / 4.0) * _sigmoid((hue + 8.0) / 4.0)
    return (
        hue_ok
        * _sigmoid((sat - cfg.flame_sat_min) / 0.05)
        * _sigmoid((val - cfg.flame_val_min) / 0.05)
    ).astype(np.float32)


class _Detector:
    """A detector is built from its config and has one verb, ``detect(rgb, temp) -> (H, W) prob``."""

    mode = ""
    sees = True
    """whether it looks at the cameras at all (the env reads them only for a detector that does)"""

    def __init__(self, cfg: PerceptionConfig):
        self.cfg = cfg


class FusedDetector(_Detector):
    """Thermal evidence confirmed by flame colour, or heat no radiator reaches.

    Warm and flame-coloured is a fire (even a weak one, in clear air). Warm and not flame-coloured
    is a radiator unless it is far hotter than any hot object (``fused_hot_c``): smoke washes the
    colour out of a flame but long-wave infrared still sees its heat.
    """

    mode = "fused"

    def detect(self, rgb: np.ndarray, temp: np.ndarray) -> np.ndarray:
        c = self.cfg
        very_hot = _sigmoid((temp - c.fused_hot_c) / c.hot_scale_c)
        return (thermal_cue(temp, c) * np.maximum(flame_cue(rgb, c), very_hot)).astype(np.float32)


class ThermalOnlyDetector(_Detector):
    mode = "thermal_only"

    def detect(self, rgb: np.ndarray, temp: np.ndarray) -> np.ndarray:
        return thermal_cue(temp, self.cfg)


class RgbOnlyDetector(_Detector):
    mode = "rgb_only"

    def detect(self, rgb: np.ndarray, temp: np.ndarray) -> np.ndarray:
        return flame_cue(rgb, self.cfg)


class NoDetector(_Detector):
    """The ablation without camera fire detection: the heat channel stays empty.

    The robot has no cameras (``sees`` is False): the env skips the camera reads and heat-grid
    updates, which with this detector's zero probabilities would keep every cell at ``l_min``.
    """

    mode = "none"
    sees = False

    def detect(self, rgb: np.ndarray, temp: np.ndarray) -> np.ndarray:
        return np.zeros(rgb.shape[:2], dtype=np.float32)


_DETECTORS = {d.mode: d for d in (FusedDetector, ThermalOnlyDetector, RgbOnlyDetector, NoDetector)}


def make_detector(cfg: PerceptionConfig):
    """The detector for ``cfg.mode``."""
    if cfg.mode not in _DETECTORS:
        raise ValueError(f"perception.mode: expected one of {', '.join(MODES)}, got {cfg.mode!r}")
    return _DETECTORS[cfg.mode](cfg)
