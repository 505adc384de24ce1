"""One brain as an ONNX graph in ML-Agents' layout, so that Unity's ML-Agents package can run it.

The layout is that of ML-Agents Release 22 (``mlagents`` 1.1.0, ``com.unity.ml-agents``
3.0.0 on Sentis), as its exporter writes it (``mlagents/trainers/torch_entities/
model_serialization.py``, ``TensorNames``, ``SimpleActor.forward``, ``ActionModel.
get_action_out``): opset 9 (``SerializationSettings.onnx_opset``), and

- inputs ``obs_0`` ``[batch, obs]`` (float) and, for a discrete brain, ``action_masks``
  ``[batch, actions]`` (float, 1 = allowed);
- outputs ``version_number`` (3, ``MLAgents2_0``), ``memory_size`` (0: no recurrence), then
  for a discrete brain ``discrete_actions`` (a sample, int64 ``[batch, 1]``),
  ``discrete_action_output_shape`` (``[[actions]]``: one branch) and
  ``deterministic_discrete_actions``; for a continuous one ``continuous_actions``,
  ``continuous_action_output_shape`` (``[actions]``) and ``deterministic_continuous_actions``
  (float ``[batch, actions]``). The four metadata outputs are float constants of those
  names, which the ML-Agents package reads as constants of the model.

What the graph computes is this tool's policy (``mdrlbt.rl.inference``): the observation
normalization folded in as ``Clip((obs_0 - mean) * scale)``, the dense layers as ``Gemm``,
masked logits as ML-Agents masks them (``logits * mask - 1e8 * (1 - mask)``, the same values
as the learner's ``MASKED_LOGIT``), greedy actions as the largest logit, ``tanh(mean)`` for
SAC (ML-Agents writes its SAC's unsquashed mean there) and the mean clipped to [-1, 1] for
PPO (where ML-Agents writes ``clip(x, -3, 3) / 3``): the values the world receives. Samples
come from the graph's own ``Multinomial`` and ``RandomNormalLike``, as in ML-Agents' files.

The graph is written node by node (``onnx_proto``: the bytes ``onnx.helper`` would give,
without importing the onnx package) rather than traced by torch's exporter: the acting
functions are a few numpy expressions (torch does not run them: PPO and SAC act through a
numpy mirror of their weights), torch 2.13's exporter writes opset 18 and up through
dynamo (opset 9 only through its deprecated TorchScript path) and adds shape-juggling nodes,
while here every node is one the ML-Agents package knows and the file is the weights plus
about a dozen nodes.
"""

from __future__ import annotations

import numpy as np

from mdrlbt.export import onnx_proto
from mdrlbt.rl.inference import Head, InferencePolicy
from mdrlbt.rl.numpy_sampling import LOG_STD_MAX, LOG_STD_MIN, MASKED_LOGIT

OPSET = 9
"""``SerializationSettings.onnx_opset`` of ML-Agents Release 22."""
IR_VERSION = 7
MODEL_EXPORT_VERSION = 3
"""``SimpleActor.MODEL_EXPORT_VERSION``: ``ModelApiVersion.MLAgents2_0``."""
MLAGENTS_LAYOUT = "ML-Agents Release 22 (mlagents 1.1.0, com.unity.ml-agents 3.0.0)"

OBSERVATIONS = "obs_0"
ACTION_MASKS = "action_masks"
VERSION_NUMBER = "version_number"
MEMORY_SIZE = "memory_size"
DISCRETE_ACTIONS = "discrete_actions"
DISCRETE_SHAPE = "discrete_action_output_shape"
DETERMINISTIC_DISCRETE = "deterministic_discrete_actions"
CONTINUOUS_ACTIONS = "continuous_actions"
CONTINUOUS_SHAPE = "continuous_action_output_shape"
DETERMINISTIC_CONTINUOUS = "deterministic_continuous_actions"

MASKED_LOGITS = "masked_logits"
"""Intermediate values a caller may ask for (``with_outputs``): the discrete head's masked
logits, its probabilities and their logarithms, and a continuous head's mean and log
standard deviation."""
ACTION_PROBABILITIES = "action_probabilities"
ACTION_LOG_PROBABILITIES = "action_log_probabilities"
ACTION_MEAN = "action_mean"
ACTION_LOG_STD = "action_log_std"
BATCH = "batch"
HEAD_KEY = "mdrlbt.head"
"""The model's metadata entry naming its ``rl.inference.Head`` (how to sample from it)."""


def output_names(discrete: bool) -> list[str]:
    """The graph's outputs, in ML-Agents' order."""
    if discrete:
        return [
            VERSION_NUMBER,
            MEMORY_SIZE,
            DISCRETE_ACTIONS,
            DISCRETE_SHAPE,
            DETERMINISTIC_DISCRETE,
        ]
    return [
        VERSION_NUMBER,
        MEMORY_SIZE,
        CONTINUOUS_ACTIONS,
        CONTINUOUS_SHAPE,
        DETERMINISTIC_CONTINUOUS,
    ]


class _Graph:
    """Nodes and initializers under construction (serialized), with fresh names."""

    def __init__(self) -> None:
        self.nodes: list[bytes] = []
        self.initializers: list[bytes] = []
        self._count = 0

    def constant(self, name: str, value: np.ndarray) -> str:
        self.initializers.append(onnx_proto.tensor(name, np.asarray(value)))
        return name

    def node(self, op: str, inputs: list[str], output: str | None = None, **attrs: float) -> str:
        if output is None:
            self._count += 1
            output = f"{op.lower()}_{self._count}"
        self.nodes.append(onnx_proto.node(op, inputs, [output], **attrs))
        return output


def _body(graph: _Graph, policy: InferencePolicy) -> tuple[str, str | None]:
    """Normalization and dense layers; the last layer's output (for ``squashed_gaussian``
    its two halves as two layers: the mean and the unclipped log standard deviation)."""
    x = OBSERVATIONS
    norm = policy.normalization
    if norm is not None:
        centred = graph.node("Sub", [x, graph.constant("obs_mean", norm.shift)])
        scaled = graph.node("Mul", [centred, graph.constant("obs_scale", norm.scale)])
        x = graph.node("Clip", [scaled], "normalized_obs", min=-norm.clip, max=norm.clip)
    activation = "Relu" if policy.activation == "relu" else "Tanh"
    last = len(policy.layers) - 1
    for index, (weight, bias) in enumerate(policy.layers):
        if index == last:
            break
        w = graph.constant(f"dense_{index}.weight", weight)
        b = graph.constant(f"dense_{index}.bias", bias)
        x = graph.node(activation, [graph.node("Gemm", [x, w, b])])
    weight, bias = policy.layers[last]
    size = policy.action_size
    if policy.head is not Head.SQUASHED_GAUSSIAN:
        w = graph.constant(f"dense_{last}.weight", weight)
        b = graph.constant(f"dense_{last}.bias", bias)
        return graph.node("Gemm", [x, w, b]), None
    halves = []
    for part, columns in (("mean", slice(0, size)), ("log_std", slice(size, 2 * size))):
        w = graph.constant(f"dense_{last}.{part}.weight", np.ascontiguousarray(weight[:, columns]))
        b = graph.constant(f"dense_{last}.{part}.bias", np.ascontiguousarray(bias[columns]))
        halves.append(graph.node("Gemm", [x, w, b]))
    return halves[0], halves[1]


def _discrete_head(graph: _Graph, logits: str) -> None:
    block = graph.node(
        "Add",
        [graph.node("Mul", [ACTION_MASKS, graph.constant("minus_one", np.float32([-1.0]))]),
         graph.constant("one", np.float32([1.0]))],
    )  # fmt: skip
    allowed = graph.node("Mul", [logits, ACTION_MASKS])
    penalty = graph.node("Mul", [block, graph.constant("mask_logit", np.float32([-MASKED_LOGIT]))])
    masked = graph.node("Sub", [allowed, penalty], MASKED_LOGITS)
    graph.node("Softmax", [masked], ACTION_PROBABILITIES, axis=1)
    graph.node("LogSoftmax", [masked], ACTION_LOG_PROBABILITIES, axis=1)
    graph.node("ArgMax", [masked], DETERMINISTIC_DISCRETE, axis=1, keepdims=1)
    graph.node("Multinomial", [masked], DISCRETE_ACTIONS, sample_size=1, dtype=7)  # int64


def _continuous_head(
    graph: _Graph, policy: InferencePolicy, mean: str, raw_log_std: str | None
) -> None:
    graph.node("Identity", [mean], ACTION_MEAN)
    if policy.head is Head.GAUSSIAN:
        assert policy.log_std is not None
        log_std = graph.node(
            "Add",
            [
                graph.node("Mul", [mean, graph.constant("zero", np.float32([0.0]))]),
                graph.constant("log_std", policy.log_std.reshape(1, -1)),
            ],
            ACTION_LOG_STD,
        )  # fmt: skip  (mean * 0 + log_std: one row per request, as ML-Agents expands it)
    else:
        assert raw_log_std is not None
        log_std = graph.node(
            "Clip", [raw_log_std], ACTION_LOG_STD, min=LOG_STD_MIN, max=LOG_STD_MAX
        )
    noise = graph.node("RandomNormalLike", [mean], dtype=1)
    sample = graph.node("Add", [mean, graph.node("Mul", [noise, graph.node("Exp", [log_std])])])
    if policy.head is Head.SQUASHED_GAUSSIAN:
        graph.node("Tanh", [mean], DETERMINISTIC_CONTINUOUS)
        graph.node("Tanh", [sample], CONTINUOUS_ACTIONS)
    else:
        graph.node("Clip", [mean], DETERMINISTIC_CONTINUOUS, min=-1.0, max=1.0)
        graph.node("Clip", [sample], CONTINUOUS_ACTIONS, min=-1.0, max=1.0)


def build_model(
    policy: InferencePolicy, name: str, doc: str = "", metadata: dict[str, str] | None = None
) -> bytes:
    """The serialized ``onnx.ModelProto`` of ``policy``, with ``metadata`` among its metadata
    entries (``check`` checks it with the onnx package)."""
    float_, int64 = onnx_proto.TENSOR_FLOAT, onnx_proto.TENSOR_INT64
    graph = _Graph()
    out, raw_log_std = _body(graph, policy)
    size = policy.action_size
    inputs = [onnx_proto.tensor_value_info(OBSERVATIONS, float_, [BATCH, policy.obs_size])]
    graph.constant(VERSION_NUMBER, np.float32([MODEL_EXPORT_VERSION]))
    graph.constant(MEMORY_SIZE, np.float32([0]))
    if policy.discrete:
        inputs.append(onnx_proto.tensor_value_info(ACTION_MASKS, float_, [BATCH, size]))
        _discrete_head(graph, out)
        graph.constant(DISCRETE_SHAPE, np.float32([[size]]))
        shapes = {
            DISCRETE_ACTIONS: (int64, [BATCH, 1]),
            DISCRETE_SHAPE: (float_, [1, 1]),
            DETERMINISTIC_DISCRETE: (int64, [BATCH, 1]),
        }
    else:
        _continuous_head(graph, policy, out, raw_log_std)
        graph.constant(CONTINUOUS_SHAPE, np.float32([size]))
        shapes = {
            CONTINUOUS_ACTIONS: (float_, [BATCH, size]),
            CONTINUOUS_SHAPE: (float_, [1]),
            DETERMINISTIC_CONTINUOUS: (float_, [BATCH, size]),
        }
    shapes[VERSION_NUMBER] = (float_, [1])
    shapes[MEMORY_SIZE] = (float_, [1])
    outputs = [
        onnx_proto.tensor_value_info(output, *shapes[output])
        for output in output_names(policy.discrete)
    ]
    body = onnx_proto.graph(graph.nodes, name, inputs, outputs, graph.initializers)
    props = {HEAD_KEY: policy.head.value, **(metadata or {})}
    return onnx_proto.model(body, IR_VERSION, OPSET, "mdrlbt", doc, props)


def check(model: bytes) -> None:
    """``onnx.checker.check_model`` on a serialized model (imports the onnx package, ~1 s)."""
    import onnx

    onnx.checker.check_model(model)


_MODEL_GRAPH, _GRAPH_OUTPUT = 7, 12
"""``ModelProto.graph`` and ``GraphProto.output`` (onnx.proto)."""
_VALUE_NAME, _VALUE_TYPE, _TYPE_TENSOR = 1, 2, 1
_FLOAT_ELEM_TYPE = b"\x08\x01"
"""``TypeProto.Tensor.elem_type = FLOAT`` (field 1, varint 1)."""


def with_outputs(model: bytes, names: list[str]) -> bytes:
    """The serialized ``model`` that also outputs the intermediate values ``names`` (float,
    of any shape), without the onnx package: protobuf merges a message field that appears
    twice, so a second ``graph`` field holding only the new outputs appends them to the
    graph's outputs."""
    value_type = onnx_proto.field(_TYPE_TENSOR, _FLOAT_ELEM_TYPE)
    outputs = b"".join(
        onnx_proto.field(
            _GRAPH_OUTPUT,
            onnx_proto.field(_VALUE_NAME, name.encode())
            + onnx_proto.field(_VALUE_TYPE, value_type),
        )
        for name in names
    )
    return model + onnx_proto.field(_MODEL_GRAPH, outputs)
