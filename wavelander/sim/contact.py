"""Touchdown geometry: first contact between a vehicle's contact spheres and its pad's box, batched.

A sphere touches the box when its centre lies within its radius of the box (the closest-point test MuJoCo's
sphere-box collision uses); tests/test_sim_contact.py checks the agreement with MuJoCo's own contacts.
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
    centres = position[:, None, :] + mat_vec(rotation[:, None], vehicle.sphere_pos[None])
    local = mat_t_vec(pad_rotation[:, None], centres - pad_position[:, None, :])
    lo = np.array([-half_size, -half_size, -thickness])
    hi = np.array([half_size, half_size, 0.0])
    gap = local - np.clip(local, lo, hi)
    return (gap * gap).sum(-1) <= vehicle.sphere_radius**2
