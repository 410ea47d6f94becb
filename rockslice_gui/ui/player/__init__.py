"""The step player and the step bar under the views: which step is shown, playing and animating it.

Imports core, viz and the rooms of ``ui`` below it (docs/architecture.md); re-exports nothing."""
