"""The batched scene: xfrc wrench equals the MJCF's site actuators (with their rotor lag where a vehicle has one);
the contact geometry equals MuJoCo's."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from wavelander.config import compose
from wavelander.landing.attitude import gear_clearance, quat_from_roll_pitch
from wavelander.sim.contact import sphere_contacts
from wavelander.sim.rotation import quat_to_mat
from wavelander.sim.scene import BatchScene, contact_scene
from wavelander.sim.vehicle import load_vehicle, vehicle_spec

DT = 0.002


@pytest.mark.parametrize("name", ["cf2", "x2", "cf2_realistic", "x2_realistic"])
def test_batched_wrench_reproduces_the_site_actuators(name: str) -> None:
    cfg = compose([f"vehicle={name}"])
    vehicle = load_vehicle(cfg.vehicle, DT)
    model = contact_scene(vehicle_spec(cfg.vehicle, DT), 0.5, 0.05)
    assert model.na == (4 if "realistic" in name else 0), "rotor lag is MuJoCo's own actuator dynamics"
    data = mujoco.MjData(model)
    data.qpos[:7] = [0.1, -0.2, 5.0, 1, 0, 0, 0]
    data.mocap_pos[0] = [0, 0, -10]
    scene = BatchScene(vehicle, 3, 0.5, 0.05, DT)
    hover = vehicle.mass * 9.81 / 4
    data.act[:] = hover
    scene.set_state(np.tile(data.qpos[:7], (3, 1)), np.zeros((3, 6)), np.full((3, 4), hover))
    rng = np.random.default_rng(0)
    for _ in range(400):
        ctrl = np.clip(hover + rng.normal(0, 0.05 * hover, 4), vehicle.ctrl_min, vehicle.ctrl_max)
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data)
        _, rotation, _, _ = scene.state()
        scene.apply(np.tile(ctrl, (3, 1)), rotation)
        scene.step()
    assert np.abs(data.qvel[:6]).max() > 0.01, "the random commands move the vehicle"
    np.testing.assert_allclose(scene.qpos[0], data.qpos[:7], atol=1e-9)
    np.testing.assert_allclose(scene.qvel[0], data.qvel[:6], atol=1e-8)
    np.testing.assert_array_equal(scene.qpos[0], scene.qpos[2])  # episodes in one batch are independent copies


@pytest.mark.parametrize("name", ["cf2", "x2"])
def test_contact_geometry_agrees_with_mujoco(name: str) -> None:
    cfg = compose([f"vehicle={name}"])
    vehicle = load_vehicle(cfg.vehicle, DT)
    model = contact_scene(vehicle_spec(cfg.vehicle, DT), 0.5, 0.05)
    data = mujoco.MjData(model)
    pad_geom = model.body("pad").geomadr[0]
    rng = np.random.default_rng(1)
    agree, touching = 0, 0
    for _ in range(400):
        roll, pitch = rng.uniform(-0.6, 0.6, 2)
        pad_quat = quat_from_roll_pitch(np.array(roll), np.array(pitch))
        body_quat = quat_from_roll_pitch(*rng.uniform(-0.3, 0.3, 2))
        position = np.array([*rng.uniform(-0.55, 0.55, 2), rng.uniform(-0.05, 0.35)])
        data.qpos[:7] = [*position, *body_quat]
        data.mocap_pos[0] = [0, 0, 0]
        data.mocap_quat[0] = pad_quat
        mujoco.mj_forward(model, data)
        theirs = set()
        for c in data.contact[: data.ncon]:
            other = c.geom2 if c.geom1 == pad_geom else c.geom1
            if pad_geom in (c.geom1, c.geom2):
                theirs.add(model.geom(other).name)
        mine = sphere_contacts(
            position[None],
            quat_to_mat(body_quat)[None],
            np.zeros((1, 3)),
            quat_to_mat(pad_quat)[None],
            vehicle,
            0.5,
            0.05,
        )[0]
        names = [model.geom(g).name for g in range(model.ngeom) if model.geom(g).name.startswith(("gear_", "hull_"))]
        order = sorted(names, key=lambda n: not n.startswith("gear_"))
        ours = {order[s] for s in np.flatnonzero(mine)}
        agree += ours == theirs
        touching += bool(theirs)
    assert touching > 40, "the sample must include many contacts"
    assert agree == 400


@pytest.mark.parametrize("name", ["cf2", "x2"])
def test_gear_clearance_is_where_the_simulated_gear_of_a_level_vehicle_meets_the_tilted_pad(name: str) -> None:
    """The 1-D env's contact height (env.gear_half_span = the vehicle's menagerie_gear half-span) is the simulator's:
    a level vehicle whose gear centre is 0.2 mm below gear_clearance touches the pad, 0.2 mm above it does not."""
    cfg = compose([f"vehicle={name}"])
    vehicle = load_vehicle(cfg.vehicle, DT)
    half_span = cfg.vehicle.menagerie_gear[0]
    rng = np.random.default_rng(1)
    roll, pitch = rng.uniform(-0.1, 0.1, 500), rng.uniform(-0.1, 0.1, 500)
    clearance = gear_clearance(half_span, roll, pitch)
    assert clearance.max() > 0.5 * half_span * 0.1, "the sample must include clearances well above the point gear's 0"
    pad_rotation = quat_to_mat(quat_from_roll_pitch(roll, pitch))
    for offset, touches in ((-2e-4, True), (2e-4, False)):
        position = np.zeros((500, 3))
        position[:, 2] = clearance + offset - vehicle.gear_point[2]
        touching = sphere_contacts(
            position, np.tile(np.eye(3), (500, 1, 1)), np.zeros((500, 3)), pad_rotation, vehicle, 0.5, 0.05
        )
        assert (touching[:, vehicle.is_gear].any(1) == touches).all()
