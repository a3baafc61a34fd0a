"""No adaptation: the PI-SFC (with feed-forward) alone, Eq. (12) / Eq. (31).

``u_ad = 0``; the kernel skips the regressor, ``s`` and the reference model ``x_m``.
"""

from __future__ import annotations

from typing import Literal

from npmdm_cli.control.laws.base import LawConfig

NAME = "none"
CODE = 0
#: False: the law is compiled into every loop; True: the loop compiles it only for the runs
#: that use it (:mod:`npmdm_cli.engine.plan`)
ROBUST = False


class Config(LawConfig):
    """A controller without adaptive law (preset ``pi_sfc``, or any preset with ``law: none``)."""

    law: Literal["none"] = "none"
