"""Deployment path: frames, tag perception, the MAVLink offboard node and a MAVLink endpoint for our own model."""
