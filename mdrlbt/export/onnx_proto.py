"""The ONNX messages an exported brain is made of, written straight to protobuf's wire format.

``onnx_graph`` builds every brain from these few messages (``ModelProto``, ``GraphProto``,
``NodeProto`` with float and int attributes, float ``TensorProto`` initializers,
``ValueInfoProto`` of tensors). Writing them here rather than through ``onnx.helper`` keeps
the onnx package out of ``eval RUN --backend onnx``: importing it costs about a second
(``onnx.helper`` loads ``ml_dtypes``), and onnxruntime runs the bytes without it.

The bytes are those ``onnx.helper`` and protobuf give for the same model: the fields of each
message in field-number order (protobuf's own order), a field that ``onnx.helper`` sets
explicitly written even when it holds its default (onnx.proto is proto2), repeated numbers
unpacked (proto2's default). Field numbers are onnx.proto's (ONNX 1.23).
"""

from __future__ import annotations

import numbers
import struct
from collections.abc import Iterable, Sequence

import numpy as np

_VARINT, _FIXED32, _LENGTH = 0, 5, 2

TENSOR_FLOAT, TENSOR_INT64 = 1, 7
"""``TensorProto.DataType``: FLOAT and INT64."""
_ATTRIBUTE_FLOAT, _ATTRIBUTE_INT = 1, 2
"""``AttributeProto.AttributeType``."""


def varint(value: int) -> bytes:
    """A base-128 varint; a negative int64 as its 10-byte two's complement."""
    value &= (1 << 64) - 1
    out = bytearray()
    while True:
        low, value = value & 0x7F, value >> 7
        out.append(low | (0x80 if value else 0))
        if not value:
            return bytes(out)


def field(number: int, payload: bytes) -> bytes:
    """One length-delimited field (wire type 2): a string, bytes or a message."""
    return varint(number << 3 | _LENGTH) + varint(len(payload)) + payload


def _number(number: int, value: int) -> bytes:
    return varint(number << 3 | _VARINT) + varint(value)


def _text(number: int, value: str) -> bytes:
    return field(number, value.encode())


def tensor(name: str, array: np.ndarray) -> bytes:
    """``TensorProto`` of a float32 array, as ``numpy_helper.from_array`` writes it: dims,
    data type, name, raw little-endian data."""
    if array.dtype != np.float32:
        raise ValueError(f"initializer {name!r} is {array.dtype}; only float32 is written")
    dims = b"".join(_number(1, size) for size in array.shape)
    raw = np.ascontiguousarray(array, dtype="<f4").tobytes()
    return dims + _number(2, TENSOR_FLOAT) + _text(8, name) + field(9, raw)


def _attribute(name: str, value: float) -> bytes:
    """``AttributeProto`` as ``helper.make_attribute`` writes an int or a float (a float32)."""
    if isinstance(value, numbers.Integral):
        return _text(1, name) + _number(3, int(value)) + _number(20, _ATTRIBUTE_INT)
    if not isinstance(value, numbers.Real):
        raise TypeError(f"attribute {name!r}: only ints and floats are written, not {value!r}")
    single = varint(2 << 3 | _FIXED32) + struct.pack("<f", float(value))
    return _text(1, name) + single + _number(20, _ATTRIBUTE_FLOAT)


def node(op: str, inputs: Sequence[str], outputs: Sequence[str], **attrs: float) -> bytes:
    """``NodeProto`` as ``helper.make_node`` writes it, attributes sorted by name."""
    parts = [_text(1, name) for name in inputs]
    parts += [_text(2, name) for name in outputs]
    parts.append(_text(4, op))
    parts += [field(5, _attribute(key, value)) for key, value in sorted(attrs.items())]
    return b"".join(parts)


def tensor_value_info(name: str, elem_type: int, shape: Sequence[int | str]) -> bytes:
    """``ValueInfoProto`` of a tensor, as ``helper.make_tensor_value_info`` writes it: a dim
    is a size (int) or a symbolic name (str)."""
    dims = b"".join(
        field(1, _text(2, dim) if isinstance(dim, str) else _number(1, dim)) for dim in shape
    )
    tensor_type = _number(1, elem_type) + field(2, dims)
    return _text(1, name) + field(2, field(1, tensor_type))


def graph(
    nodes: Iterable[bytes],
    name: str,
    inputs: Iterable[bytes],
    outputs: Iterable[bytes],
    initializers: Iterable[bytes],
) -> bytes:
    """``GraphProto`` as ``helper.make_graph`` writes it (no doc string)."""
    return (
        b"".join(field(1, one) for one in nodes)
        + _text(2, name)
        + b"".join(field(5, one) for one in initializers)
        + b"".join(field(11, one) for one in inputs)
        + b"".join(field(12, one) for one in outputs)
    )


def model(
    body: bytes,
    ir_version: int,
    opset: int,
    producer: str,
    doc: str,
    metadata: dict[str, str],
) -> bytes:
    """``ModelProto`` as ``helper.make_model`` (default domain at ``opset``, the producer's
    name and the doc string) then ``helper.set_model_props`` (``metadata``) write it."""
    opset_id = _text(1, "") + _number(2, opset)
    props = b"".join(field(14, _text(1, key) + _text(2, value)) for key, value in metadata.items())
    return (
        _number(1, ir_version)
        + _text(2, producer)
        + _text(6, doc)
        + field(7, body)
        + field(8, opset_id)
        + props
    )
