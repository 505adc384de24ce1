"""Every kind of bad file gives diagnostics, never an exception; random bytes and random
mutations of valid files too."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mdrlbt.dsl.diagnostics import DiagnosticError
from mdrlbt.dsl.loader import load_document, read_document
from mdrlbt.dsl.source import MAX_FILE_BYTES, decode_source
from mdrlbt.dsl.xml_loader import load_xml
from mdrlbt.dsl.yaml_loader import load_yaml

EXAMPLES = Path(__file__).resolve().parents[2] / "trees" / "examples"
DEEP = 10_000

BAD_FILES: list[tuple[str, bytes, str]] = [
    (
        "empty.yaml",
        b"",
        "{f}:1:1: error: empty file (a tree file is a mapping with at least 'root:' (the main"
        " tree))",
    ),
    ("empty.xml", b"", '{f}:1:1: error: empty file (start with <root BTCPP_format="4">)'),
    (
        "binary.yaml",
        b"ro\x00ot",
        "{f}:1:3: error: binary file: it contains a NUL byte (tree files are UTF-8 text (.yaml,"
        " .yml or .xml))",
    ),
    (
        "latin1.yaml",
        b"root: caf\xe9\n",
        "{f}:1:10: error: invalid UTF-8: byte 0xe9 cannot start or continue a character (save"
        " the file as UTF-8)",
    ),
    (
        "python.yaml",
        b"root: !!python/object/apply:os.system AlwaysSuccess\n",
        "{f}:1:7: error: tag '!!python/object/apply:os.system' is not allowed (tree files hold"
        " plain data: use YAML core tags only (!!str, !!int, !!float, !!bool, !!null, !!map,"
        " !!seq) or none)",
    ),
    (
        "bomb.yaml",
        b'a: &a ["x", "x"]\nb: &b [*a, *a]\nroot: AlwaysSuccess\n',
        "{f}:2:8: error: alias '*a' is not allowed (aliases can expand without bound; repeat the"
        " value or use a subtree)\n"
        "{f}:2:12: error: alias '*a' is not allowed (aliases can expand without bound; repeat the"
        " value or use a subtree)\n"
        "{f}:1:1: error: unknown key 'a' (valid: mdrlbt, name, scenario, main_tree, brains,"
        " node_models, root, subtrees)\n"
        "{f}:2:1: error: unknown key 'b' (valid: mdrlbt, name, scenario, main_tree, brains,"
        " node_models, root, subtrees)",
    ),
    (
        "duplicate.yaml",
        b"root: A\nname: x\nroot: B\n",
        "{f}:3:1: error: duplicate key 'root' (it was first given at line 1, column 1)",
    ),
    (
        "malformed.yaml",
        b"root:\n  Sequence: {children: [A, B}\n",
        "{f}:2:29: error: invalid YAML: while parsing a flow sequence, expected ',' or ']', but"
        " got '}' (check indentation, quotes and brackets near this place)",
    ),
    (
        "two.yaml",
        b"root: A\n---\nroot: B\n",
        "{f}:2:1: error: a second YAML document (a tree file holds one document; remove the"
        " '---' line or split the file)",
    ),
    (
        "deep.yaml",
        b"root: " + b"[" * DEEP + b"]" * DEEP + b"\n",
        "{f}:1:206: error: nesting deeper than 200 levels (flatten the tree with subtrees)",
    ),
    (
        "deep.xml",
        b'<root BTCPP_format="4">' + b"<a>" * DEEP + b"</a>" * DEEP + b"</root>",
        "{f}:1:321: error: elements nested deeper than 100 levels (flatten the tree with"
        " <SubTree>)",
    ),
    (
        "huge.yaml",
        b"# " + b"x" * MAX_FILE_BYTES + b"\n",
        "{f}"
        f":1:1: error: file too large: {MAX_FILE_BYTES + 3} bytes (tree files are limited"
        f" to {MAX_FILE_BYTES} bytes)",
    ),
    (
        "tree.txt",
        b"root: A\n",
        "{f}:1:1: error: unknown tree file type (.txt) (tree files end in .yaml, .yml or .xml)",
    ),
]


@pytest.mark.parametrize(("name", "data", "expected"), BAD_FILES, ids=[b[0] for b in BAD_FILES])
def test_bad_file_gives_exactly_this_diagnostic(
    tmp_path: Path, name: str, data: bytes, expected: str
) -> None:
    path = tmp_path / name
    path.write_bytes(data)
    doc, diagnostics = read_document(str(path))
    assert [str(d) for d in diagnostics] == expected.replace("{f}", str(path)).split("\n")
    with pytest.raises(DiagnosticError, match=r"^" + str(path).replace(".", r"\.")):
        load_document(str(path))


@pytest.mark.parametrize(
    ("make", "expected"),
    [
        (lambda p: None, "{f}:1:1: error: file not found (check the path)"),
        (
            lambda p: p.mkdir(),
            "{f}:1:1: error: is a directory, not a tree file (give a .yaml, .yml or .xml file)",
        ),
        (
            lambda p: os.mkfifo(p),
            "{f}:1:1: error: not a regular file (give a .yaml, .yml or .xml file)",
        ),
        (
            lambda p: os.symlink("/dev/zero", p),
            "{f}:1:1: error: not a regular file (give a .yaml, .yml or .xml file)",
        ),
    ],
    ids=["missing", "directory", "fifo", "device"],
)
def test_paths_that_are_not_tree_files(tmp_path: Path, make, expected: str) -> None:
    path = tmp_path / "tree.yaml"
    make(path)
    _, diagnostics = read_document(str(path))
    assert [str(d) for d in diagnostics] == [expected.replace("{f}", str(path))]


def test_a_missing_path_without_a_suffix_is_reported_missing(tmp_path: Path) -> None:
    path = tmp_path / "nosuch"
    _, diagnostics = read_document(str(path))
    assert [str(d) for d in diagnostics] == [f"{path}:1:1: error: file not found (check the path)"]
    path.mkdir()
    _, diagnostics = read_document(str(path))
    assert [str(d) for d in diagnostics] == [
        f"{path}:1:1: error: unknown tree file type (no suffix) (tree files end in .yaml, "
        ".yml or .xml)"
    ]


def load_bytes(data: bytes, fmt: str) -> list[str]:
    try:
        source = decode_source(f"fuzz.{fmt}", data)
    except DiagnosticError as error:
        return [str(d) for d in error.diagnostics]
    doc, diagnostics = load_yaml(source) if fmt == "yaml" else load_xml(source)
    assert doc is not None or diagnostics
    return [str(d) for d in diagnostics]


@settings(max_examples=150, deadline=None)
@given(st.binary(max_size=300), st.sampled_from(["yaml", "xml"]))
def test_random_bytes_give_only_diagnostics(data: bytes, fmt: str) -> None:
    for line in load_bytes(data, fmt):
        assert line.startswith(f"fuzz.{fmt}:")


SEEDS = sorted(p for p in EXAMPLES.rglob("*") if p.suffix in (".yaml", ".xml"))


@st.composite
def mutations(draw: st.DrawFn) -> tuple[bytes, str]:
    path = draw(st.sampled_from(SEEDS))
    data = bytearray(path.read_bytes())
    for _ in range(draw(st.integers(1, 4))):
        where = draw(st.integers(0, len(data)))
        action = draw(st.sampled_from(["flip", "cut", "insert", "truncate"]))
        if action == "flip" and where < len(data):
            data[where] = draw(st.integers(0, 255))
        elif action == "cut":
            del data[where : where + draw(st.integers(1, 20))]
        elif action == "insert":
            token = draw(
                st.sampled_from(
                    [
                        b"<",
                        b">",
                        b'"',
                        b"&",
                        b"{",
                        b"[",
                        b":",
                        b"\n  ",
                        b"- ",
                        b"*a",
                        b"&a ",
                        b"!!python/name:os.system ",
                        b"<!DOCTYPE x>",
                        b"\t",
                        b"\xff",
                    ]
                )
            )
            data[where:where] = token
        else:
            del data[where:]
    return bytes(data), path.suffix[1:]


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutations())
def test_mutated_example_files_give_only_diagnostics(case: tuple[bytes, str]) -> None:
    data, fmt = case
    for line in load_bytes(data, fmt):
        assert line.startswith(f"fuzz.{fmt}:")
