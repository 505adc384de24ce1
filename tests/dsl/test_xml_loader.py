"""The BehaviorTree.CPP v4 XML format: node forms, positions, includes, secure parsing."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from doc_outline import outline

from mdrlbt.dsl.loader import read_document
from mdrlbt.dsl.source import SourceText
from mdrlbt.dsl.xml_loader import load_xml

BTCPP_FILE = """\
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence name="root_sequence">
      <Action ID="SaySomething" name="hello" message="Hello"/>
      <OpenGripper name="open_gripper"/>
      <Decorator ID="RetryUntilSuccessful" num_attempts="3">
        <Condition ID="IsDoorOpen"/>
      </Decorator>
      <SubTree ID="Grasp" _autoremap="true" target="{goal}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Grasp"><AlwaysSuccess/></BehaviorTree>
  <TreeNodesModel>
    <Action ID="SaySomething" editable="true">
      <input_port name="message" type="std::string" default="hi">What to say</input_port>
    </Action>
  </TreeNodesModel>
</root>
"""


def load(text: str, path: str = "t.xml"):
    return load_xml(SourceText(path, text))


def messages(text: str) -> list[str]:
    return [str(d) for d in load(text)[1]]


def test_btcpp_file_loads_with_both_node_forms() -> None:
    doc, diagnostics = load(BTCPP_FILE)
    print("\n".join(outline(doc.root)))
    assert diagnostics == []
    assert outline(doc.root) == [
        "Sequence name=root_sequence",
        "  SaySomething name=hello message=Hello",
        "  OpenGripper name=open_gripper",
        "  RetryUntilSuccessful num_attempts=3",
        "    IsDoorOpen",
        "  SubTree ID=Grasp _autoremap=true target={goal}",
    ]
    assert list(doc.trees) == ["MainTree", "Grasp"]
    assert doc.node_models == {
        "SaySomething": {
            "category": "Action",
            "ports": {
                "message": {
                    "direction": "input",
                    "type": "std::string",
                    "default": "hi",
                    "description": "What to say",
                }
            },
            "attributes": {"editable": "true"},
        }
    }


def test_attribute_positions_point_at_the_attribute_in_the_file() -> None:
    doc, _ = load(BTCPP_FILE)
    say = doc.root.children[0]
    assert str(say.pos) == "t.xml:4:7"
    assert {k: str(a.pos) for k, a in say.attrs.items()} == {
        "name": "t.xml:4:33",
        "message": "t.xml:4:46",
    }


def test_attribute_on_a_continuation_line_has_its_own_line() -> None:
    doc, _ = load(
        '<root BTCPP_format="4">\n<BehaviorTree ID="a">\n<X\n   a="1"\n\tb="2"/>'
        "</BehaviorTree></root>"
    )
    assert [str(a.pos) for a in doc.root.attrs.values()] == ["t.xml:4:4", "t.xml:5:2"]


def test_main_tree_is_the_only_tree_when_not_named() -> None:
    doc, diagnostics = load(
        '<root BTCPP_format="4"><BehaviorTree ID="Only"><A/></BehaviorTree></root>'
    )
    assert (doc.main_tree, diagnostics) == ("Only", [])


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            '<root main_tree_to_execute="A"><BehaviorTree ID="A"><X/></BehaviorTree></root>',
            "t.xml:1:1: warning: <root> has no BTCPP_format: read as BehaviorTree.CPP version 4"
            ' (add BTCPP_format="4")',
        ),
        (
            '<root BTCPP_format="3"><BehaviorTree ID="A"><X/></BehaviorTree></root>',
            "t.xml:1:7: error: BehaviorTree.CPP version 3 files are not supported (convert it to"
            ' version 4 (BT.CPP\'s convert_v3_to_v4.py) and write BTCPP_format="4")',
        ),
        (
            '<root BTCPP_format="4" main_tree="A"><BehaviorTree ID="A"><X/></BehaviorTree></root>',
            "t.xml:1:24: error: unknown attribute 'main_tree' on <root> (did you mean"
            " 'main_tree_to_execute'? valid: BTCPP_format, main_tree_to_execute, mdrlbt, name,"
            " scenario)",
        ),
        (
            '<root BTCPP_format="4"><BehaviorTre ID="A"><X/></BehaviorTre></root>',
            "t.xml:1:24: error: unknown element <BehaviorTre> in <root> (did you mean"
            " 'BehaviorTree'? valid: BehaviorTree, include, TreeNodesModel, Brains)\n"
            't.xml:1:1: error: no <BehaviorTree> in the file (<BehaviorTree ID="main"> holds'
            " the tree)",
        ),
        (
            '<root BTCPP_format="4" main_tree_to_execute="B"><BehaviorTree ID="A"><X/>'
            "</BehaviorTree></root>",
            "t.xml:1:24: error: main_tree_to_execute names no tree: 'B' (valid: A)",
        ),
        (
            '<root BTCPP_format="4"><BehaviorTree ID="A"><X/><Y/></BehaviorTree></root>',
            't.xml:1:49: error: <BehaviorTree ID="A"> must hold exactly one node, not 2 (wrap'
            " several nodes in a <Sequence> or another control node)",
        ),
        (
            '<root BTCPP_format="4"><BehaviorTree ID="A"><Action name="x"/></BehaviorTree></root>',
            't.xml:1:45: error: <Action> needs ID= (e.g. <Action ID="MoveTo"/>)',
        ),
        (
            '<root BTCPP_format="4"><BehaviorTree ID="A"><X>hello</X></BehaviorTree></root>',
            "t.xml:1:48: error: text inside <X> is not allowed (give values as attributes;"
            " comments go in <!-- -->)",
        ),
        (
            '<root BTCPP_format="4"><BehaviorTree ID="A"><X/></BehaviorTree>'
            '<BehaviorTree ID="A"><Y/></BehaviorTree></root>',
            "t.xml:1:64: error: a second tree with ID 'A' (the first is at t.xml:1:24; rename one)",
        ),
        (
            '<root BTCPP_format="4"><BehaviorTree ID="A"><X a="1" a="2"/></BehaviorTree></root>',
            "t.xml:1:54: error: invalid XML: duplicate attribute (check the tags, quotes and '&'"
            " (write &amp;) near this place)",
        ),
        (
            '<root BTCPP_format="4">\n  <BehaviorTree ID="A"><X></BehaviorTree></root>',
            "t.xml:2:29: error: invalid XML: mismatched tag (check the tags, quotes and '&'"
            " (write &amp;) near this place)",
        ),
        (
            "<tree/>",
            "t.xml:1:1: error: the document element is <tree> (a BehaviorTree.CPP file starts"
            ' with <root BTCPP_format="4">)',
        ),
        (
            '<?xml version="1.0" encoding="ISO-8859-1"?><root/>',
            "t.xml:1:31: error: encoding 'ISO-8859-1' is not supported (tree files are UTF-8:"
            ' write encoding="UTF-8" and save the file as UTF-8)',
        ),
    ],
)
def test_xml_errors_have_exact_messages(text: str, expected: str) -> None:
    assert messages(text) == expected.split("\n")


@pytest.mark.parametrize(
    "text",
    [
        '<?xml version="1.0"?>\n<!DOCTYPE lolz [\n <!ENTITY lol "lol">\n'
        ' <!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">\n]>\n'
        '<root BTCPP_format="4"><BehaviorTree><X v="&lol2;"/></BehaviorTree></root>',
        '<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY e SYSTEM "file:///etc/passwd">]>\n'
        "<root>&e;</root>",
        '<?xml version="1.0"?>\n<!DOCTYPE r SYSTEM "http://example.invalid/x.dtd">\n<root/>',
    ],
)
def test_doctype_entities_and_external_references_are_refused(text: str) -> None:
    assert messages(text) == [
        "t.xml:2:1: error: a <!DOCTYPE> is not allowed (tree files cannot declare entities"
        " or load external files; remove the DOCTYPE)"
    ]


def test_unknown_entity_is_a_syntax_error() -> None:
    assert messages('<root BTCPP_format="4" name="&e;"/>') == [
        "t.xml:1:1: error: invalid XML: undefined entity (check the tags, quotes and '&'"
        " (write &amp;) near this place)"
    ]


# -- includes ---------------------------------------------------------------------------------

MAIN = """<root BTCPP_format="4" main_tree_to_execute="Main">
  <include path="{path}"/>
  <BehaviorTree ID="Main"><SubTree ID="Sub"/></BehaviorTree>
</root>
"""
SUB = '<root BTCPP_format="4"><BehaviorTree ID="Sub"><AlwaysSuccess/></BehaviorTree></root>\n'


def write(path: Path, text: str) -> str:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_include_is_relative_to_the_including_file(tmp_path: Path) -> None:
    main = write(tmp_path / "main.xml", MAIN.format(path="lib/sub.xml"))
    write(
        tmp_path / "lib" / "sub.xml",
        SUB.replace("<AlwaysSuccess/>", '<SubTree ID="Leaf"/>').replace("</root>", "").rstrip()
        + '<include path="leaf.xml"/></root>',
    )
    write(tmp_path / "lib" / "leaf.xml", SUB.replace("Sub", "Leaf"))
    doc, diagnostics = read_document(main)
    assert diagnostics == []
    assert list(doc.trees) == ["Main", "Sub", "Leaf"]
    assert doc.includes == [str(tmp_path / "lib" / "sub.xml"), str(tmp_path / "lib" / "leaf.xml")]
    assert doc.trees["Leaf"].pos.file == str(tmp_path / "lib" / "leaf.xml")


def test_include_cycle_is_reported_at_the_include_closing_it(tmp_path: Path) -> None:
    main = write(tmp_path / "main.xml", MAIN.format(path="sub.xml"))
    write(tmp_path / "sub.xml", SUB.replace("</root>", '<include path="main.xml"/></root>'))
    _, diagnostics = read_document(main)
    assert [str(d) for d in diagnostics] == [
        f"{tmp_path / 'sub.xml'}:1:87: error: include cycle: main.xml -> sub.xml -> main.xml"
        " (remove one of these includes)"
    ]


@pytest.mark.parametrize(
    ("include", "expected"),
    [
        (
            "/etc/passwd",
            "include path '/etc/passwd' is not a relative path (give a path relative"
            " to this file, e.g. subtrees/rescue.xml)",
        ),
        (
            "../outside.xml",
            "include '../outside.xml' leads outside {root} (tree files may include"
            " only files in the directory of the file given, or below it)",
        ),
        (
            "link.xml",
            "include 'link.xml' leads outside {root} (tree files may include only"
            " files in the directory of the file given, or below it)",
        ),
        (
            "missing.xml",
            "cannot include 'missing.xml': file not found (looked for {root}/missing.xml)",
        ),
        (
            "lib",
            "cannot include 'lib': is a directory, not a tree file (give a .yaml, .yml or"
            " .xml file)",
        ),
    ],
)
def test_includes_that_are_refused(tmp_path: Path, include: str, expected: str) -> None:
    root = tmp_path / "trees"
    main = write(root / "main.xml", MAIN.format(path=include))
    write(tmp_path / "outside.xml", SUB)
    (root / "lib").mkdir()
    os.symlink(tmp_path / "outside.xml", root / "link.xml")
    _, diagnostics = read_document(main)
    assert [str(d) for d in diagnostics][0] == f"{main}:2:12: error: " + expected.format(
        root=os.path.realpath(root) if "outside" in expected else root
    )
