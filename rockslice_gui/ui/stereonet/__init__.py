"""The stereonet: the net widget, its layers (Markland's test) and the panel that wires it to the session.

Imports core, viz and the rooms of ``ui`` below it (docs/architecture.md); re-exports nothing."""
