"""Where an attribute's value starts, and where each of its characters is in the file."""

from __future__ import annotations

import pytest

from mdrlbt.dsl.diagnostics import SourcePos
from mdrlbt.dsl.model import Attribute
from mdrlbt.dsl.source import SourceText
from mdrlbt.dsl.xml_loader import load_xml
from mdrlbt.dsl.yaml_loader import load_yaml


def yaml_attribute(text: str, name: str = "code") -> Attribute:
    doc, diagnostics = load_yaml(SourceText("t.yaml", text))
    assert diagnostics == [] and doc is not None
    return doc.root.attrs[name]


def xml_attribute(line: str, name: str = "code") -> Attribute:
    text = f'<root BTCPP_format="4">\n<BehaviorTree ID="main">\n{line}\n</BehaviorTree>\n</root>\n'
    doc, diagnostics = load_xml(SourceText("t.xml", text))
    assert diagnostics == [] and doc is not None
    return doc.root.attrs[name]


# (text, offset in the value, expected line, expected column)
YAML_CASES = [
    ("root:\n  Script: {code: x == 1}\n", 2, 2, 20),
    ('root:\n  Script: {code: "x == 1"}\n', 2, 2, 21),
    ("root:\n  Script: {code: 'x == 1'}\n", 0, 2, 19),
    ("root:\n  Script: {code: 'it''s == 1'}\n", 5, 2, 25),
    ('root:\n  Script: {code: "\\t== 1"}\n', 1, 2, 21),
    ('root:\n  Script: {code: "\\u00e9 == 1"}\n', 2, 2, 26),
    ("root:\n  Script:\n    code: >-\n      a := 1;\n      b ==== 2\n", 10, 5, 9),
    ("root:\n  Script:\n    code: |\n      a := 1\n      b ==== 2\n", 9, 5, 9),
    ("root:\n  Script:\n    code: a := 1;\n      b ==== 2\n", 10, 4, 9),
]


@pytest.mark.parametrize(("text", "offset", "line", "column"), YAML_CASES)
def test_yaml_value_characters_map_to_their_column(
    text: str, offset: int, line: int, column: int
) -> None:
    print(text)
    assert yaml_attribute(text).pos_at(offset) == SourcePos("t.yaml", line, column)


def test_yaml_value_pos_is_after_the_quote() -> None:
    attribute = yaml_attribute('root:\n  Script: {code: "x"}\n')
    assert (attribute.pos, attribute.value_pos) == (
        SourcePos("t.yaml", 2, 12),
        SourcePos("t.yaml", 2, 19),
    )


XML_CASES = [
    ('<Script code="x ==== 1"/>', 4, 3, 19),
    ('<Script code="a &amp;&amp; b ==== 2"/>', 9, 3, 32),
    ('<Script code="a &lt; b &#10;c ==== 2"/>', 10, 3, 32),
    ("<Script code='x ==== 1'/>", 0, 3, 15),
]


@pytest.mark.parametrize(("line", "offset", "line_no", "column"), XML_CASES)
def test_xml_value_characters_map_to_their_column_through_entities(
    line: str, offset: int, line_no: int, column: int
) -> None:
    print(line)
    assert xml_attribute(line).pos_at(offset) == SourcePos("t.xml", line_no, column)


def test_xml_value_pos_is_after_the_quote() -> None:
    attribute = xml_attribute('<Script  code="x"/>')
    assert (attribute.pos, attribute.value_pos) == (
        SourcePos("t.xml", 3, 10),
        SourcePos("t.xml", 3, 16),
    )


def test_attribute_without_value_pos_counts_from_its_name() -> None:
    attribute = Attribute("x == 1", SourcePos("f", 3, 7))
    assert attribute.pos_at(2) == SourcePos("f", 3, 9)
