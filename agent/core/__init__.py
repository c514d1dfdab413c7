"""The bottom layer every package stands on: bus, message types, node base, topic table,
payload types and geometry (issue O). It imports nothing of nacbot above it."""
