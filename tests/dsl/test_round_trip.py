"""Conversion is lossless: every tree file in trees/ and random documents survive
YAML <-> XML round trips (``same_document``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mdrlbt.dsl.convert import write_document
from mdrlbt.dsl.diagnostics import SourcePos
from mdrlbt.dsl.loader import has_errors, read_document
from mdrlbt.dsl.model import Attribute, BrainDoc, NodeDoc, TreeDocument, same_document
from mdrlbt.dsl.node_models import CATEGORIES, DIRECTIONS
from mdrlbt.dsl.source import SourceText
from mdrlbt.dsl.xml_loader import load_xml
from mdrlbt.dsl.yaml_loader import load_yaml

# -- random documents, within what both formats can hold ------------------------------
HERE = SourcePos("generated", 1, 1)
WRAPPERS = {"Action", "Condition", "Control", "Decorator"}

names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_.\-]{0,7}", fullmatch=True).filter(
    lambda n: n not in WRAPPERS
)
# Text XML 1.0 can hold: no surrogates, no C0 controls but tab, line feed, carriage return.
texts = st.text(
    alphabet=st.characters(
        blacklist_categories=("Cs",),
        blacklist_characters="".join(chr(c) for c in range(32) if c not in (9, 10, 13))
        + "\ufffe\uffff",
    ),
    max_size=12,
)
scalars = st.none() | st.booleans() | st.integers() | st.floats() | texts
plain_data = st.recursive(
    scalars,
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(names, inner, max_size=3),
    max_leaves=8,
)


def _node(children: list[NodeDoc], kind: str, attrs: dict[str, str]) -> NodeDoc:
    return NodeDoc(
        kind=kind,
        pos=HERE,
        attrs={k: Attribute(v, HERE) for k, v in attrs.items()},
        children=children,
    )


leaves = st.builds(lambda k, a: _node([], k, a), names, st.dictionaries(names, texts, max_size=3))
nodes = st.recursive(
    leaves,
    lambda inner: st.builds(
        _node,
        st.lists(inner, min_size=1, max_size=3),
        names | st.sampled_from(["Inverter", "RetryUntilSuccessful", "Sequence"]),
        st.dictionaries(names, texts, max_size=2),
    ),
    max_leaves=10,
)


@st.composite
def brains(draw: st.DrawFn) -> dict[str, BrainDoc]:
    found: dict[str, BrainDoc] = {}
    for name in draw(st.lists(names, max_size=2, unique=True)):
        settings: dict[str, Any] = draw(
            st.dictionaries(
                names.filter(lambda n: n not in ("ID", "observations")), plain_data, max_size=4
            )
        )
        if draw(st.booleans()):
            settings["observations"] = draw(st.lists(plain_data, max_size=3))
        found[name] = BrainDoc(name=name, pos=HERE, settings=settings)
    return found


descriptions = texts.filter(lambda t: t != "" and t == t.strip())


@st.composite
def port_specs(draw: st.DrawFn) -> dict[str, str]:
    spec = {"direction": draw(st.sampled_from(DIRECTIONS))}
    for key, values in (("type", texts), ("default", texts), ("description", descriptions)):
        if draw(st.booleans()):
            spec[key] = draw(values)
    return spec


@st.composite
def model_entries(draw: st.DrawFn) -> dict[str, Any]:
    entry: dict[str, Any] = {"category": draw(st.sampled_from(CATEGORIES))}
    if draw(st.booleans()):
        entry["ports"] = draw(st.dictionaries(names, port_specs(), min_size=1, max_size=3))
    if draw(st.booleans()):
        other_names = names.filter(lambda n: n != "ID")
        entry["attributes"] = draw(st.dictionaries(other_names, texts, min_size=1, max_size=3))
    return entry


node_models = st.dictionaries(names, model_entries(), max_size=3)


@st.composite
def documents(draw: st.DrawFn) -> TreeDocument:
    tree_ids = draw(st.lists(names, min_size=1, max_size=3, unique=True))
    doc = TreeDocument(
        path="generated",
        pos=HERE,
        name=draw(st.none() | texts),
        scenario=draw(st.none() | texts),
        main_tree=tree_ids[0],
        brains=draw(brains()),
        trees={tree_id: draw(nodes) for tree_id in tree_ids},
        node_models=draw(node_models),
    )
    return doc


TREES = Path(__file__).resolve().parents[2] / "trees"
TREE_FILES = sorted(
    p for p in TREES.rglob("*") if p.suffix.lower() in (".yaml", ".yml", ".xml") and p.is_file()
)


def reread(doc: TreeDocument, fmt: str) -> TreeDocument:
    text = write_document(doc, fmt)
    source = SourceText(f"converted.{fmt}", text)
    again, diagnostics = load_yaml(source) if fmt == "yaml" else load_xml(source)
    assert [str(d) for d in diagnostics] == [], text
    assert again is not None
    return again


def test_there_are_tree_files_to_convert() -> None:
    assert TREE_FILES, f"no tree files under {TREES}"


@pytest.mark.parametrize("path", TREE_FILES, ids=lambda p: str(p.relative_to(TREES)))
def test_every_tree_file_round_trips_through_both_formats(path: Path) -> None:
    doc, diagnostics = read_document(str(path))
    assert not has_errors(diagnostics), [str(d) for d in diagnostics]
    as_yaml = reread(doc, "yaml")
    as_xml = reread(doc, "xml")
    assert same_document(doc, as_yaml)
    assert same_document(doc, as_xml)
    assert same_document(doc, reread(as_yaml, "xml"))
    assert same_document(doc, reread(as_xml, "yaml"))


def test_multi_file_xml_becomes_one_yaml_file_with_subtrees() -> None:
    doc, _ = read_document(str(TREES / "examples" / "multi_file" / "main.xml"))
    text = write_document(doc, "yaml")
    assert "subtrees:\n  Rescue:\n    Learn:" in text
    assert same_document(doc, reread(doc, "yaml"))


def test_yaml_writer_output_is_stable() -> None:
    doc, _ = read_document(str(TREES / "examples" / "option_sac.yaml"))
    once = write_document(doc, "yaml")
    assert write_document(reread(doc, "yaml"), "yaml") == once


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(documents())
def test_random_documents_survive_yaml_and_xml_round_trips(doc: TreeDocument) -> None:
    assert same_document(doc, reread(doc, "yaml"))
    assert same_document(doc, reread(doc, "xml"))
    assert same_document(doc, reread(reread(doc, "xml"), "yaml"))
