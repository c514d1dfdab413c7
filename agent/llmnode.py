"""Moved to :mod:`agent.llm.node` (issue O: the LLMNode is part of the agent.llm node package);
this name is an alias of it for old imports."""
import sys

from agent.llm import node as _m

sys.modules[__name__] = _m
