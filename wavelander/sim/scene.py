"""Scenes: the batched evaluation model (B vehicles, B mocap pads) and a one-vehicle scene with contacts.

The batched model holds one free body per episode with the vehicle's compiled inertia, and one mocap pad per
episode, with contacts and constraints disabled: the rotors act through xfrc_applied (the same wrench about the
centre of mass as the MJCF's site actuators; tests/sim/test_sim_scene.py checks the equivalence), and touchdown is
detected by wavelander.sim.contact. Rotor lag (vehicle.rotor_tau_s) is the MJCF actuators' filterexact dynamics
done here per row, in MuJoCo's order: the wrench of a step comes from the thrust state at its start, which then
moves towards the command exactly. This keeps the episodes exactly independent of each other, so results do not
depend on how they are batched, and one mj_step advances all of them (site actuators would cost O(B^2)).
"""

from __future__ import annotations

import mujoco
import numpy as np

from wavelander.sim.kernels import floats, free_body_state, rotor_wrench
from wavelander.sim.vehicle import Vehicle


def _add_pad(spec: mujoco.MjSpec, name: str, half_size: float, thickness: float, collide: bool) -> None:
    """A mocap pad whose body origin is the centre of its top surface (the pad reference point)."""
    pad = spec.worldbody.add_body(name=name, mocap=True)
    pad.add_geom(
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[half_size, half_size, thickness / 2],
        pos=[0, 0, -thickness / 2],
        contype=int(collide),
        conaffinity=int(collide),
        rgba=[0.3, 0.5, 0.8, 1],
    )


def batch_model(vehicle: Vehicle, n: int, half_size: float, thickness: float, dt: float) -> mujoco.MjModel:
    """B = n independent vehicles (bodies 1..n) and n mocap pads, contacts and constraints off."""
    spec = mujoco.MjSpec()
    spec.option.timestep = dt
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    for i in range(n):
        body = spec.worldbody.add_body(name=f"vehicle{i}")
        body.add_freejoint()
        body.explicitinertial = True
        body.mass = vehicle.mass
        body.ipos = vehicle.com
        body.iquat = vehicle.iquat
        body.inertia = vehicle.principal_inertia
    for i in range(n):
        _add_pad(spec, f"pad{i}", half_size, thickness, collide=False)
    return spec.compile()


def contact_scene(vehicle_spec: mujoco.MjSpec, half_size: float, thickness: float) -> mujoco.MjModel:
    """One vehicle with its own actuators above one colliding mocap pad (for checks against MuJoCo's physics)."""
    _add_pad(vehicle_spec, "pad", half_size, thickness, collide=True)
    return vehicle_spec.compile()


class BatchScene:
    """Views on the batched model's state: positions, orientations and velocities of all B vehicles at once."""

    def __init__(self, vehicle: Vehicle, n: int, half_size: float, thickness: float, dt: float) -> None:
        self.vehicle = vehicle
        self.n = n
        self.model = batch_model(vehicle, n, half_size, thickness, dt)
        self.data = mujoco.MjData(self.model)
        self.qpos = self.data.qpos.reshape(n, 7)
        self.qvel = self.data.qvel.reshape(n, 6)
        self.xfrc = self.data.xfrc_applied[1 : n + 1]
        self.gravity = float(-self.model.opt.gravity[2])
        self.allocation = floats(vehicle.allocation)
        self.rotor_gain = 1.0 - np.exp(-dt / vehicle.rotor_tau) if vehicle.rotor_tau > 0 else 1.0
        """Fraction of the command-minus-state gap the rotor state closes per step (1: ideal motors)."""
        self.rotor = np.full((n, vehicle.ctrl_min.shape[0]), np.nan)
        """[B, nu] each actuator's delivered output (NaN until the first command, which it then starts at: the
        vehicle was flying before the episode)."""

    def set_state(self, qpos: np.ndarray, qvel: np.ndarray, rotor: np.ndarray | None = None) -> None:
        """Set free-joint positions [B, 7] (x, y, z, quaternion) and velocities [B, 6] (world linear, body angular),
        and the rotors' delivered outputs [B, nu] where given."""
        self.qpos[:] = qpos
        self.qvel[:] = qvel
        if rotor is not None:
            self.rotor[:] = rotor

    def set_pads(self, position: np.ndarray, quat: np.ndarray) -> None:
        """Teleport the mocap pads (position [B, 3], quaternion [B, 4])."""
        self.data.mocap_pos[:] = position
        self.data.mocap_quat[:] = quat

    def state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Body-origin position [B, 3], rotation [B, 3, 3], world velocity [B, 3], body angular velocity [B, 3]."""
        position, velocity, omega = np.empty((self.n, 3)), np.empty((self.n, 3)), np.empty((self.n, 3))
        rotation = np.empty((self.n, 3, 3))
        free_body_state(self.qpos, self.qvel, position, rotation, velocity, omega)
        return position, rotation, velocity, omega

    def apply(self, ctrl: np.ndarray, rotation: np.ndarray) -> None:
        """Rotor commands [B, nu] as the equivalent world wrench about each centre of mass: of the commands
        themselves for ideal motors, else of the delivered outputs, which then lag towards the commands."""
        if self.rotor_gain == 1.0:
            rotor_wrench(floats(ctrl), floats(rotation), self.allocation, self.xfrc)
            return
        fresh = np.isnan(self.rotor[:, 0])
        self.rotor[fresh] = ctrl[fresh]
        rotor_wrench(floats(self.rotor), floats(rotation), self.allocation, self.xfrc)
        self.rotor += (ctrl - self.rotor) * self.rotor_gain

    def step(self) -> None:
        """One mj_step of every model in the batch."""
        mujoco.mj_step(self.model, self.data)
