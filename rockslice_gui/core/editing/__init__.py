"""The open project document and its undoable edits: ``document`` (the project as the window
edits it, saved and reloaded), ``commands`` (a pure undo / redo stack) and ``edits`` (the edits
a table or a drag makes, each one command).

The top room of ``core``: it may import every room below.
"""
