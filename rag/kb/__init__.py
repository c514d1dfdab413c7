"""Shipped docs corpus (markdown); a package only so that setuptools installs the .md files."""
