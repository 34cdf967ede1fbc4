"""Generated blocks of the documentation: the text between a begin and an end marker line.

A block holds numbers made from a result file by a command (``python -m granflow claims-table --write``,
``python -m granflow.accuracy tables --write``), never typed by hand; the markers name the command.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["replace_block", "write_block"]


def replace_block(text: str, markers: tuple[str, str], block: str) -> str:
    """``text`` with what lies between the two ``markers`` replaced by ``block`` (one blank line each side).

    Raises
    ------
    ValueError
        If the markers are missing or out of order.
    """
    begin, end = markers
    start, stop = text.find(begin), text.find(end)
    if start < 0 or stop < start:
        raise ValueError(f"markers {begin!r} ... {end!r} not found in order")
    return text[: start + len(begin)] + "\n\n" + block.rstrip() + "\n\n" + text[stop:]


def write_block(path: str | Path, markers: tuple[str, str], block: str) -> None:
    """Rewrite the block of the file ``path`` (:func:`replace_block`; the error names the file)."""
    path = Path(path)
    try:
        path.write_text(replace_block(path.read_text(), markers, block))
    except ValueError as exc:
        raise ValueError(f"{exc} in {path}") from None
