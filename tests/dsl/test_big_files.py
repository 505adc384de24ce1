"""Big tree files load; the C and the pure YAML parser give the same diagnostics."""

from __future__ import annotations

from pathlib import Path

import pytest

import mdrlbt.dsl.yaml_parse as yaml_parse
from mdrlbt.dsl.loader import read_document
from mdrlbt.dsl.source import SourceText
from mdrlbt.dsl.yaml_loader import load_yaml

BRANCHES = 5300


def big_yaml(branches: int) -> str:
    lines = ["mdrlbt: 1", "name: big", "root:", "  Sequence:", "    children:"]
    for i in range(branches):
        lines += [
            "      - Fallback:",
            f"          name: branch_{i}  # branch {i}",
            "          children:",
            f'            - ScriptCondition: {{code: "count == {i}"}}',
            f"            - Script: {{code: 'count := {i} + 1', name: step_{i}}}",
        ]
    return "\n".join(lines) + "\n"


def test_a_one_mebibyte_yaml_tree_loads_without_diagnostics(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    path.write_text(big_yaml(BRANCHES), encoding="utf-8")
    assert path.stat().st_size > 1024 * 1024 > 128 * 1024
    doc, diagnostics = read_document(str(path))
    assert diagnostics == [] and doc is not None
    last = doc.root.children[-1]
    assert (len(doc.root.children), last.attr("name"), last.comments) == (
        BRANCHES,
        f"branch_{BRANCHES - 1}",
        [f"branch {BRANCHES - 1}"],
    )
    assert last.children[0].attrs["code"].pos_at(6).line == 5 + 5 * BRANCHES - 1


def test_the_c_parser_is_used_when_installed() -> None:
    pytest.importorskip("_ruamel_yaml")
    assert yaml_parse.has_c_parser()


PARITY_CASES = [
    "root:\n  Sequence: {children: [A, B}\n",
    "root: A\nname: x\nroot: B\n",
    "root:\n  Learn: {goal: }\n",
    "root: !!python/object:os.system A\n",
    "a: &a [x]\nroot: *a\n",
    "root:\n  Sequence:\n  - A\n - B\n",
    'root:\n  Script: {code: "unterminated}\n',
    "root: A\n---\nroot: B\n",
    "name:\nroot:\n  Script: {code: \"a\\tb\", x: 'it''s'}\n",
]


@pytest.mark.parametrize("text", PARITY_CASES)
def test_c_and_pure_parsers_give_the_same_diagnostics(
    text: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("_ruamel_yaml")
    with_c = load_yaml(SourceText("t.yaml", text))[1]
    monkeypatch.setattr(yaml_parse, "CParser", None)
    pure = load_yaml(SourceText("t.yaml", text))[1]
    print("\n".join(map(str, pure)))
    assert [str(d) for d in with_c] == [str(d) for d in pure]
