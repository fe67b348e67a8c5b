"""The exceptions of swarmstab, in the lowest layer so that every layer can raise them.

* :class:`InputError`: bad user input. The message names the field and the offending value;
  the CLI turns it into one error line and exit status 2.
* :class:`CheckFailedError`: an internal consistency check failed (a derived identity that no
  longer holds, a closed form that disagrees with a numeric cross-check). It is a bug or a
  numerical limit, never the user's fault; the CLI reports it in one line with exit status 3.

Both derive from :class:`SwarmstabError`.
"""

from __future__ import annotations


class SwarmstabError(Exception):
    """Base class of the errors swarmstab raises on purpose."""


class InputError(SwarmstabError, ValueError):
    """Bad input: the message names the field and the offending value."""


class CheckFailedError(SwarmstabError, RuntimeError):
    """An internal check failed; the message says which check and by how much."""


__all__ = ["CheckFailedError", "InputError", "SwarmstabError"]
