"""AprilTag perception: detect the pad's tag36h11 in a camera image and express it in the body frame (Eq. 1).

pupil-apriltags (the `deploy` extra) gives the tag's pose in the camera frame (x right, y down, z optical);
`tag_in_body` applies the calibrated extrinsics. The rest of the chain (gear offset, world frame, h) needs the
vehicle's attitude and happens in the node (wavelander.deploy.estimator.pad_geometry).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wavelander.config.deploy import DeployConfig
from wavelander.deploy.estimator import Extrinsics, tag_in_body
from wavelander.errors import WavelanderError


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole camera parameters in pixels."""

    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_fovy(cls, fovy_deg: float, width: int, height: int) -> Intrinsics:
        """A distortion-free camera with square pixels and a vertical field of view (MuJoCo's cameras)."""
        f = height / 2 / np.tan(np.radians(fovy_deg) / 2)
        return cls(f, f, width / 2, height / 2)


def extrinsics(cfg: DeployConfig) -> Extrinsics:
    """The configured camera-to-body extrinsics."""
    return Extrinsics(
        r_body_cam=np.asarray(cfg.camera_rotation, dtype=float).reshape(3, 3),
        p_body_cam=np.asarray(cfg.camera_position_m, dtype=float),
    )


class TagDetector:
    """One tag36h11 id of known size seen by one calibrated camera."""

    def __init__(self, tag_id: int, tag_size_m: float, intrinsics: Intrinsics, ext: Extrinsics) -> None:
        try:
            from pupil_apriltags import Detector
        except ImportError:
            raise WavelanderError(
                "pupil-apriltags is not installed",
                fix="pip install 'wavelander[deploy]' (or pip install pupil-apriltags)",
            ) from None
        self.detector = Detector(families="tag36h11", nthreads=1, quad_decimate=1.0)
        self.tag_id = tag_id
        self.tag_size_m = tag_size_m
        self.intrinsics = intrinsics
        self.ext = ext

    def camera_pose(self, gray: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """(R_cam_tag, P_cam_tag) of the tag in a grey image [H, W] uint8, or None when it is not seen."""
        c = self.intrinsics
        found = self.detector.detect(
            np.ascontiguousarray(gray),
            estimate_tag_pose=True,
            camera_params=(c.fx, c.fy, c.cx, c.cy),
            tag_size=self.tag_size_m,
        )
        hits = [d for d in found if d.tag_id == self.tag_id and d.hamming == 0]
        if not hits:
            return None
        return np.asarray(hits[0].pose_R, dtype=float), np.asarray(hits[0].pose_t, dtype=float).ravel()

    def measure(self, gray: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """(R_body_pad, P_body->tag) in the body frame (Eq. 1), or None when the tag is not seen."""
        pose = self.camera_pose(gray)
        return None if pose is None else tag_in_body(*pose, self.ext)
