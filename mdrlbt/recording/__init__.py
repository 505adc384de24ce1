"""Recorded episodes: the recording format and its reader, the recorder that fills one
during an evaluation, BehaviorTree.CPP traces (``.btlog``) and the HTML viewer."""
