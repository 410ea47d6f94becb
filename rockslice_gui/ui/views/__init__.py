"""The block views: the 2-D section and the 3-D view, their toolbar, shared options and exports.

Imports core, viz and the rooms of ``ui`` below it (docs/architecture.md); re-exports nothing."""
