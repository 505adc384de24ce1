"""``mdrlbt export``: one ONNX file per brain in ML-Agents' layout that computes what the
trained learner computes, the tree as BehaviorTree.CPP XML that both ``mdrlbt validate``
and BehaviorTree.CPP load, and a manifest that describes both."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
from btcpp_stand_ins import load_in_btcpp
from trained_runs import recorded_observations
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.compiler.tree_nodes_model import undeclared
from mdrlbt.dsl.loader import load_document
from mdrlbt.export import onnx_graph
from mdrlbt.export.onnx_policy import OnnxPolicy
from mdrlbt.rl.sampling import masked_logits, numpy_masked_log_softmax

onnx = pytest.importorskip("onnx")
ort = pytest.importorskip("onnxruntime")
runner = CliRunner()
BRAINS = [
    ("discrete", "navigator"),  # PPO, discrete actions
    ("discrete", "planner"),  # discrete SAC, an option brain with masks
    ("sac", "navigator"),  # discrete SAC, actions
    ("sac", "planner"),  # PPO, an option brain with masks
    ("continuous", "squashed"),  # SAC, continuous
    ("continuous", "gaussian"),  # PPO, continuous
]
ML_AGENTS_OUTPUTS = {
    # ModelSerializer.output_names of ML-Agents Release 22, by action kind
    True: [
        "version_number",
        "memory_size",
        "discrete_actions",
        "discrete_action_output_shape",
        "deterministic_discrete_actions",
    ],
    False: [
        "version_number",
        "memory_size",
        "continuous_actions",
        "continuous_action_output_shape",
        "deterministic_continuous_actions",
    ],
}


@pytest.fixture(scope="module")
def recorded(exported: dict) -> dict:
    return {name: recorded_observations(run) for name, run in exported["runs"].items()}


def _reference_probabilities(learner: object, obs: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """The learner's own action probabilities: PPO's numpy policy, discrete SAC's torch actor."""
    normalized = learner.normalizer.normalize(obs)
    if hasattr(learner, "policy"):
        return np.exp(numpy_masked_log_softmax(learner.policy(normalized), mask))
    with torch.inference_mode():
        logits = masked_logits(learner.actor(torch.from_numpy(normalized)), torch.from_numpy(mask))
        return torch.softmax(logits, -1).numpy()


@pytest.mark.parametrize(("run", "brain"), BRAINS, ids=lambda v: v)
def test_onnxruntime_acts_as_the_trained_learner(run: str, brain: str, exported, recorded) -> None:
    observations, brains = recorded[run]
    obs, mask = observations[brain]
    learner = brains[brain].learner
    path = exported["out"][run] / f"{brain}.onnx"
    policy = OnnxPolicy(path)
    if policy.discrete:
        if mask is None:  # an action brain: every action allowed, and random masks too
            rng = np.random.default_rng(0)
            mask = rng.random((len(obs), policy.action_size)) < 0.7
            mask[np.arange(len(obs)), rng.integers(0, policy.action_size, len(obs))] = True
        torch_actions = learner.act(obs, mask, deterministic=True).actions
        onnx_actions = policy.act(obs, mask, deterministic=True).actions
        assert np.array_equal(onnx_actions, torch_actions)
        session = ort.InferenceSession(
            onnx_graph.with_outputs(path.read_bytes(), [onnx_graph.ACTION_PROBABILITIES]),
            providers=["CPUExecutionProvider"],
        )
        feed = {"obs_0": obs, "action_masks": mask.astype(np.float32)}
        probabilities = session.run([onnx_graph.ACTION_PROBABILITIES], feed)[0]
        expected = _reference_probabilities(learner, obs, mask)
        assert np.abs(probabilities - expected).max() <= 1e-5
        assert (probabilities[~mask] == 0).all()
    else:
        torch_actions = learner.act(obs, None, deterministic=True).actions
        onnx_actions = policy.act(obs, None, deterministic=True).actions
        assert np.abs(np.clip(onnx_actions, -1, 1) - np.clip(torch_actions, -1, 1)).max() <= 1e-5
        assert len(onnx_actions) == len(obs) == 10_000


def test_outputs_are_added_to_the_serialized_model_as_onnx_adds_them(exported) -> None:
    model = onnx.load(str(exported["out"]["discrete"] / "planner.onnx"))
    added = [onnx_graph.ACTION_LOG_PROBABILITIES, onnx_graph.MASKED_LOGITS]
    expected = onnx.ModelProto()
    expected.CopyFrom(model)
    for name in added:
        expected.graph.output.append(
            onnx.helper.make_tensor_value_info(name, onnx.TensorProto.FLOAT, None)
        )
    extended = onnx.load_model_from_string(
        onnx_graph.with_outputs(model.SerializeToString(), added)
    )
    assert extended == expected
    assert [value.name for value in extended.graph.output][-2:] == added


@pytest.mark.parametrize(("run", "brain"), BRAINS, ids=lambda v: v)
def test_the_file_is_what_protobuf_writes_for_its_model(run: str, brain: str, exported) -> None:
    # written without the onnx package (onnx_proto): read back and written again by protobuf,
    # it is the same bytes, every field in protobuf's order and encoding
    written = (exported["out"][run] / f"{brain}.onnx").read_bytes()
    assert onnx.load_model_from_string(written).SerializeToString() == written


@pytest.mark.parametrize(("run", "brain"), BRAINS, ids=lambda v: v)
def test_the_graph_has_ml_agents_layout(run: str, brain: str, exported) -> None:
    model = onnx.load(str(exported["out"][run] / f"{brain}.onnx"))
    manifest = json.loads((exported["out"][run] / "manifest.json").read_text("utf-8"))
    entry = manifest["brains"][brain]
    discrete, size = entry["actions"]["discrete"], entry["actions"]["size"]
    obs_size = entry["observations"]["size"]
    assert [o.domain for o in model.opset_import] == [""]
    assert model.opset_import[0].version == 9

    def shape(value) -> list:  # noqa: ANN001
        dims = value.type.tensor_type.shape.dim
        return [d.dim_param or d.dim_value for d in dims]

    inputs = {value.name: shape(value) for value in model.graph.input}
    expected_inputs = {"obs_0": ["batch", obs_size]}
    if discrete:
        expected_inputs["action_masks"] = ["batch", size]
    assert inputs == expected_inputs
    assert [value.name for value in model.graph.output] == ML_AGENTS_OUTPUTS[discrete]
    outputs = {
        value.name: (shape(value), value.type.tensor_type.elem_type) for value in model.graph.output
    }
    float_, int64 = onnx.TensorProto.FLOAT, onnx.TensorProto.INT64
    if discrete:
        assert outputs["discrete_actions"] == (["batch", 1], int64)
        assert outputs["deterministic_discrete_actions"] == (["batch", 1], int64)
        assert outputs["discrete_action_output_shape"] == ([1, 1], float_)
    else:
        assert outputs["continuous_actions"] == (["batch", size], float_)
        assert outputs["deterministic_continuous_actions"] == (["batch", size], float_)
        assert outputs["continuous_action_output_shape"] == ([1], float_)
    constants = {i.name: onnx.numpy_helper.to_array(i) for i in model.graph.initializer}
    assert constants["version_number"].tolist() == [3.0]
    assert constants["memory_size"].tolist() == [0.0]
    if discrete:
        assert constants["discrete_action_output_shape"].tolist() == [[float(size)]]
    else:
        assert constants["continuous_action_output_shape"].tolist() == [float(size)]
    assert all(constants[name].dtype == np.float32 for name in ("version_number", "memory_size"))


def test_the_manifest_describes_the_files(exported) -> None:
    out = exported["out"]["discrete"]
    manifest = json.loads((out / "manifest.json").read_text("utf-8"))
    assert manifest["format"] == "mdrlbt-export/1"
    assert manifest["formats"]["onnx_opset"] == 9
    assert sorted(manifest["brains"]) == ["navigator", "planner"]
    planner = manifest["brains"]["planner"]
    assert (planner["algorithm"], planner["role"]) == ("sac", "option")
    groups = planner["observations"]["groups"]
    assert [g["group"] for g in groups] == ["tasks", "targets", "action_mask"]
    assert groups[-1]["size"] == 3 == planner["actions"]["size"]
    offsets = [g["offset"] for g in groups]
    assert offsets == [0, groups[0]["size"], groups[0]["size"] + groups[1]["size"]]
    assert all(len(g["mean"]) == len(g["std"]) == g["size"] for g in groups)
    navigator = manifest["brains"]["navigator"]
    assert navigator["nodes"] == ["save_victim", "put_out_fire", "catch_criminal"]
    assert navigator["inputs"] == ["obs_0", "action_masks"]
    assert sorted(p.name for p in out.iterdir()) == [
        "manifest.json",
        "navigator.onnx",
        "planner.onnx",
        "tree.xml",
    ]


@pytest.mark.parametrize("run", ["discrete", "sac", "continuous"])
def test_the_exported_tree_loads_in_validate_and_in_btcpp(run: str, exported) -> None:
    tree = exported["out"][run] / "tree.xml"
    result = runner.invoke(cli.app, ["validate", str(tree)])
    assert (result.exit_code, result.stdout) == (0, f"{tree}: ok\n")
    doc = load_document(str(tree))
    assert undeclared(doc) == []
    for node in doc.walk():
        if node.attr("brain"):
            assert (tree.parent / node.attr("brain_file")).is_file()
    assert "main" in load_in_btcpp(tree.read_text(encoding="utf-8"))


def test_export_refuses_a_folder_that_is_no_run(tmp_path: Path) -> None:
    result = runner.invoke(cli.app, ["export", str(tmp_path), "--out", str(tmp_path / "x")])
    assert result.exit_code == 2
    assert result.stderr == (
        f"mdrlbt export: {tmp_path} is not a training run directory (no config.json)\n"
    )


def test_export_refuses_a_folder_with_files(exported, tmp_path: Path) -> None:
    (tmp_path / "keep.txt").write_text("mine", encoding="utf-8")
    run = exported["runs"]["sac"]
    result = runner.invoke(cli.app, ["export", str(run), "--out", str(tmp_path)])
    assert result.exit_code == 2
    assert result.stderr == (
        f"mdrlbt export: --out: {tmp_path} is not empty; give a new or empty folder\n"
    )
