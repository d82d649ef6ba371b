"""Pad-relative state from a tag pose: the paper's transform chain, then a filter (paper, "Platform-Relative
Perception and Control").

Chain: P_body->tag = R_body_cam P_cam_tag + P_body->cam (Eq. 1, `tag_in_body`, run where the camera is);
P_gear->pad = P_body->tag - p_body->gear (Eq. 2) and P^world = R_world_body P^body (Eq. 3), h = -e_z^T P^world
(Eq. 4): the gear's height above the pad reference point, positive in flight and 0 at nominal contact. Every
frame is wavelander's own (ENU world, FLU body, z-up); MAVLink's NED/FRD is converted at the link only.

Filter: h, roll, pitch and e_xy are smoothed by a first-order low-pass y += a (x - y) per measurement; hdot
and de_xy/dt are the same low-pass applied to backward differences of the raw values. At a steady measurement
period T the low-pass delays slow signals by T (1 - a) / a; the difference adds T / 2 to the rates.
`PadFilter.lag_s` reports both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wavelander.deploy.frames import mat_to_quat
from wavelander.landing.attitude import quat_from_roll_pitch, roll_pitch_from_quat


@dataclass(frozen=True)
class Extrinsics:
    """Calibrated camera-to-body extrinsics (Eq. 1) and the landing-gear offset (Eq. 2), body frame FLU."""

    r_body_cam: np.ndarray
    """[3, 3] camera axes (x right, y down, z optical, as AprilTag poses use) expressed in the body frame."""
    p_body_cam: np.ndarray
    """[3] camera centre relative to the body origin, in metres."""


DOWNWARD_CAMERA = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
"""R_body_cam of a camera looking straight down with the image top towards the nose (camera x = -body y, camera
y = -body x, optical axis = -body z)."""
R_TAG_PAD = np.diag([1.0, -1.0, -1.0])
"""Pad axes in the tag frame: AprilTag's tag frame has x right, y down the printed image and z into the tag; the
tag lies on the pad with its image top towards the pad's +y."""


def tag_in_body(r_cam_tag: np.ndarray, p_cam_tag: np.ndarray, ext: Extrinsics) -> tuple[np.ndarray, np.ndarray]:
    """Pad orientation R_body_pad [3, 3] and tag position P_body->tag [3] in the body frame (Eq. 1)."""
    r_body_pad = ext.r_body_cam @ np.asarray(r_cam_tag) @ R_TAG_PAD
    p_body_tag = ext.r_body_cam @ np.asarray(p_cam_tag) + ext.p_body_cam
    return r_body_pad, p_body_tag


@dataclass(frozen=True)
class PadGeometry:
    """One instantaneous pad-relative measurement in the world frame (unfiltered)."""

    h: float
    """Gear height above the pad reference point along world z (Eq. 4), in metres."""
    pad_quat: np.ndarray
    """[4] pad orientation in the world (w, x, y, z)."""
    lateral_error: np.ndarray
    """[2] e_xy = p_tag_xy - p_xy: the pad reference point minus the body origin, world horizontal, in metres."""


def pad_geometry(
    p_body_tag: np.ndarray, r_body_pad: np.ndarray, r_world_body: np.ndarray, p_body_gear: np.ndarray
) -> PadGeometry:
    """Eqs. 2-4: the gear-to-pad vector in the world, h, the pad attitude and the lateral error."""
    gear_to_pad = r_world_body @ (np.asarray(p_body_tag) - np.asarray(p_body_gear))
    body_to_pad = r_world_body @ np.asarray(p_body_tag)
    return PadGeometry(
        h=float(-gear_to_pad[2]),
        pad_quat=mat_to_quat(r_world_body @ r_body_pad),
        lateral_error=body_to_pad[:2].copy(),
    )


@dataclass(frozen=True)
class PadState:
    """Filtered pad-relative state: what the policy and the lateral controller consume."""

    t: float
    """Measurement time in seconds (the producer's clock)."""
    h: float
    hdot: float
    pad_quat: np.ndarray
    """[4] yaw-free pad orientation rebuilt from the filtered roll and pitch (w, x, y, z)."""
    lateral_error: np.ndarray
    """[2] filtered e_xy, in metres."""
    lateral_rate: np.ndarray
    """[2] filtered d(e_xy)/dt, in m/s."""


class PadFilter:
    """First-order low-pass on z = [h, roll, pitch, e_x, e_y], with filtered backward differences for the rates.

    Measurements (30 Hz) and control ticks (50 Hz) are not aligned: `predict` extrapolates the filtered state by
    its rates to the tick, so that the policy's tilt rate (a backward difference over the control period) sees a
    smooth tilt rather than one that stands still on some ticks and jumps on others.
    """

    def __init__(self, alpha: float, nominal_period_s: float) -> None:
        self.alpha = alpha
        self.nominal_period_s = nominal_period_s
        self.state: PadState | None = None
        self.count = 0
        self._t = 0.0
        self._raw = np.zeros(5)
        self._value = np.zeros(5)
        self._rate = np.zeros(5)

    @property
    def lag_s(self) -> tuple[float, float]:
        """Delay of (h, tilt) and of (hdot, lateral rate) for slow signals at the nominal measurement period."""
        smooth = self.nominal_period_s * (1.0 - self.alpha) / self.alpha
        return smooth, smooth + self.nominal_period_s / 2

    def reset(self) -> None:
        """Forget the history (after a gap: rates across it would be meaningless)."""
        self.state, self.count = None, 0

    def update(self, t: float, geometry: PadGeometry) -> PadState:
        """Fold in one measurement taken at time t; a repeated or older time is ignored."""
        roll, pitch = roll_pitch_from_quat(np.asarray(geometry.pad_quat))
        z = np.array([geometry.h, float(roll), float(pitch), *geometry.lateral_error])
        if self.state is None:
            self._value, self._rate = z, np.zeros(5)
        elif t > self._t:
            a = self.alpha
            self._value = self._value + a * (z - self._value)
            self._rate = self._rate + a * ((z - self._raw) / (t - self._t) - self._rate)
        else:
            return self.state
        self._t, self._raw = t, z
        self.count += 1
        self.state = self.predict(0.0)
        return self.state

    def predict(self, age: float) -> PadState:
        """The filtered state extrapolated by its rates to `age` seconds after the last measurement."""
        value = self._value + self._rate * age
        return PadState(
            t=self._t + age,
            h=float(value[0]),
            hdot=float(self._rate[0]),
            pad_quat=_level(value[1:3]),
            lateral_error=value[3:5].copy(),
            lateral_rate=self._rate[3:5].copy(),
        )


def _level(angles: np.ndarray) -> np.ndarray:
    return np.asarray(quat_from_roll_pitch(np.float64(angles[0]), np.float64(angles[1])), dtype=float)
