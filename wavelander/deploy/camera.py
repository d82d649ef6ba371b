"""The tag estimate from a real camera, in the node's own process: frames from a V4L2 device (or a video file)
through ffmpeg (imageio-ffmpeg), the tag detector on each, written into the node's Telemetry.

In-process because a second MAVLink sender on the node's udpin port would take over the reply address that
pymavlink learns from the last sender. Each measurement is stamped with the monotonic time the frame arrived;
the node treats it exactly like a LANDING_TARGET.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterator

import numpy as np

from wavelander.config.deploy import DeployConfig
from wavelander.deploy.perception import Intrinsics, TagDetector, extrinsics
from wavelander.deploy.telemetry import Telemetry
from wavelander.errors import WavelanderError


def grey_frames(source: str, width: int, height: int) -> Iterator[np.ndarray]:
    """Grey frames [H, W] uint8 from a V4L2 device (/dev/videoN) or a video file, scaled to width x height."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise WavelanderError("imageio-ffmpeg is not installed", fix="pip install 'wavelander[deploy]'") from None
    input_params = ["-f", "v4l2"] if source.startswith("/dev/video") else None
    reader = imageio_ffmpeg.read_frames(
        source, pix_fmt="gray", bits_per_pixel=8, input_params=input_params, output_params=["-s", f"{width}x{height}"]
    )
    try:
        next(reader)  # metadata
    except (OSError, RuntimeError, StopIteration) as error:
        raise WavelanderError(f"cannot read camera '{source}' ({error})", fix="check deploy.camera") from None
    for frame in reader:
        yield np.frombuffer(frame, dtype=np.uint8).reshape(height, width)


class CameraTagSource:
    """A thread that runs the detector on every frame and hands each result to a callback."""

    def __init__(self, cfg: DeployConfig) -> None:
        if cfg.camera is None or cfg.camera_intrinsics is None:
            raise WavelanderError(
                "an onboard camera needs deploy.camera and deploy.camera_intrinsics",
                fix="set deploy.camera=/dev/video0 and deploy.camera_intrinsics=[fx,fy,cx,cy] from its calibration",
            )
        fx, fy, cx, cy = cfg.camera_intrinsics
        self.source = cfg.camera
        self.width, self.height = cfg.camera_size
        self.detector = TagDetector(cfg.tags, Intrinsics(fx, fy, cx, cy), extrinsics(cfg))
        self.stop = threading.Event()
        self.frames = 0
        self.detections = 0

    def run(self, on_measurement: Callable[[float, tuple[np.ndarray, np.ndarray] | None], None]) -> None:
        """Read and detect until the source ends or stop is set; on_measurement(time, (R_body_pad, P_body_pad))."""
        for gray in grey_frames(self.source, self.width, self.height):
            if self.stop.is_set():
                return
            seen = self.detector.measure(gray)
            self.frames += 1
            self.detections += seen is not None
            on_measurement(time.monotonic(), seen)

    def feed(self, tel: Telemetry) -> threading.Thread:
        """Start a daemon thread writing every detection into tel (the stamp last, so the node sees a new one
        only when position and rotation are in)."""

        def write(t: float, seen: tuple[np.ndarray, np.ndarray] | None) -> None:
            if seen is not None:
                tel.tag_rotation, tel.tag_position = seen
                tel.tag_time = t
                tel.tag_stamp = t

        thread = threading.Thread(target=self.run, args=(write,), daemon=True)
        thread.start()
        return thread
