"""General-knowledge pages of the docs corpus."""
