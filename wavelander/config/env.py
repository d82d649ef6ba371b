"""Schema of the batched 1-D training environment and its domain randomisation (paper, "Training Setup").

The vehicle is a prismatic joint whose closed vertical velocity loop is first order:
m_s dv/dt = c (v_ref - v), i.e. tau = m_s / c, with the mass scale m_s and the damping gain c drawn per episode.
c is the velocity loop's proportional gain at nominal mass (a cascaded controller that computes thrust for the
nominal mass gives exactly this tau when the true mass is m_s times the nominal one). Optionally the mixer clips
the thrust to [idle, max] from a thrust-to-weight ratio drawn per episode, and the rotors deliver it through a
first-order lag drawn per episode (wavelander/training/vertical.py has the equations); by default neither, as in
the paper.
"""

from __future__ import annotations

from dataclasses import dataclass

from wavelander.config.fields import bounded

OBSERVATION_KINDS = ("paper", "attitude")
"""The actor's observation kinds (landing/observation.py builds each)."""
CRITIC_FORESIGHT_STEP_S = 0.1
"""Spacing, in seconds, of the pad's future tilts in the critic's input (EnvConfig.critic_foresight_s)."""


@dataclass
class EnvConfig:
    """The vertical landing environment: a prismatic UAV above a wave-driven pad."""

    episode_length_s: float = bounded(20.0, gt=0.0)
    """Time limit of an episode, reported to PPO as a time-out (bootstrapped, not a terminal state)."""
    init_height_min: float = bounded(0.3, gt=0.0)
    """Lowest initial gear-to-pad height, in metres (evaluation hands over at about 1.0-1.5 m)."""
    init_height_max: float = bounded(2.0, gt=0.0)
    """Highest initial gear-to-pad height, in metres."""
    init_speed_max: float = bounded(0.1, ge=0.0)
    """Initial vertical speed of the UAV drawn uniformly in [-init_speed_max, init_speed_max] m/s."""
    action_clip: float = bounded(0.45, gt=0.0)
    """Vertical velocity command limit: v_ref = clip(a, -action_clip, action_clip) m/s (paper, Eq. action clip)."""
    command_rate_max: float | None = bounded(None, gt=0.0)
    """Slew-rate limit on v_ref, in m/s per control step: each command moves from the previous one (hover, 0 m/s, at
    an episode's start) by at most this much toward clip(a). The exported policy applies the same limit wherever it
    flies (policy.json), so that the command the controller receives is the one trained on. None: no limit (paper)."""
    delay_steps_max: int = bounded(3, ge=0)
    """Action delay drawn per episode in [0, delay_steps_max] control steps; the buffer starts at hover (0 m/s)."""
    mass_range: float = bounded(0.3, ge=0.0, lt=1.0)
    """Relative mass perturbation: mass scale m_s drawn in [1 - mass_range, 1 + mass_range]."""
    damping_min: float = bounded(3.0, gt=0.0)
    """Lowest velocity-loop gain c (1/s at nominal mass); the velocity time constant is tau = m_s / c."""
    damping_max: float = bounded(12.0, gt=0.0)
    """Highest velocity-loop gain c; with the default mass range tau spans 0.058 s to 0.43 s."""
    thrust_to_weight_min: float | None = bounded(None, gt=1.0)
    """Lowest thrust-to-weight ratio r = T_max / (m g) of the nominal vehicle, drawn per episode in
    [thrust_to_weight_min, thrust_to_weight_max]: the mixer clips the commanded thrust to at most T_max, so the
    vehicle of mass scale m_s accelerates upward by at most g (r / m_s - 1). None (with thrust_to_weight_max None):
    no thrust limit at all, up or down (paper). A Crazyflie 2 is about 1.5-2, an X2-class vehicle about 2-2.5."""
    thrust_to_weight_max: float | None = bounded(None, gt=1.0)
    """Highest thrust-to-weight ratio of the nominal vehicle; None together with thrust_to_weight_min."""
    idle_thrust_fraction: float = bounded(0.0, ge=0.0, lt=1.0)
    """Idle (lowest) thrust as a fraction of the maximum thrust T_max (as a mixer's idle or minimum throttle is
    given), when a thrust-to-weight range is set: the vehicle accelerates downward by at most
    g (1 - idle_thrust_fraction r / m_s); 0 lets it free-fall."""
    rotor_tau_min_s: float = bounded(0.0, ge=0.0, le=0.5)
    """Shortest rotor lag, in seconds: the delivered thrust follows the mixer's through a first-order stage of time
    constant drawn per episode in [rotor_tau_min_s, rotor_tau_max_s], after the velocity loop's tau. 0 with
    rotor_tau_max_s 0: no lag (paper). Small quadrotor motors lag about 15-80 ms."""
    rotor_tau_max_s: float = bounded(0.0, ge=0.0, le=0.5)
    """Longest rotor lag, in seconds."""
    substeps: int = bounded(10, ge=1)
    """Physics substeps per control step when a thrust limit or a rotor lag is set (10: 2 ms at 50 Hz, the MuJoCo
    evaluation's step); the controller holds its thrust command over each. Unused without either: the first-order
    loop is then integrated exactly over the control step."""
    gear_half_span_min: float = bounded(0.0, ge=0.0)
    """Smallest half-span of the landing gear's square of feet, in metres, drawn per episode: contact is when the
    gear's centre is within gear_clearance of the pad's centre, where a level vehicle's first foot meets
    the tilted pad (landing/attitude.py). The simulator's gear: CF2 0.028 m, X2 0.10 m (vehicle.menagerie_gear)."""
    gear_half_span_max: float = bounded(0.0, ge=0.0)
    """Largest half-span of the landing gear, in metres; 0 with gear_half_span_min 0 is the paper's point contact
    (h <= 0)."""
    reward_times_dt: bool = True
    """Hand PPO R_t * control_dt, as Isaac Lab's reward manager (where Table I was tuned) does; the terms' ratios,
    and so the optimal policy, are unchanged, but returns stay small enough for PPO's clipped value loss."""
    obs_noise_height: float = bounded(0.02, ge=0.0)
    """Std of the Gaussian noise on the actor's h and hdot (the critic sees them clean)."""
    obs_noise_attitude: float = bounded(0.01, ge=0.0)
    """Std of the Gaussian noise on the actor's tilt and tilt rate, and on roll, pitch and their rates where the
    observation has them (the critic sees them clean)."""
    observation: str = "paper"
    """The actor's observation: paper, [h, hdot, tilt, tilt_rate] (the paper's); attitude, the same four followed by
    the pad's roll, pitch, roll rate and pitch rate (the exported policy records which in policy.json, and every
    consumer builds that one)."""

    critic_foresight_s: float = bounded(0.0, ge=0.0, le=5.0)
    """Horizon, in seconds, of the pad's near future the critic sees (the actor never does): the resultant tilt of
    the deterministic multisine, sqrt(roll^2 + pitch^2), every CRITIC_FORESIGHT_STEP_S = 0.1 s up to this horizon,
    appended to the critic's privileged state. The value function is not deployed, and a critic that knows whether a
    calm window is coming scores the policy's timing with less noise. 0: none (the paper's critic). A start from a
    checkpoint with a narrower critic input gets the new inputs at zero weight (its values unchanged at first)."""

    def critic_foresight_steps(self) -> int:
        """How many future tilts the critic sees (every CRITIC_FORESIGHT_STEP_S up to critic_foresight_s)."""
        return round(self.critic_foresight_s / CRITIC_FORESIGHT_STEP_S)

    def check(self) -> tuple[list[str], str] | None:
        """Cross-field consistency: ranges must not be inverted; every drawn vehicle must be able to hover."""
        if self.observation not in OBSERVATION_KINDS:
            return ["observation"], f"'{self.observation}' is not one of {', '.join(OBSERVATION_KINDS)}"
        if self.init_height_min > self.init_height_max:
            return ["init_height_min", "init_height_max"], "init_height_min must not exceed init_height_max"
        if self.damping_min > self.damping_max:
            return ["damping_min", "damping_max"], "damping_min must not exceed damping_max"
        if self.gear_half_span_min > self.gear_half_span_max:
            return ["gear_half_span_min", "gear_half_span_max"], "gear_half_span_min must not exceed gear_half_span_max"
        if self.rotor_tau_min_s > self.rotor_tau_max_s:
            return ["rotor_tau_min_s", "rotor_tau_max_s"], "rotor_tau_min_s must not exceed rotor_tau_max_s"
        return self._check_thrust_to_weight()

    def _check_thrust_to_weight(self) -> tuple[list[str], str] | None:
        """Both ends of the thrust-to-weight range or neither; the heaviest, weakest drawn vehicle must still climb
        and the lightest, strongest still descend at idle thrust."""
        low, high = self.thrust_to_weight_min, self.thrust_to_weight_max
        keys = ["thrust_to_weight_min", "thrust_to_weight_max"]
        if low is None or high is None:
            if low is None and high is None:
                return None
            return keys, "set both thrust_to_weight_min and thrust_to_weight_max (a thrust limit), or neither (none)"
        if low > high:
            return keys, "thrust_to_weight_min must not exceed thrust_to_weight_max"
        if low <= 1.0 + self.mass_range:
            return (
                ["thrust_to_weight_min", "mass_range"],
                f"thrust_to_weight_min={low} cannot lift the heaviest drawn vehicle: it must exceed its mass scale "
                f"1 + mass_range = {1.0 + self.mass_range:g}",
            )
        if self.idle_thrust_fraction * high >= 1.0 - self.mass_range:
            return (
                ["idle_thrust_fraction", "thrust_to_weight_max"],
                "idle thrust lifts the lightest drawn vehicle: idle_thrust_fraction x thrust_to_weight_max must stay "
                f"below its mass scale 1 - mass_range = {1.0 - self.mass_range:g}",
            )
        return None
