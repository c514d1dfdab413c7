"""Training-data tools above the node packages (they use `sim` to render what the node packages learn from)."""
