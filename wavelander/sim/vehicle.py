"""Vehicle models: load the project's MJCF or a Menagerie original, and extract what the controller and the
batched scene need (mass, inertia, actuator allocation, landing gear) from the compiled model.

Adaptations of a Menagerie model (vehicle.source=menagerie), all stated here because they change the original:
- both: four landing-gear spheres added (vehicle.menagerie_gear; Menagerie models have none), the evaluation's
  physics step and Euler integrator instead of Menagerie's (X2: 0.01 s; CF2: RK4), and no fluid drag (the
  batched scene applies only gravity and the rotor wrench, as for the builtin models);
- CF2: its three body-moment actuators (gear 1e-5 N m over ctrl [-1, 1]) get a control range worth
  vehicle.menagerie_moment_limit_nm, the builtin CF2's rotor capability; its single thrust actuator keeps 0.35 N;
- X2: if the allocation has rank 3 (upstream issue #219: rotors 1 and 4 share a yaw sign), the yaw signs are set
  so that diagonal rotors share one (as upstream PR #220 does).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from wavelander.config.vehicle import VehicleConfig
from wavelander.errors import ConfigError
from wavelander.sim.rotation import quat_to_mat

ASSETS = Path(__file__).parent / "assets"
"""The project's MJCF files, one per builtin vehicle."""
MENAGERIE_FILES = {"cf2": ("bitcraze_crazyflie_2", "cf2.xml"), "x2": ("skydio_x2", "x2.xml")}
"""Menagerie folder and file of each vehicle name."""


@dataclass(frozen=True)
class Vehicle:
    """A rigid quadrotor as the evaluation sees it; every array is in the body frame of the free joint."""

    name: str
    mass: float
    com: np.ndarray
    """[3] centre of mass relative to the body origin."""
    principal_inertia: np.ndarray
    """[3] principal moments, with iquat the orientation of the principal axes (as MuJoCo stores them)."""
    iquat: np.ndarray
    inertia: np.ndarray
    """[3, 3] inertia tensor about the centre of mass."""
    allocation: np.ndarray
    """[4, nu]: collective thrust along body z and torque about the centre of mass per unit actuator command."""
    allocation_inverse: np.ndarray
    """[nu, 4] inverse (or pseudo-inverse) of the allocation."""
    ctrl_min: np.ndarray
    ctrl_max: np.ndarray
    sphere_pos: np.ndarray
    """[S, 3] centres of the contact spheres (landing gear first, then hull points)."""
    sphere_radius: np.ndarray
    """[S] their radii."""
    is_gear: np.ndarray
    """[S] True for landing-gear spheres."""
    gear_point: np.ndarray
    """[3] the lowest landing-gear point (centre of the feet, at their lowest z): the origin of h."""
    rotor_tau: float = 0.0
    """First-order time constant (s) of every actuator's output behind its command (0: none), read from the
    actuators' filterexact dynamics."""


def menagerie_model(cfg: VehicleConfig) -> mujoco.MjSpec:
    """Menagerie's unmodified model: from vehicle.menagerie_path (the model folder or its parent), or through the
    mujoco-menagerie package (which downloads it on first use)."""
    if cfg.model_name not in MENAGERIE_FILES:
        raise ConfigError(f"no Menagerie model for vehicle '{cfg.model_name}'", fix="use vehicle=cf2 or vehicle=x2")
    folder, file = MENAGERIE_FILES[cfg.model_name]
    if cfg.menagerie_path is None:
        try:
            import mujoco_menagerie
        except ImportError:
            raise ConfigError(
                "vehicle.source=menagerie needs vehicle.menagerie_path or the mujoco-menagerie package",
                fix=f"pip install mujoco-menagerie, or set vehicle.menagerie_path to a folder holding {folder}/",
            ) from None
        return mujoco_menagerie.get(folder).spec(Path(file).stem)
    root = Path(cfg.menagerie_path)
    path = next((p for p in (root / file, root / folder / file) if p.is_file()), root / folder / file)
    if not path.is_file():
        raise ConfigError(f"Menagerie model not found at {path}", fix="point vehicle.menagerie_path at the folder")
    return mujoco.MjSpec.from_file(str(path))


def _menagerie_spec(cfg: VehicleConfig) -> mujoco.MjSpec:
    """Menagerie's model adapted to fly: gear feet added, body moments widened (CF2), yaw signs fixed (X2)."""
    spec = menagerie_model(cfg)
    body = spec.worldbody.first_body()
    half_x, half_y, depth, radius = cfg.menagerie_gear
    for k, (sx, sy) in enumerate([(1, -1), (-1, -1), (-1, 1), (1, 1)], start=1):
        body.add_geom(
            name=f"gear_{k}",
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[radius, 0, 0],
            pos=[sx * half_x, sy * half_y, -(depth - radius)],
            mass=0,
        )
    for actuator in spec.actuators:
        gear = np.array(actuator.gear, dtype=float)
        if not gear[:3].any():
            axis = int(np.argmax(np.abs(gear[3:])))
            limit = cfg.menagerie_moment_limit_nm[axis] / abs(gear[3 + axis])
            actuator.ctrlrange = [-limit, limit]
    model = spec.compile()
    allocation = _allocation(model, body_id=1, com=model.body_ipos[1])
    if np.linalg.matrix_rank(allocation) < 4 and model.nu == 4:
        # Menagerie X2 issue #219: rotors 1 and 4 share a yaw sign. Diagonal rotors must share one instead.
        for j, actuator in enumerate(spec.actuators):
            x, y = model.site_pos[model.actuator_trnid[j, 0], :2]
            flipped = list(actuator.gear)
            flipped[5] = -abs(flipped[5]) * np.sign(x * y)
            actuator.gear = flipped
    return spec


def vehicle_spec(cfg: VehicleConfig, physics_dt: float) -> mujoco.MjSpec:
    """The vehicle's MjSpec (one vehicle, with its actuators), at the evaluation's physics step and integrator."""
    if cfg.source == "builtin":
        path = ASSETS / f"{cfg.model_name}.xml"
        if not path.is_file():
            options = ", ".join(sorted(p.stem for p in ASSETS.glob("*.xml")))
            raise ConfigError(f"unknown vehicle '{cfg.model_name}'", fix=f"choose one of vehicle.model: {options}")
        spec = mujoco.MjSpec.from_file(str(path))
    elif cfg.source == "menagerie":
        spec = _menagerie_spec(cfg)
    else:
        raise ConfigError(f"unknown vehicle.source '{cfg.source}'", fix="use vehicle.source=builtin or menagerie")
    _set_rotors(spec, cfg)
    spec.option.timestep = physics_dt
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    return spec


def _set_rotors(spec: mujoco.MjSpec, cfg: VehicleConfig) -> None:
    """vehicle.rotor_thrust_max_n as the control range of every pure-thrust actuator (gear along z only) and
    vehicle.rotor_tau_s as first-order dynamics (filterexact) of every actuator."""
    if cfg.rotor_thrust_max_n is not None:
        rotors = [a for a in spec.actuators if np.asarray(a.gear)[2] > 0 and not np.asarray(a.gear)[3:5].any()]
        if cfg.source != "builtin" or not rotors:
            raise ConfigError(
                "vehicle.rotor_thrust_max_n applies to the builtin vehicles' rotor actuators only",
                fix="use vehicle.source=builtin, or leave vehicle.rotor_thrust_max_n=null",
            )
        for actuator in rotors:
            gear_z = float(np.asarray(actuator.gear)[2])
            actuator.ctrlrange = [0.0, cfg.rotor_thrust_max_n / gear_z]
    if cfg.rotor_tau_s > 0:
        for actuator in spec.actuators:
            actuator.dyntype = mujoco.mjtDyn.mjDYN_FILTEREXACT
            params = np.zeros(len(actuator.dynprm))
            params[0] = cfg.rotor_tau_s
            actuator.dynprm = params


def _allocation(model: mujoco.MjModel, body_id: int, com: np.ndarray) -> np.ndarray:
    """[4, nu] thrust along body z and torque about the centre of mass per unit command of each site actuator."""
    columns = []
    for j in range(model.nu):
        if model.actuator_trntype[j] != mujoco.mjtTrn.mjTRN_SITE:
            raise ConfigError("vehicle actuators must act on sites", fix="use <motor site=...> actuators")
        site = model.actuator_trnid[j, 0]
        if model.site_bodyid[site] != body_id:
            raise ConfigError("vehicle actuator sites must sit on the root body", fix="move the sites")
        rot = quat_to_mat(model.site_quat[site])
        gear = model.actuator_gear[j]
        force = rot @ gear[:3]
        torque = rot @ gear[3:] + np.cross(model.site_pos[site] - com, force)
        columns.append([force[2], *torque])
    return np.array(columns).T


def vehicle_from_model(model: mujoco.MjModel, name: str) -> Vehicle:
    """Extract the Vehicle of a compiled one-vehicle model (root body 1 with a free joint)."""
    body = 1
    com = model.body_ipos[body].copy()
    rot = quat_to_mat(model.body_iquat[body])
    inertia = rot @ np.diag(model.body_inertia[body]) @ rot.T
    allocation = _allocation(model, body, com)
    names = [model.geom(g).name for g in range(model.ngeom)]
    spheres = [
        g
        for g in range(model.ngeom)
        if model.geom_bodyid[g] == body
        and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE
        and names[g].startswith(("gear_", "hull_"))
    ]
    spheres.sort(key=lambda g: not names[g].startswith("gear_"))
    is_gear = np.array([names[g].startswith("gear_") for g in spheres])
    if not is_gear.any():
        raise ConfigError(f"vehicle '{name}' has no landing gear", fix="add sphere geoms named gear_*")
    pos = model.geom_pos[spheres].copy()
    radius = model.geom_size[spheres, 0].copy()
    lowest = (pos[is_gear, 2] - radius[is_gear]).min()
    gear_point = np.array([pos[is_gear, 0].mean(), pos[is_gear, 1].mean(), lowest])
    return Vehicle(
        rotor_tau=_rotor_tau(model),
        name=name,
        mass=float(model.body_mass[body]),
        com=com,
        principal_inertia=model.body_inertia[body].copy(),
        iquat=model.body_iquat[body].copy(),
        inertia=inertia,
        allocation=allocation,
        allocation_inverse=np.linalg.pinv(allocation),
        ctrl_min=model.actuator_ctrlrange[:, 0].copy(),
        ctrl_max=model.actuator_ctrlrange[:, 1].copy(),
        sphere_pos=pos,
        sphere_radius=radius,
        is_gear=is_gear,
        gear_point=gear_point,
    )


def _rotor_tau(model: mujoco.MjModel) -> float:
    """The actuators' common filterexact time constant, 0 for ideal ones; mixed dynamics are refused."""
    kinds = {int(k) for k in model.actuator_dyntype}
    if kinds == {int(mujoco.mjtDyn.mjDYN_NONE)}:
        return 0.0
    taus = set(model.actuator_dynprm[:, 0].tolist())
    if kinds != {int(mujoco.mjtDyn.mjDYN_FILTEREXACT)} or len(taus) != 1:
        raise ConfigError(
            "vehicle actuators must all be ideal or all share one filterexact time constant",
            fix="give every <general> rotor actuator the same dyntype and dynprm, or set vehicle.rotor_tau_s",
        )
    return float(taus.pop())


def load_vehicle(cfg: VehicleConfig, physics_dt: float) -> Vehicle:
    """The Vehicle for a config: compile its MJCF (builtin or Menagerie) and extract it."""
    return vehicle_from_model(vehicle_spec(cfg, physics_dt).compile(), cfg.name)


def max_collective_thrust(vehicle: Vehicle) -> float:
    """The largest collective thrust (N) the actuators give with no torque."""
    per_thrust = vehicle.allocation_inverse[:, 0]
    positive = per_thrust > 0
    return float(np.min(vehicle.ctrl_max[positive] / per_thrust[positive])) if positive.any() else float("inf")


def thrust_to_weight(vehicle: Vehicle, gravity: float = 9.81) -> float:
    """The largest collective thrust over the vehicle's weight."""
    return max_collective_thrust(vehicle) / (vehicle.mass * gravity)


def scaled_vehicle(vehicle: Vehicle, mass_scale: float) -> Vehicle:
    """The physical vehicle with mass and inertia x mass_scale (geometry, rotors and limits unchanged): what the
    physics simulates when the true mass is off the nominal one the controller starts from, as for a uniformly
    denser airframe or a payload at the centre of mass."""
    if mass_scale == 1.0:
        return vehicle
    return replace(
        vehicle,
        mass=vehicle.mass * mass_scale,
        principal_inertia=vehicle.principal_inertia * mass_scale,
        inertia=vehicle.inertia * mass_scale,
    )
