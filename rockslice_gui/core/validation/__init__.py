"""How input is checked and refused: the one error a user's input raises (``errors.InputError``,
naming file, field and value), the limits a file is held to (``limits``) and the field readers
that check parsed JSON (``validate``).

The bottom room: it imports nothing else in ``core``.
"""
