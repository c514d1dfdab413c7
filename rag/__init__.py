"""Retrieval and memory (issue F): FAISS store over docs, observations, tasks and conversation, with cited answers."""
from rag.config import RagConfig
from agent.core.embedder import Embedder, get_embedder
from rag.store import Hit, RagStore
from rag.answer import Answerer, build_prompt

__all__ = ["RagConfig", "Embedder", "get_embedder", "Hit", "RagStore", "Answerer", "build_prompt"]
