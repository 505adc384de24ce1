"""Comments stay with the node, brain or key they describe, through YAML and XML."""

from __future__ import annotations

from pathlib import Path

from mdrlbt.dsl.convert import write_document
from mdrlbt.dsl.loader import load_document
from mdrlbt.dsl.model import END_COMMENTS, TreeDocument

COMMENTED = """\
# A tree with comments
mdrlbt: 1
name: commented  # the name
brains:
  # the navigator
  navigator: {algorithm: ppo}
root:
  Sequence:   # main sequence
    children:
      # first a script
      - Script: {code: "x := '# not a comment'"}
      - Inverter:
          child: AlwaysFailure  # never succeeds
subtrees:
  Other:  # another tree
    AlwaysSuccess
# the end
"""


def node_comments(doc: TreeDocument) -> list[tuple[str, list[str]]]:
    found = []
    for tree in doc.trees.values():
        stack = [tree]
        while stack:
            node = stack.pop()
            found.append((node.kind, node.comments))
            stack.extend(reversed(node.children))
    return found


def load(tmp_path: Path, name: str, text: str) -> TreeDocument:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return load_document(str(path))


def test_yaml_comments_are_attached_to_what_they_describe(tmp_path: Path) -> None:
    doc = load(tmp_path, "c.yaml", COMMENTED)
    assert doc.comments == {
        "mdrlbt": ["A tree with comments"],
        "name": ["the name"],
        END_COMMENTS: ["the end"],
    }
    assert doc.brains["navigator"].comments == ["the navigator"]
    assert node_comments(doc) == [
        ("Sequence", ["main sequence"]),
        ("Script", ["first a script"]),
        ("Inverter", []),
        ("AlwaysFailure", ["never succeeds"]),
        ("AlwaysSuccess", ["another tree"]),
    ]
    assert doc.root.children[0].attrs["code"].value == "x := '# not a comment'"


def test_yaml_xml_yaml_keeps_the_comments(tmp_path: Path) -> None:
    doc = load(tmp_path, "c.yaml", COMMENTED)
    via_xml = load(tmp_path, "c.xml", write_document(doc, "xml"))
    back = load(tmp_path, "back.yaml", write_document(via_xml, "yaml"))
    assert node_comments(back) == node_comments(doc)
    assert back.brains["navigator"].comments == ["the navigator"]
    assert back.comments == {
        "mdrlbt": ["A tree with comments", "the name"],
        END_COMMENTS: ["the end"],
    }


def test_comments_are_written_before_their_node_in_yaml(tmp_path: Path) -> None:
    lines = write_document(load(tmp_path, "c.yaml", COMMENTED), "yaml").splitlines()
    start = lines.index("root:")
    assert lines[start : start + 9] == [
        "root:",
        "  # main sequence",
        "  Sequence:",
        "    children:",
        "      # first a script",
        "      - Script: {code: \"x := '# not a comment'\"}",
        "      - Inverter:",
        "          child:",
        "            # never succeeds",
    ]


def test_xml_comments_are_read_and_written(tmp_path: Path) -> None:
    text = (
        '<root BTCPP_format="4">\n  <BehaviorTree ID="main">\n    <Sequence>\n'
        "      <!-- first -->\n      <AlwaysSuccess/>\n      <!-- a - b -->\n"
        "      <AlwaysFailure/>\n      <!-- last\n           two lines -->\n"
        "    </Sequence>\n  </BehaviorTree>\n</root>\n"
    )
    doc = load(tmp_path, "c.xml", text)
    assert node_comments(doc) == [
        ("Sequence", []),
        ("AlwaysSuccess", ["first"]),
        ("AlwaysFailure", ["a - b"]),
    ]
    assert doc.root.children[1].after_comments == ["last", "two lines"]
    doc.root.children[1].comments = ["a -- b-"]
    assert "      <!-- a - - b- -->" in write_document(doc, "xml").splitlines()


def test_comments_are_not_part_of_the_document_identity(tmp_path: Path) -> None:
    from mdrlbt.dsl.model import same_document

    plain = load(tmp_path, "p.yaml", "root:\n  AlwaysSuccess\n")
    commented = load(tmp_path, "q.yaml", "# why\nroot:\n  AlwaysSuccess  # always\n")
    assert same_document(plain, commented)
