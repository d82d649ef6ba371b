"""Batched torch vertical-landing environment implementing rsl-rl's VecEnv (paper, "Training Setup").

Model, per environment:
- The pad follows the shared wave model (heave, roll, pitch), parameters resampled every episode; one control
  step of config.control_dt advances it by control_dt / wave.dt wave steps.
- The UAV is a prismatic joint in vertical translation with gear altitude z and speed v. Its low-level velocity
  loop is first order, m_s dv/dt = c (v_ref - v), so tau = m_s / c with the mass scale m_s in
  [1 - env.mass_range, 1 + env.mass_range] and the damping gain c in [env.damping_min, env.damping_max]. Over a
  control step v_ref is constant and the loop is integrated exactly (no substeps, no step-size error).
- Optionally (training/vertical.py has the equations) the mixer clips the thrust to [idle, max] for a
  thrust-to-weight ratio r drawn per episode in [env.thrust_to_weight_min, env.thrust_to_weight_max] of the nominal
  vehicle, the idle thrust env.idle_thrust_fraction of the maximum: the acceleration stays in
  [g (idle r / m_s - 1), g (r / m_s - 1)]; and the rotors deliver the thrust through a first-order lag drawn per
  episode in [env.rotor_tau_min_s, env.rotor_tau_max_s], starting at hover thrust. With either, the control step
  is integrated in env.substeps substeps (vertical_step); with neither (the default, the paper's) exactly as
  above.
- v_ref = clip(a, -action_clip, action_clip) of the policy's raw action a, moved from the previous command by at
  most env.command_rate_max when that is set (limit_command, shared with the exported policy), applied after a
  delay of 0 to env.delay_steps_max control steps drawn per episode; the delay buffer starts at hover (0 m/s).
- h = z - heave is the gear-to-pad vertical distance (the pad reference is its centre, which the 1-D model sits
  above), hdot = v - heave rate (the rate over the last wave step, the slope of the piecewise-linear pad motion).
- Reward: the paper's four terms (training/reward.py), times control_dt when env.reward_times_dt (Isaac Lab's
  convention); extras["log"] carries each term's episode sum in the paper's units. The action-rate term uses
  the clipped command (what the vehicle receives), so differences of the raw action beyond the clip cost nothing.
- Contact when h <= gear_clearance(g, roll, pitch) at the end of a control step, the height at which a level
  vehicle's first foot, on a square gear of half-span g drawn per episode in [env.gear_half_span_min,
  env.gear_half_span_max], meets the tilted pad (g = 0, the default, is the paper's h <= 0). The episode terminates
  there and the touchdown is scored with the tilt and hdot of that step. The time limit env.episode_length_s is
  reported as a time-out.

Observations: "policy" is the env.observation kind of the shared build_observation ([h, hdot, tilt, tilt_rate], the
paper's, or with the pad's roll, pitch and their rates after them) plus Gaussian noise (the actor's input); "critic"
is the same observation without noise plus privileged state (pad roll, pitch, heave and heave rate, UAV speed, tau,
delay, the commands still in the delay buffer and, with env.critic_foresight_s, the pad's multisine tilt over the
next seconds), because the value function is not deployed and estimates better from the true state. Envs reset
inside the step that ends their episode, so the returned observation is the next episode's first; extras["final_obs"]
holds the ended rows' last observations (policy and critic, in done.nonzero() order, with the same noise draw as
their next first one) for consumers that bootstrap or report them (wavelander.gym).

Randomness: per-episode draws (wave parameters, initial state, delay, mass, damping) come from a NumPy generator,
per-step draws (OU noise, observation noise) from a torch generator, both seeded from the env's seed, so a seeded
env replays exactly. The gear half-span, and the thrust-to-weight ratio and rotor lag, have generators of their
own, so that a gear range or a thrust limit leaves every other draw as it was. state_dict() holds all four
generators with the rest of the env's state, so that a resumed training run steps on as the uninterrupted one
would. On a CUDA device the state, the noise and the rewards stay on the device; the per-episode draws cross from
the host once per step that resets envs, packed into one copy.
"""

from __future__ import annotations

from dataclasses import asdict, replace
from typing import Any, cast

import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from wavelander.config.env import CRITIC_FORESIGHT_STEP_S
from wavelander.config.root import RootConfig
from wavelander.landing.attitude import gear_clearance, quat_from_roll_pitch
from wavelander.landing.command import limit_command
from wavelander.landing.observation import build_observation, observation_size, pad_angles
from wavelander.motion import multisine
from wavelander.training.reward import TERMS, reward_terms
from wavelander.training.vertical import accel_bounds, vertical_step

_STATE = (
    "episode_length_buf",
    "z",
    "v",
    "tau",
    "mass_scale",
    "damping",
    "gear_half_span",
    "accel",
    "thrust_to_weight",
    "accel_min",
    "accel_max",
    "rotor_tau",
    "delay",
    "commands",
    "previous_command",
    "heave_rate",
    "previous_angles",
)
"""Per-env state tensors (state_dict); the pads' parameters and state, the episode sums and the observations are
stored beside them."""
_WAVE_PARAMS = ("amplitude", "omega", "phase", "bound", "ou_sigma")
"""Per-episode tensors of multisine.WaveParams (its scalars come from the config)."""
_WAVE_STATE = ("t", "noise", "pose")
"""The tensors of multisine.WaveState."""


class LandingEnv(VecEnv):
    """num_envs vertical landings above wave-driven pads, stepped together on one torch device."""

    num_actions = 1

    def __init__(
        self, config: RootConfig, num_envs: int, device: str = "cpu", seed: int = 0, tilt_scale: float = 1.0
    ) -> None:
        self.config = config
        self.env_cfg = config.env
        self.cfg = {"env": asdict(config.env), "reward": asdict(config.reward), "wave": asdict(config.wave)}
        self.num_envs = num_envs
        self.device = device
        self.dt = config.control_dt
        self.wave_steps = max(1, round(config.control_dt / config.wave.dt))
        self.max_episode_length = max(1, round(config.env.episode_length_s / config.control_dt))
        self.tilt_scale = tilt_scale
        self.rng = np.random.default_rng(np.random.SeedSequence([seed, 0]))
        self.gear_rng = np.random.default_rng(np.random.SeedSequence([seed, 2]))
        self.thrust_rng = np.random.default_rng(np.random.SeedSequence([seed, 3]))
        self.thrust_limited = config.env.thrust_to_weight_min is not None
        self.rotor_lagged = config.env.rotor_tau_max_s > 0.0
        self.generator = torch.Generator(device=device)
        self.generator.manual_seed(int(np.random.SeedSequence([seed, 1]).generate_state(1)[0]))

        n = num_envs
        self.episode_length_buf = torch.zeros(n, dtype=torch.long, device=device)
        self.z = torch.zeros(n, device=device)
        self.v = torch.zeros(n, device=device)
        self.tau = torch.ones(n, device=device)
        self.mass_scale = torch.ones(n, device=device)
        self.damping = torch.ones(n, device=device)
        self.gear_half_span = torch.zeros(n, device=device)
        self.accel = torch.zeros(n, device=device)
        self.thrust_to_weight = torch.full((n,), torch.inf, device=device)
        self.accel_min = torch.full((n,), -torch.inf, device=device)
        self.accel_max = torch.full((n,), torch.inf, device=device)
        self.rotor_tau = torch.zeros(n, device=device)
        self.delay = torch.zeros(n, dtype=torch.long, device=device)
        self.commands = torch.zeros(n, config.env.delay_steps_max + 1, device=device)
        self.previous_command = torch.zeros(n, device=device)
        self.heave_rate = torch.zeros(n, device=device)
        self.previous_angles = torch.zeros(n, 3, device=device)
        self.episode_sums = {term: torch.zeros(n, device=device) for term in TERMS}
        self.obs_size = observation_size(config.env.observation)
        noise_std = [config.env.obs_noise_height] * 2 + [config.env.obs_noise_attitude] * (self.obs_size - 2)
        self.noise_scale = torch.tensor(noise_std, device=device)
        horizons = config.env.critic_foresight_steps()
        self.foresight = torch.arange(1, horizons + 1, device=device) * CRITIC_FORESIGHT_STEP_S
        params = multisine.sample_params(config.wave, self.rng, n, tilt_scale).to_torch(device)
        self.wave_params = params
        self.wave_state = multisine.initial_state(params)
        self._reset(torch.arange(n, device=device))
        self._obs = self._observe(self._clean_observation()[3], self._noise())

    # --- VecEnv --------------------------------------------------------------------------------------------------

    def get_observations(self) -> TensorDict:
        """Observations of the current step: "policy" (noisy actor input) and "critic" (clean + privileged)."""
        return self._obs

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        """Advance every env one control step; finished envs are reset and return their first observation."""
        cfg = self.env_cfg
        command = limit_command(
            actions.reshape(self.num_envs).clamp(-cfg.action_clip, cfg.action_clip),
            self.previous_command,
            cfg.command_rate_max,
        )
        self.commands = torch.cat([command[:, None], self.commands[:, :-1]], dim=1)
        v_ref = self.commands.gather(1, self.delay[:, None]).squeeze(1)

        self._advance_wave()
        self.z, self.v, self.accel = vertical_step(
            self.z,
            self.v,
            self.accel,
            v_ref,
            self.tau,
            self.dt,
            self.accel_min if self.thrust_limited else None,
            self.accel_max if self.thrust_limited else None,
            self.rotor_tau if self.rotor_lagged else None,
            cfg.substeps,
        )
        self.episode_length_buf += 1

        h, hdot, angles, clean = self._clean_observation()
        tilt = angles[:, 0]
        pose = self.wave_state.pose
        contact = h <= gear_clearance(self.gear_half_span, pose[:, 1], pose[:, 2])
        time_out = (self.episode_length_buf >= self.max_episode_length) & ~contact
        command_change = (command - self.previous_command).abs()
        terms = reward_terms(self.config.reward, h, hdot, tilt, contact, command, self.previous_command)
        reward = cast(torch.Tensor, sum(terms.values())) * (self.dt if cfg.reward_times_dt else 1.0)
        for term, value in terms.items():
            self.episode_sums[term] += value
        self.previous_command = command
        self.previous_angles = angles.clone()

        done = contact | time_out
        extras = {
            "time_outs": time_out,
            "log": self._episode_log(done, contact, tilt, hdot),
            "outcome": {"contact": contact, "tilt": tilt, "hdot": hdot, "command_change": command_change},
        }
        ids = done.nonzero().squeeze(-1)
        noise = self._noise()
        if len(ids) > 0:
            extras["final_obs"] = self._observe(clean, noise)[ids]
            self._reset(ids)
            clean[ids] = self._clean_observation()[3][ids]
        self._obs = self._observe(clean, noise)
        return self._obs, reward, done.long(), extras

    # --- internals -----------------------------------------------------------------------------------------------

    def _advance_wave(self) -> None:
        """Step the pads by one control period; keep the heave rate of the last wave step."""
        for _ in range(self.wave_steps):
            before = self.wave_state.pose[:, 0]
            eps = torch.randn(self.num_envs, 3, device=self.device, generator=self.generator)
            self.wave_state = multisine.step(self.wave_params, self.wave_state, eps)
        self.heave_rate = (self.wave_state.pose[:, 0] - before) / self.wave_params.dt

    def _clean_observation(self) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """h, hdot, the pad's angles (tilt, roll, pitch) and the noise-free observation of the current state."""
        pose = self.wave_state.pose
        h = self.z - pose[:, 0]
        hdot = self.v - self.heave_rate
        quat = quat_from_roll_pitch(pose[:, 1], pose[:, 2])
        obs, angles = build_observation(h, hdot, quat, self.previous_angles, self.dt, self.env_cfg.observation)
        return h, hdot, angles, obs

    def _noise(self) -> torch.Tensor:
        """One draw of the actor's observation noise for every env."""
        return torch.randn(self.num_envs, self.obs_size, device=self.device, generator=self.generator)

    def _observe(self, clean: torch.Tensor, noise: torch.Tensor) -> TensorDict:
        """Actor and critic observations from the noise-free observation of the current state."""
        pose = self.wave_state.pose
        privileged = torch.cat(
            [
                pose,
                self.heave_rate[:, None],
                self.v[:, None],
                self.tau[:, None],
                self.delay[:, None].float(),
                self.commands,
                self._future_tilt(),
            ],
            dim=1,
        )
        return TensorDict(
            {"policy": clean + noise * self.noise_scale, "critic": torch.cat([clean, privileged], dim=1)},
            batch_size=[self.num_envs],
            device=self.device,
        )

    def _future_tilt(self) -> torch.Tensor:
        """[B, F] resultant tilt of the pads' deterministic multisine at the critic's foresight horizons (F may be 0):
        the part of the motion a wave model knows ahead; the OU noise and the smoothing are left out."""
        t = self.wave_state.t
        ahead = [multisine.multisine(self.wave_params, t + h)[:, 1:].norm(dim=-1) for h in self.foresight]
        return torch.stack(ahead, dim=1) if ahead else t.new_zeros(self.num_envs, 0)

    def _episode_log(
        self, done: torch.Tensor, contact: torch.Tensor, tilt: torch.Tensor, hdot: torch.Tensor
    ) -> dict[str, torch.Tensor | float]:
        """Per-term reward sums and outcomes of the episodes that ended this step (for rsl-rl's logger)."""
        log: dict[str, torch.Tensor | float] = {"Curriculum/tilt_scale": self.tilt_scale}
        if not bool(done.any()):
            return log
        for term in TERMS:
            log[f"Episode_Reward/{term}"] = self.episode_sums[term][done]
        log["Episode/touchdown"] = contact[done].float()
        log["Episode/success"] = (contact & (tilt <= self.config.eval.success_threshold))[done].float()
        if bool(contact.any()):
            log["Episode/touchdown_tilt"] = tilt[contact]
            log["Episode/touchdown_speed"] = hdot[contact].abs()
        return log

    def _reset(self, ids: torch.Tensor) -> None:
        """Start new episodes in envs ids: new pad motion, vehicle parameters, delay and initial state."""
        cfg = self.env_cfg
        n = len(ids)
        rng = self.rng
        fresh = multisine.sample_params(self.config.wave, rng, n, self.tilt_scale)
        start = multisine.initial_state(fresh)
        heave_rate = (fresh.amplitude[:, 0] * fresh.omega * np.cos(fresh.phase[:, 0])).sum(-1)
        height = rng.uniform(cfg.init_height_min, cfg.init_height_max, n)
        speed = rng.uniform(-cfg.init_speed_max, cfg.init_speed_max, n)
        mass = rng.uniform(1.0 - cfg.mass_range, 1.0 + cfg.mass_range, n)
        damping = rng.uniform(cfg.damping_min, cfg.damping_max, n)
        delay = rng.integers(0, cfg.delay_steps_max + 1, n)
        gear = self.gear_rng.uniform(cfg.gear_half_span_min, cfg.gear_half_span_max, n)
        thrust_to_weight = np.full(n, np.inf)
        low, high = np.full(n, -np.inf), np.full(n, np.inf)
        if cfg.thrust_to_weight_min is not None and cfg.thrust_to_weight_max is not None:
            thrust_to_weight = self.thrust_rng.uniform(cfg.thrust_to_weight_min, cfg.thrust_to_weight_max, n)
            low, high = accel_bounds(thrust_to_weight, cfg.idle_thrust_fraction, mass)
        rotor_tau = self.thrust_rng.uniform(cfg.rotor_tau_min_s, cfg.rotor_tau_max_s, n)

        p, s = self.wave_params, self.wave_state
        fresh_values = [
            (p.amplitude, fresh.amplitude),
            (p.omega, fresh.omega),
            (p.phase, fresh.phase),
            (p.bound, fresh.bound),
            (p.ou_sigma, fresh.ou_sigma),
            (s.t, start.t),
            (s.noise, start.noise),
            (s.pose, start.pose),
            (self.heave_rate, heave_rate),
            (self.z, start.pose[:, 0] + height),
            (self.v, speed),
            (self.mass_scale, mass),
            (self.damping, damping),
            (self.tau, mass / damping),
            (self.delay, delay),
            (self.gear_half_span, gear),
            (self.thrust_to_weight, thrust_to_weight),
            (self.accel_min, low),
            (self.accel_max, high),
            (self.rotor_tau, rotor_tau),
            (self.previous_angles, pad_angles(quat_from_roll_pitch(start.pose[:, 1], start.pose[:, 2]))),
        ]
        self._put_rows(ids, fresh_values)
        self.commands[ids] = 0.0
        self.accel[ids] = 0.0
        self.previous_command[ids] = 0.0
        self.episode_length_buf[ids] = 0
        for term in TERMS:
            self.episode_sums[term][ids] = 0.0

    def _put_rows(self, ids: torch.Tensor, pairs: list[tuple[torch.Tensor, np.ndarray]]) -> None:
        """Write host-drawn values into rows ids of device tensors with one host-to-device copy.

        Every value goes through float32 (exact for the delay's small integers), as each tensor would hold it.
        """
        n = len(ids)
        packed = np.concatenate([np.asarray(value, dtype=np.float32).reshape(n, -1) for _, value in pairs], axis=1)
        rows = torch.as_tensor(packed, device=self.device)
        offset = 0
        for target, _ in pairs:
            width = target[0].numel()
            block = rows[:, offset : offset + width].reshape(n, *target.shape[1:])
            target[ids] = block.to(target.dtype)
            offset += width

    def state_dict(self) -> dict[str, Any]:
        """Everything a resumed run needs to step on exactly as this env would: the per-env state, the pads, the
        current observations and all four generators (plain values and tensors: weights_only loading)."""
        return {
            "tensors": {name: getattr(self, name) for name in _STATE},
            "episode_sums": dict(self.episode_sums),
            "wave_params": {name: getattr(self.wave_params, name) for name in _WAVE_PARAMS},
            "wave_state": {name: getattr(self.wave_state, name) for name in _WAVE_STATE},
            "observations": {group: self._obs[group] for group in ("policy", "critic")},
            "tilt_scale": self.tilt_scale,
            "rng": self.rng.bit_generator.state,
            "gear_rng": self.gear_rng.bit_generator.state,
            "thrust_rng": self.thrust_rng.bit_generator.state,
            "generator": self.generator.get_state(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a state_dict() of an env built with the same config and number of envs."""

        def on_device(tensors: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
            return {name: value.to(self.device) for name, value in tensors.items()}

        for name, value in on_device(state["tensors"]).items():
            setattr(self, name, value)
        self.episode_sums = on_device(state["episode_sums"])
        params: dict[str, Any] = on_device(state["wave_params"])
        self.wave_params = replace(self.wave_params, **params)
        self.wave_state = multisine.WaveState(**on_device(state["wave_state"]))
        self._obs = TensorDict(on_device(state["observations"]), batch_size=[self.num_envs], device=self.device)
        self.tilt_scale = float(state["tilt_scale"])
        self.rng.bit_generator.state = state["rng"]
        self.gear_rng.bit_generator.state = state["gear_rng"]
        self.thrust_rng.bit_generator.state = state["thrust_rng"]
        self.generator.set_state(state["generator"].cpu())

    def set_tilt_scale(self, tilt_scale: float) -> None:
        """Curriculum hook: episodes that start from now on draw pad tilt bounds scaled by tilt_scale."""
        self.tilt_scale = float(tilt_scale)
