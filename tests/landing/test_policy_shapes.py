"""A policy off the contract is refused at load in one line that names the shape or format expected: an ONNX whose
`actions` are not [B, 1], a TorchScript module returning another shape, a .pt that is no TorchScript policy."""

from __future__ import annotations

from pathlib import Path

import onnx
import pytest
import torch
from helpers.policies import save_policy
from onnx import TensorProto, helper

from wavelander.errors import CheckpointError
from wavelander.landing.policy import load_policy


def linear_onnx(path: Path, weight_shape: list[int], output_shape: list) -> Path:
    """actions = obs @ w (zeros) with w of weight_shape: [4, 2] gives [B, 2], [4] gives [B]."""
    size = 4 * (weight_shape[1] if len(weight_shape) > 1 else 1)
    graph = helper.make_graph(
        [helper.make_node("MatMul", ["obs", "w"], ["actions"])],
        "linear",
        [helper.make_tensor_value_info("obs", TensorProto.FLOAT, ["batch", 4])],
        [helper.make_tensor_value_info("actions", TensorProto.FLOAT, output_shape)],
        [helper.make_tensor("w", TensorProto.FLOAT, weight_shape, [0.0] * size)],
    )
    onnx.save(helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)]), str(path))
    return path


class TwoActions(torch.nn.Module):
    def forward(self, obs: torch.Tensor, hidden: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return obs[:, :2] * 0.0, hidden


def one_line(path: Path, folder: Path) -> str:
    with pytest.raises(CheckpointError) as error:
        load_policy(str(path), str(folder))
    line = error.value.one_line()
    assert "\n" not in line
    return line


@pytest.mark.parametrize(
    "weight, output, named",
    [([4, 2], ["batch", 2], "[B, 2]"), ([4], ["batch"], "[B]")],
)
def test_an_onnx_whose_actions_are_not_b_by_1_is_refused_naming_both_shapes(
    tmp_path: Path, weight: list[int], output: list, named: str
) -> None:
    line = one_line(linear_onnx(tmp_path / "bad.onnx", weight, output), tmp_path)
    assert f"its output 'actions' has shape {named}, expected [B, 1] (the vertical velocity in m/s)" in line
    assert "hidden" not in line


def test_a_torchscript_policy_returning_two_actions_per_row_is_refused(tmp_path: Path) -> None:
    line = one_line(save_policy(tmp_path, TwoActions()), tmp_path)
    assert "its action has shape [B, 2], expected [B, 1]" in line


@pytest.mark.parametrize(
    "write",
    [
        lambda p: p.write_bytes(b"not a policy"),
        lambda p: torch.save({"weight": torch.zeros(2)}, p),
    ],
)
def test_a_pt_that_is_no_torchscript_policy_says_so_rather_than_asking_for_policy_json(tmp_path: Path, write) -> None:
    path = tmp_path / "weights.pt"
    write(path)
    line = one_line(path, tmp_path)
    assert "is not a loadable TorchScript policy: no torch.jit.save archive" in line and "policy.json" not in line
    assert "fix: pass an exported policy.pt (wavelander export <run>)" in line
