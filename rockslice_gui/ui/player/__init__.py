"""The step player and the step bar under the views: which step is shown, playing and animating it;
and the label every room's readouts use so that a long text never widens its panel (``fitted``).

Imports core, viz and the rooms of ``ui`` below it (docs/architecture.md); re-exports nothing."""
