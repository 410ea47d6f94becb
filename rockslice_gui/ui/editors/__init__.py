"""The tables and editors: the joint-sets and joints tables, their in-place editors, and the slicing toolbar.

Imports core, viz and the rooms of ``ui`` below it (docs/architecture.md); re-exports nothing."""
