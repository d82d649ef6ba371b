"""Ablation sweeps: Hydra-syntax expansion into cells, per-cell train/export/evaluate, comparison report."""
