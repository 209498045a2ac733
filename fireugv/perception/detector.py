"""Per-pixel fire probability from an RGB image and a registered thermal image.

Cues (each a soft probability in [0, 1]):

- thermal: ``sigmoid((T - hot_c) / hot_scale_c)``, gated by contrast over the scene's median;
- flame colour: hue in [0, ``flame_hue_max``], high saturation and value (HSV);
- colour availability: the local colour/contrast left in the RGB image. Smoke veils RGB toward
  grey, so where it is low the colour cue abstains instead of voting "no fire".

Modes (one class each, chosen by ``make_detector``): ``thermal_only`` (fooled by radiators),
``rgb_only`` (blinded by smoke), ``fused`` = thermal AND (flame colour where colour is available,
else much hotter than any radiator), ``none`` (no camera channel: the LiDAR-only ablation).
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
    contrast = _sigmoid((temp - np.median(temp) - cfg.contrast_c) / cfg.hot_scale_c)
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


def colour_availability(rgb: np.ndarray, cfg: PerceptionConfig) -> np.ndarray:
    """(H, W) in [0, 1]: how much colour and contrast the RGB still carries around each pixel."""
    f = rgb.astype(np.float32) / 255.0
    sat = f.max(axis=-1) - f.min(axis=-1)
    lum = f.mean(axis=-1)
    mean = cv2.blur(lum, (7, 7))
    std = np.sqrt(np.maximum(cv2.blur(lum * lum, (7, 7)) - mean * mean, 0.0))
    local = cv2.dilate(np.maximum(sat, 3.0 * std), np.ones((7, 7), np.uint8))
    return _sigmoid((local - cfg.visibility_sat) / 0.03).astype(np.float32)


class FusedDetector:
    """Thermal evidence confirmed by flame colour; where smoke hides colour, only very hot counts."""

    mode = "fused"

    def __init__(self, cfg: PerceptionConfig):
        self.cfg = cfg

    def detect(self, rgb: np.ndarray, temp: np.ndarray) -> np.ndarray:
        c = self.cfg
        avail = colour_availability(rgb, c)
        very_hot = _sigmoid((temp - c.fused_hot_c) / c.hot_scale_c)
        return (
            thermal_cue(temp, c) * (avail * flame_cue(rgb, c) + (1.0 - avail) * very_hot)
        ).astype(np.float32)


class ThermalOnlyDetector:
    mode = "thermal_only"

    def __init__(self, cfg: PerceptionConfig):
        self.cfg = cfg

    def detect(self, rgb: np.ndarray, temp: np.ndarray) -> np.ndarray:
        return thermal_cue(temp, self.cfg)


class RgbOnlyDetector:
    mode = "rgb_only"

    def __init__(self, cfg: PerceptionConfig):
        self.cfg = cfg

    def detect(self, rgb: np.ndarray, temp: np.ndarray) -> np.ndarray:
        return flame_cue(rgb, self.cfg)


class NoDetector:
    """The ablation without camera fire detection: the heat channel stays empty."""

    mode = "none"

    def __init__(self, cfg: PerceptionConfig):
        self.cfg = cfg

    def detect(self, rgb: np.ndarray, temp: np.ndarray) -> np.ndarray:
        return np.zeros(rgb.shape[:2], dtype=np.float32)


_DETECTORS = {d.mode: d for d in (FusedDetector, ThermalOnlyDetector, RgbOnlyDetector, NoDetector)}


def make_detector(cfg: PerceptionConfig):
    """The detector for ``cfg.mode``."""
    if cfg.mode not in _DETECTORS:
        raise ValueError(f"perception.mode: expected one of {', '.join(MODES)}, got {cfg.mode!r}")
    return _DETECTORS[cfg.mode](cfg)
