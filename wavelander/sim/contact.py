"""Touchdown geometry: first contact between a vehicle's contact spheres and its pad's box, batched.

A sphere touches the box when its centre lies within its radius of the box (the closest-point test MuJoCo's
sphere-box collision uses); tests/test_sim_contact.py checks the agreement with MuJoCo's own contacts. Only
vehicles whose body origin is within reach of the pad's plane are tested sphere by sphere.
"""

from __future__ import annotations

import numpy as np

from wavelander.sim.rotation import mat_t_vec, mat_vec
from wavelander.sim.vehicle import Vehicle


def sphere_contacts(
    position: np.ndarray,
    rotation: np.ndarray,
    pad_position: np.ndarray,
    pad_rotation: np.ndarray,
    vehicle: Vehicle,
    half_size: float,
    thickness: float,
) -> np.ndarray:
    """[B, S] True where a contact sphere touches the pad box (top face at the pad origin, depth thickness)."""
    touching = np.zeros((position.shape[0], vehicle.sphere_pos.shape[0]), dtype=bool)
    reach = (np.sqrt((vehicle.sphere_pos**2).sum(-1)) + vehicle.sphere_radius).max()
    above = ((position - pad_position) * pad_rotation[:, :, 2]).sum(-1)
    near = np.flatnonzero(above <= reach)
    if near.size == 0:
        return touching
    centres = position[near, None, :] + mat_vec(rotation[near, None], vehicle.sphere_pos[None])
    local = mat_t_vec(pad_rotation[near, None], centres - pad_position[near, None, :])
    lo = np.array([-half_size, -half_size, -thickness])
    hi = np.array([half_size, half_size, 0.0])
    gap = local - np.clip(local, lo, hi)
    touching[near] = (gap * gap).sum(-1) <= vehicle.sphere_radius**2
    return touching
