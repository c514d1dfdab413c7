"""nacbot-nlu: the learned language parser (issue L).

One MiniLM encoder with an intent head and a word-tagging head (JointBERT-style),
trained here from a generated corpus (`nacbot train language`); `decode` turns
its intent and slot tags into a DESIGN §3 directive, with exact rules for
numbers, units, relation words and route plans.
"""
