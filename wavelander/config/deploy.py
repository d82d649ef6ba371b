"""Schema of the deployment path: the MAVLink offboard node, the MAVLink-in-the-loop endpoint and video."""

from __future__ import annotations

from dataclasses import dataclass, field

from wavelander.config.fields import bounded

PERCEPTIONS = ("state", "apriltag")
"""Where a tag estimate can come from: the simulator's pose or the detector on rendered onboard frames."""


@dataclass
class MavlinkSimConfig:
    """`wavelander sim-mavlink`: our MuJoCo vehicle behind a MAVLink endpoint (not ArduPilot or PX4 SITL)."""

    connect: str = "udpout:127.0.0.1:14540"
    """Where the endpoint sends; the node listens there (udpin) and answers to the endpoint's address."""
    autopilot: str = "ardupilot"
    """Which autopilot the endpoint pretends to be in HEARTBEAT and mode handling: 'ardupilot' or 'px4'."""
    position_rate_hz: float = bounded(50.0, gt=0.0)
    """LOCAL_POSITION_NED rate (ArduPilot's and PX4's usual offboard stream rates are 10-50 Hz)."""
    attitude_rate_hz: float = bounded(50.0, gt=0.0)
    """ATTITUDE rate."""
    tag_rate_hz: float = bounded(30.0, gt=0.0)
    """LANDING_TARGET rate: the tag estimate a camera process would publish (a 30 fps camera)."""
    latency_s: float = bounded(0.0, ge=0.0)
    """One-way delay added to every message in both directions."""
    loss: float = bounded(0.0, ge=0.0, lt=1.0)
    """Probability of dropping each message, in both directions."""
    setpoint_timeout_s: float = bounded(0.5, gt=0.0)
    """With no valid setpoint for this long the vehicle holds (zero velocity), as PX4's offboard loss does."""
    perception: str = "state"
    """Where LANDING_TARGET comes from: 'state' (the simulator's pose plus tag_noise_*) or 'apriltag' (the tag
    detector on rendered onboard frames; needs offscreen GL and pupil-apriltags)."""
    tag_noise_m: float = bounded(0.0, ge=0.0)
    """Standard deviation of the published tag position, per axis, in metres."""
    tag_noise_rad: float = bounded(0.0, ge=0.0)
    """Standard deviation of the published tag orientation, per axis, in radians."""
    tag_dropout_after_s: float | None = None
    """Stop publishing the tag after this many seconds (fault injection); None: never."""
    link_dropout_after_s: float | None = None
    """Stop sending anything after this many seconds (fault injection); None: never."""
    refuse_mode: bool = False
    """Deny the mode change (fault injection)."""
    refuse_arm: bool = False
    """Deny arming (fault injection)."""
    start_armed: bool = True
    """Start hovering and armed, as a vehicle handed over to the landing node would be; False: disarmed, motors
    off (it falls once the clock starts, unless armed in time)."""
    init_height_m: float = bounded(1.2, gt=0.0)
    """Initial gear-to-pad height."""
    init_offset_m: list[float] = field(default_factory=lambda: [0.15, -0.1])
    """Initial horizontal offset of the vehicle from the pad centre (east, north), in metres."""
    duration_s: float = bounded(60.0, gt=0.0)
    """Serve at most this long from the client's first message (and wait at most this long for one)."""
    wave_seed: int = bounded(0, ge=0)
    """Episode index of the pad motion under the run's master seed (multisine.episode_rngs)."""
    with_node: bool = False
    """Also run `fly` against the endpoint in the same process, over loopback UDP (`--with-node`)."""
    origin: list[float] = field(default_factory=lambda: [47.397742, 8.545594, 488.0])
    """Geodetic point of the local NED origin (the pad's mean centre, also HOME_POSITION): latitude and
    longitude in degrees, altitude above mean sea level in metres (default: PX4 SITL's default home)."""

    def check(self) -> tuple[list[str], str] | None:
        """The autopilot flavour must be one the endpoint imitates."""
        if self.autopilot not in ("ardupilot", "px4"):
            return ["autopilot"], f"'{self.autopilot}' is not one of ardupilot, px4"
        if self.perception not in PERCEPTIONS:
            return ["perception"], f"'{self.perception}' is not one of {', '.join(PERCEPTIONS)}"
        if len(self.init_offset_m) != 2:
            return ["init_offset_m"], "need 2 numbers (east, north)"
        if len(self.origin) != 3:
            return ["origin"], "need 3 numbers (latitude deg, longitude deg, altitude m AMSL)"
        lat, lon, alt = self.origin
        if not (-90.0 < lat < 90.0 and -180.0 <= lon <= 180.0 and -500.0 <= alt <= 10000.0):
            return ["origin"], (
                f"{list(self.origin)} is off the globe: need latitude in (-90, 90), longitude in [-180, 180] "
                "and altitude in [-500, 10000] m"
            )
        return None


@dataclass
class RenderConfig:
    """`wavelander render`: which episodes are filmed and how."""

    episodes: int = bounded(1, ge=1)
    """First K evaluation episodes to film (seed i: its pad motion and initial state)."""
    perception: str = "state"
    """Tag estimate the node flies on: 'state' (the simulator's pose) or 'apriltag' (rendered frames)."""
    fps: int = bounded(25, ge=1)
    """Video frame rate."""
    width: int = bounded(320, ge=16)
    """Frame width per view in pixels."""
    height: int = bounded(240, ge=16)
    """Frame height per view in pixels."""

    def check(self) -> tuple[list[str], str] | None:
        """Enumerated options of the render."""
        if self.perception not in PERCEPTIONS:
            return ["perception"], f"'{self.perception}' is not one of {', '.join(PERCEPTIONS)}"
        return None


@dataclass
class PadTag:
    """One tag36h11 on the pad: a large one seen from high up, a small one at the centre for the last decimetres."""

    id: int = bounded(0, ge=0)
    """tag36h11 id (wavelander.deploy.tags holds ids 0-3)."""
    size_m: float = bounded(0.2, gt=0.0)
    """Edge of the tag's black square, in metres."""
    x_m: float = 0.0
    """Tag centre on the pad surface along the pad's x axis, from the pad reference point, in metres."""
    y_m: float = 0.0
    """Tag centre along the pad's y axis, in metres."""


def default_tags() -> list[PadTag]:
    """A 0.2 m tag 0.25 m off centre (in view from about 0.35 m up to 2.5 m at 320 x 240, 80 deg) and a 0.05 m
    tag at the centre (in view from about 0.6 m down to 0.05 m), so one is always seen while aligned."""
    return [PadTag(id=0, size_m=0.2, x_m=0.0, y_m=-0.25), PadTag(id=1, size_m=0.05, x_m=0.0, y_m=0.0)]


@dataclass
class DeployConfig:
    """`wavelander fly`: the offboard node that runs an exported policy above a MAVLink autopilot."""

    connect: str = "udpin:127.0.0.1:14540"
    """pymavlink connection string: udpin:HOST:PORT (SITL, companion), tcp:HOST:PORT, /dev/ttyACM0 (serial)."""
    baud: int = bounded(921600, gt=0)
    """Serial baud rate when connect names a serial device (ignored for UDP and TCP)."""
    policy: str | None = None
    """Exported TorchScript policy (policy.pt or its folder); None picks the newest exported policy under
    output_dir, else the shipped one."""
    backend: str = "torchscript"
    """How the policy runs: 'torchscript' (policy.pt) or 'onnx' (policy.onnx beside it, through onnxruntime)."""
    autopilot: str = "auto"
    """'auto' (from the HEARTBEAT), 'ardupilot' (GUIDED mode) or 'px4' (OFFBOARD mode)."""
    arm: bool = False
    """Arm the vehicle if it is disarmed; False refuses to fly a disarmed vehicle."""
    failsafe: str = "climb"
    """What to command when the estimate or the link goes stale: 'climb' (away from the deck) or 'hold'."""
    climb_speed_mps: float = bounded(0.3, gt=0.0)
    """Upward speed of the 'climb' failsafe."""
    failsafe_climb_s: float = bounded(3.0, ge=0.0)
    """The 'climb' failsafe climbs for at most this long per outage, then holds."""
    link_timeout_s: float = bounded(1.5, gt=0.0)
    """The link is lost when nothing at all arrived for this long (HEARTBEAT comes at 1 Hz)."""
    state_timeout_s: float = bounded(0.25, gt=0.0)
    """LOCAL_POSITION_NED or ATTITUDE older than this is stale."""
    tag_timeout_s: float = bounded(0.25, gt=0.0)
    """A tag estimate older than this is stale."""
    filter_alpha: float = bounded(0.6, gt=0.0, le=1.0)
    """Low-pass coefficient of the pad-state filter per tag measurement (1 = unfiltered)."""
    tag_period_s: float = bounded(1 / 30, gt=0.0)
    """Nominal tag measurement period, used to state the filter lag."""
    pad_velocity_feedforward: float = bounded(1.0, ge=0.0, le=1.0)
    """Fraction of the pad's velocity, estimated from the tag (the vehicle's velocity plus the filtered rate of the
    lateral error), added to the lateral setpoint, as the evaluation's cascade adds the true one
    (vehicle.lateral_feedforward): a deck that makes way is followed without lag; 0: the paper's pure SE(2) PID,
    which cannot keep up with a ship's deck."""
    warmup_measurements: int = bounded(3, ge=2)
    """Tag measurements needed after (re)acquisition before the policy may command descent."""
    gear_offset_m: list[float] | None = None
    """p_body->gear (FLU body frame, metres); None: the lowest landing-gear point of the composed vehicle model."""
    camera_position_m: list[float] = field(default_factory=lambda: [0.0, 0.0, -0.01])
    """P_body->cam: camera centre in the body frame (FLU), metres."""
    camera_rotation: list[float] = field(default_factory=lambda: [0.0, -1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -1.0])
    """R_body_cam row-major (camera x right, y down, z optical); default: looking down, image top to the nose."""
    camera: str | None = None
    """Onboard camera for `fly`: a V4L2 device (/dev/video0) or a video file, read in the node's process;
    None: the tag estimate arrives as LANDING_TARGET on the MAVLink link."""
    camera_size: list[int] = field(default_factory=lambda: [640, 480])
    """Width and height the camera frames are scaled to, in pixels (the intrinsics refer to this size)."""
    camera_intrinsics: list[float] | None = None
    """Calibrated pinhole intrinsics [fx, fy, cx, cy] in pixels at camera_size; needed with camera."""
    tags: list[PadTag] = field(default_factory=default_tags)
    """The tags on the pad; the estimate comes from the one seen largest in the image."""
    heartbeat_timeout_s: float = bounded(5.0, gt=0.0)
    """Wait this long for the autopilot's first HEARTBEAT."""
    command_timeout_s: float = bounded(3.0, gt=0.0)
    """Wait this long for a COMMAND_ACK (and the mode in HEARTBEAT) before sending the command again."""
    command_attempts: int = bounded(3, ge=1)
    """Send a command this many times at most while the autopilot stays silent (the MAVLink command protocol's
    retransmission, confirmation 0, 1, ...): one lost COMMAND_LONG or ACK must not end the flight. A denial is final."""
    max_duration_s: float = bounded(120.0, gt=0.0)
    """Stop (holding) after this long without touchdown."""
    sim: MavlinkSimConfig = field(default_factory=MavlinkSimConfig)
    """The MAVLink-in-the-loop endpoint."""
    render: RenderConfig = field(default_factory=RenderConfig)
    """The `render` stage's video."""
    perception_seeds: int = bounded(10, ge=1)
    """Paired seeds that `eval-perception` flies with each perception."""

    def check(self) -> tuple[list[str], str] | None:
        """Enumerated options and vector sizes."""
        if self.autopilot not in ("auto", "ardupilot", "px4"):
            return ["autopilot"], f"'{self.autopilot}' is not one of auto, ardupilot, px4"
        if self.backend not in ("torchscript", "onnx"):
            return ["backend"], f"'{self.backend}' is not one of torchscript, onnx"
        if self.failsafe not in ("climb", "hold"):
            return ["failsafe"], f"'{self.failsafe}' is not one of climb, hold"
        if len(self.camera_position_m) != 3 or len(self.camera_rotation) != 9:
            return ["camera_position_m", "camera_rotation"], "need 3 and 9 numbers"
        if self.gear_offset_m is not None and len(self.gear_offset_m) != 3:
            return ["gear_offset_m"], "need 3 numbers"
        if len(self.camera_size) != 2 or (self.camera_intrinsics is not None and len(self.camera_intrinsics) != 4):
            return ["camera_size", "camera_intrinsics"], "need [width, height] and [fx, fy, cx, cy]"
        if not self.tags or any(t.size_m <= 0 or not 0 <= t.id <= 3 for t in self.tags):
            return ["tags"], "need at least one tag, each with an id in 0-3 and a positive size_m"
        return None
