"""Wording shared by the maps, the commands and the report."""


def plural(n: int, word: str) -> str:
    """'1 region', '2 regions' (regular plurals only)."""
    return f"{n} {word}" if n == 1 else f"{n} {word}s"
