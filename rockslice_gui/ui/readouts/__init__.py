"""What the window reads out: the picked block, the LP inspector, the status bar's account of the slicing.

Imports core, viz and the rooms of ``ui`` below it (docs/architecture.md); re-exports nothing."""
