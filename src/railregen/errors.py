"""Exceptions raised by railregen for bad input (shown to CLI users as one line)."""


class RailregenInputError(ValueError):
    """Invalid user input: the message names the field, the value and the allowed range."""
