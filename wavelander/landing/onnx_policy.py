"""An ONNX policy run through onnxruntime behind the TorchScript policy's call, so that `--policy x.onnx` flies any
graph on wavelander's ONNX contract (input `obs` [B, 4], output `actions` [B, 1], optional recurrent pairs)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from wavelander.errors import CheckpointError

OBS_INPUT, ACTION_OUTPUT, STATE_INPUT, STATE_OUTPUT = "obs", "actions", "h_in", "h_out"
"""The ONNX contract's names (training/export.py writes them; any other exporter can)."""


class OnnxModule:
    """An ONNX policy through onnxruntime, called like the TorchScript module: (obs [B, 4], hidden [1, B, S]) ->
    (action [B, 1], hidden), its recurrent states (any shape with one batch axis) packed side by side in hidden."""

    def __init__(self, path: Path) -> None:
        try:
            import onnxruntime
        except ImportError:
            raise CheckpointError(
                "onnxruntime is not installed", fix="pip install 'wavelander[deploy]' (or pip install onnxruntime)"
            ) from None
        options = onnxruntime.SessionOptions()
        options.intra_op_num_threads = 1  # no thread pool: evaluation forks its workers after loading the policy
        options.inter_op_num_threads = 1
        self.session = onnxruntime.InferenceSession(str(path), options, providers=["CPUExecutionProvider"])
        inputs = {i.name: i for i in self.session.get_inputs()}
        outputs = [o.name for o in self.session.get_outputs()]
        if OBS_INPUT not in inputs or ACTION_OUTPUT not in outputs:
            raise CheckpointError(
                f"{path} has inputs {list(inputs)} and outputs {outputs}",
                fix=f"export an input '{OBS_INPUT}' [B, 4] and an output '{ACTION_OUTPUT}' [B, 1]",
            )
        batch = inputs[OBS_INPUT].shape[0] if inputs[OBS_INPUT].shape else None
        self.fixed_batch = batch if isinstance(batch, int) else None
        """obs' batch size when the graph fixes it (rows then go through in blocks of it), else None."""
        self.float_type = np.float64 if inputs[OBS_INPUT].type == "tensor(double)" else np.float32
        self.states: list[tuple[str, str, int, tuple[int, ...]]] = []
        """Recurrent pairs: input name, output name, batch axis, shape without the batch axis."""
        for name, node in inputs.items():
            if name == OBS_INPUT:
                continue
            partner = STATE_OUTPUT + name[len(STATE_INPUT) :]
            if not name.startswith(STATE_INPUT) or partner not in outputs:
                raise CheckpointError(
                    f"{path}: input '{name}' is neither '{OBS_INPUT}' nor a recurrent state with output '{partner}'",
                    fix=f"name recurrent states {STATE_INPUT}<suffix> -> {STATE_OUTPUT}<suffix>, or drop the input",
                )
            self.states.append((name, partner, *self._batch_axis(path, name, list(node.shape))))
        self.state_size = sum(int(np.prod(rest)) for *_, rest in self.states)
        """Per-row width of the packed hidden state (0 for a feed-forward policy)."""

    def _batch_axis(self, path: Path, name: str, shape: list) -> tuple[int, tuple[int, ...]]:
        """The state's batch axis (its symbolic dimension, or one of obs' fixed batch size) and its other dims."""
        symbolic = [axis for axis, dim in enumerate(shape) if not isinstance(dim, int)]
        sized = [axis for axis, dim in enumerate(shape) if dim == self.fixed_batch]
        axes = symbolic if self.fixed_batch is None else sized
        rest = [dim for axis, dim in enumerate(shape) if axes and axis != axes[0]]
        if len(axes) < 1 or (self.fixed_batch is None and len(axes) > 1) or not all(isinstance(d, int) for d in rest):
            raise CheckpointError(
                f"{path}: recurrent state '{name}' has shape {shape}, not one batch axis and fixed other dimensions",
                fix="export the state with a single batch dimension, e.g. [layers, B, hidden]",
            )
        return axes[0], tuple(int(d) for d in rest)

    def __call__(self, obs: torch.Tensor, hidden: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(raw action [B, 1], next hidden [1, B, S]) from onnxruntime, as the TorchScript module returns them."""
        rows = obs.shape[0]
        feeds = {OBS_INPUT: np.ascontiguousarray(obs.numpy(), dtype=self.float_type)}
        packed = hidden.numpy()[0]
        offset = 0
        for name, _, axis, rest in self.states:
            width = int(np.prod(rest))
            block = packed[:, offset : offset + width].reshape(rows, *rest)
            feeds[name] = np.ascontiguousarray(np.moveaxis(block, 0, axis), dtype=self.float_type)
            offset += width
        names = [ACTION_OUTPUT, *(partner for _, partner, _, _ in self.states)]
        action, *states = self.session.run(names, feeds)
        axes = [axis for _, _, axis, _ in self.states]
        out = [np.moveaxis(state, axis, 0).reshape(rows, -1) for state, axis in zip(states, axes, strict=True)]
        hidden_out = np.concatenate(out, axis=1) if out else np.zeros((rows, 0))
        action = np.asarray(action, dtype=np.float32)
        return torch.from_numpy(action), torch.from_numpy(hidden_out.astype(np.float32)[None])

    def eval(self) -> OnnxModule:
        """Nothing to switch: an ONNX graph has no training mode (the TorchScript module's interface)."""
        return self
