"""Qt widgets of the window: joint tables, stereonet, 2-D and 3-D views, step player (PySide6)."""
