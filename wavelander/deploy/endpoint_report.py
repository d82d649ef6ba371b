"""What `wavelander sim-mavlink`'s endpoint saw of a flight: the record its caller and its tests read."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class EndpointReport:
    """What the endpoint saw: setpoints, commands, the vehicle's path and its touchdown."""

    setpoints_accepted: int = 0
    setpoints_rejected: int = 0
    """Setpoints the autopilot could not use (mask, frame) or the endpoint does not fly (see `problems`)."""
    setpoints_nonfinite: int = 0
    """NaN or infinite velocities, refused (and counted in setpoints_rejected) as an autopilot refuses them."""
    setpoints_ignored: int = 0
    """Usable setpoints outside GUIDED, which ArduCopter drops (PX4 counts them as its offboard stream)."""
    descent_setpoints: int = 0
    commands: list[tuple[int, int]] = field(default_factory=list)
    """(command, MAV_RESULT) of every COMMAND_LONG / COMMAND_INT answered."""
    commands_nonfinite: int = 0
    """Commands with an infinite parameter, refused with MAV_RESULT_DENIED (a NaN parameter means "unused")."""
    problems: list[str] = field(default_factory=list)
    """Every distinct STATUSTEXT sent (rejected setpoints, refused disarms, failsafes)."""
    holds: int = 0
    """Physics steps flown on the hold fallback (no valid setpoint, or not in the offboard mode)."""
    client_at: float | None = None
    """Seconds from the endpoint's start to the client's first message (the clock's zero)."""
    disarmed_by: str | None = None
    """'client' or 'autopilot' (its auto-disarm after touchdown), once disarmed after touchdown."""
    touchdown: dict | None = None
    track: list[tuple[float, float, float]] = field(default_factory=list)
    """(time, gear height above the pad, commanded vertical velocity ENU) at 10 Hz."""
