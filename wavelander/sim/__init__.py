"""MuJoCo side of the evaluation: vehicle models, the batched scene with its mocap pads, and contact geometry."""
