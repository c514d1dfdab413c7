"""Grounding words to object ids: synonyms, attributes, relations, ordinals, rooms, asking back."""
from __future__ import annotations

from agent.llm import parse
from agent.llm.bench import load_worlds
from agent.llm.grounding import Grounder, question
from agent.llm.backends import make_backend
from agent.llm.config import LlmConfig

W = load_worlds()
_rules = make_backend("rules", LlmConfig())
G = Grounder(LlmConfig(), _rules.embedder)


def ground(text, world):
    w = W[world]
    return G.ground(parse(text)["target"], w["objects"], tuple(w["start"]))


def test_embedding_maps_unknown_word_to_category():
    labels = {"sofa", "table", "chair", "box", "door"}
    assert G.labels_for("couch", labels) == ["sofa"]
    assert G.labels_for("armchair", labels) == ["chair"]  # not in the lexicon: MiniLM similarity
    assert G.labels_for("unicorn", labels) == [] and G.labels_for("piano", labels) == []
    assert G.labels_for("workbench", labels | {"bench"}) == ["bench"]  # a lab's bench, by its working name


def test_ordinals_left_to_right_and_from_right():
    assert ground("go to the second chair from the left", "office").object["id"] == "chair_3"
    assert ground("go to the first chair from the right", "office").object["id"] == "chair_2"
    assert ground("go to the closest chair", "office").object["id"] == "chair_1"


def test_relations_and_rooms():
    assert ground("go to the chair by the door", "office").object["id"] == "chair_2"
    assert ground("go to the box on the table", "office").object["id"] == "box_1"
    assert ground("go to the table in the living room", "apartment").object["id"] == "table_2"


def test_ambiguous_question_names_what_differs():
    g = ground("go to the table", "office")
    assert g.status == "ambiguous" and len(g.choices) == 2
    q = question("table", g.choices)
    assert q.startswith("Which table do you mean: the ") and " or the " in q
    assert "white" in q or "wooden" in q


def test_not_found_says_why():
    g = ground("go to the purple box", "demo")
    assert g.status == "none" and "purple" in g.reason
    g = ground("go to the fifth chair", "office")
    assert g.status == "none" and "3" in g.reason


def test_uncertain_object_is_flagged():
    objs = [dict(o, uncertain=True) if o["id"] == "box_red" else o for o in W["demo"]["objects"]]
    g = G.ground(parse("go to the red box")["target"], objs)
    assert g.status == "uncertain"


def test_a_word_that_is_itself_a_known_label_does_not_take_its_synonyms():
    """'the desk' with a desk and a table known is the desk, not "which one?" (desk ~ table)."""
    from agent.llm.config import LlmConfig
    from agent.llm.grounding import Grounder
    g = Grounder(LlmConfig(), None)
    objs = [{"id": "desk_1", "label": "desk", "position": [4, 4, 0.3]},
            {"id": "table_1", "label": "table", "position": [1, 1, 0.3]}]
    r = g.ground({"category": "desk", "attributes": []}, objs, (0.0, 0.0, 0.0))
    assert r.status == "found" and r.object["id"] == "desk_1"
    r = g.ground({"category": "couch", "attributes": []}, [{"id": "s", "label": "sofa", "position": [0, 0, 0]}])
    assert r.status == "found" and r.object["id"] == "s"   # synonyms still name what has no label of its own
    r = g.ground({"category": "desk", "attributes": []}, objs[1:])
    assert r.status == "none"                               # only a table seen: the desk is still to be found


def test_attribute_words_of_a_reading_match_an_entrys_other_spelling():
    """A learned or remote reading keeps the words said ("wood", "big", "metallic", "gray"): they match
    entries listed "wooden", the larger box, "metal", "grey" (the rules grammar spelled them one way)."""
    objs = [{"id": "door_1", "label": "door", "attributes": ["white"], "position": [0.0, 2.0, 1.0]},
            {"id": "door_3", "label": "door", "attributes": ["wooden", "brown"], "position": [3.0, 2.0, 1.0]},
            {"id": "box_1", "label": "box", "attributes": ["gray"], "position": [1.0, 0.0, 0.1],
             "size": [0.2, 0.2, 0.2]},
            {"id": "box_2", "label": "box", "attributes": ["metal"], "position": [2.0, 0.0, 0.3],
             "size": [0.6, 0.5, 0.6]}]
    said = {("door", ("wood",)): "door_3", ("box", ("big",)): "box_2", ("box", ("tiny",)): "box_1",
            ("box", ("metallic",)): "box_2", ("box", ("grey",)): "box_1", ("box", ("Gray",)): "box_1"}
    for (cat, attrs), want in said.items():
        g = G.ground({"category": cat, "attributes": list(attrs)}, objs, (0.0, 0.0, 0.0))
        assert g.status == "found" and g.object["id"] == want, (cat, attrs, g.status, g.reason)
    g = G.ground({"category": "door", "attributes": ["glass"]}, objs, (0.0, 0.0, 0.0))
    assert g.status == "none" and "glass" in g.reason
