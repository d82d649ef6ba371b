"""MuJoCo evaluation: vertical strategies, the paired-seed protocol, metrics, figures and the `evaluate` stage."""
