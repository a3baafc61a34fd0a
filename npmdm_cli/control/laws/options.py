"""Per-controller options every law's config shares: feed-forward offset, anti-windup, observer.

Mixins of :class:`npmdm_cli.control.laws.base.LawConfig` (and, for
``controller_defaults.<preset>``, :class:`ControllerDefaults`), so that the control layer
defines its own configuration and the config layer only assembles it. Keys (all
optional)::

    controllers:
      - preset: dfmrac
        feedforward_offset: [dp, dv, da]     # added to K~_f of Eq. (31) only
      - preset: of_dfmrac                    # the observer on by default
        observer: {v: 0.5, q0: [0, 0, 1.0e-4], r0: [1.0e-10, 1.0e-10]}
      - {preset: new_mrac, name: new_mrac_obs, observer: {}}
      - {preset: pi_sfc, anti_windup: {kind: back_calculation, gain: 0.5}}
    controller_defaults: {<preset>: {feedforward_offset: [dp, dv, da], anti_windup: {...}}}

``observer: {kind: none}`` turns the observer off again (the differentiator of Eq. 4 and
``x_m``). Numba- and scipy-free: only pydantic; the observer design itself runs in
:mod:`npmdm_cli.control.observer`.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, field_validator

from npmdm_cli.control.anti_windup import ANTI_WINDUP_KINDS
from npmdm_cli.models.parameters import Strict

__all__ = [
    "OBSERVER_PRESETS",
    "AntiWindup",
    "ControllerDefaults",
    "ControllerExtensions",
    "ControllerObserver",
    "FeedforwardOffset",
    "ObserverConfig",
    "resolved_anti_windup",
    "resolved_feedforward_offset",
]

# feed-forward offset
FeedforwardOffset = tuple[float, float, float]


def _offset_from_mapping(value: object) -> object:
    """``{"1": 280}`` (what a dotted path ``...feedforward_offset.1`` builds) -> (0, 280, 0)."""
    if not isinstance(value, dict):
        return value
    out = [0.0, 0.0, 0.0]
    for key, v in value.items():
        idx = int(key) if isinstance(key, int) or str(key).isdigit() else -1
        if not 0 <= idx <= 2:
            raise ValueError(f"index {key!r}: feedforward_offset has entries 0, 1, 2")
        if isinstance(v, (bool, str)) or not isinstance(v, (int, float)):
            raise ValueError(f"entry {key}: expected a number, got {v!r}")
        out[idx] = float(v)
    return tuple(out)


# anti-windup of the nominal integrator
AntiWindupKind = Literal[tuple(ANTI_WINDUP_KINDS)]  # type: ignore[valid-type]


class AntiWindup(Strict):
    """Anti-windup of the nominal integrator ``x_I`` (Eq. 8); not in the thesis.

    ``kind: none`` is the thesis's ``x_I[k+1] = x_I[k] + Ts e_k``; ``clamp`` holds ``x_I``
    while the limits clip ``u`` and ``e`` drives it further past them; ``back_calculation``
    adds ``Ts k_aw (u - u_c)`` with ``k_aw = gain / (Ts k_I)`` (``u_c`` the commanded
    control, ``gain`` the share of the clipped excess taken back per sample). The equations:
    :mod:`npmdm_cli.control.anti_windup`.
    """

    kind: AntiWindupKind = Field("none", description="none (the thesis), clamp, back_calculation")
    gain: float = Field(
        1.0, gt=0, le=2, description="back_calculation: share of the clipped excess per sample"
    )


def resolved_anti_windup(
    preset: str, own: AntiWindup | None, defaults: dict[str, ControllerDefaults]
) -> AntiWindup:
    """The controller's own anti-windup, else its preset's ``controller_defaults``, else none."""
    if own is not None:
        return own
    entry = defaults.get(preset)
    if entry is not None and entry.anti_windup is not None:
        return entry.anti_windup
    return AntiWindup()


class ControllerExtensions(Strict):
    """Per-controller options; mixed into ``LawConfig``.

    ``feedforward_offset = [dp, dv, da]`` is added to K~_f of Eq. (31) in the control law
    only, **not** to the reference model's B_mf, so the controller's feed-forward and its
    reference model disagree. This is not physics: it tests the hypothesis that the
    machine's implementation differs from Eq. (31). A velocity offset dv leaves the
    integrator to supply ``dv r_dot``, so ``e ~ (dv / k_I) r_ddot``: dv = 280 u s/m gives
    the PI-SFC's c = 1.4e-4 s^2 of Tables 5/9 within 3-7 % with |u| <= 0.18; a position
    offset dp = -c/g = -42.7 u/m (the spring term of Eq. 26 left out) gives DFMRAC's
    ``e ~ 2e-5 s r_dot`` of Table 9 within 4 %. Without feed-forward (``feedforward: false``, Eq. 12) it has no
    effect. Default: none.
    """

    feedforward_offset: FeedforwardOffset | None = Field(
        None, description="[dp, dv, da] added to K~_f (Eq. 31), not to B_mf; not physics"
    )
    anti_windup: AntiWindup | None = Field(
        None, description="of the nominal integrator x_I (AntiWindup); default none"
    )

    @field_validator("feedforward_offset", mode="before")
    @classmethod
    def _indexed(cls, v: object) -> object:
        return _offset_from_mapping(v)


class ControllerDefaults(Strict):
    """Defaults for every controller of one preset (``controller_defaults.<preset>``).

    ``gain_scale``, ``initial_weights``, ``k_atg``, ``feedforward`` and
    ``integral_gain_scale`` are implementation hypotheses for a machine model, not thesis
    settings: the adaptive gains the machine ran may differ from Table 12 by one factor per
    law, its weights may not have started from zero (Figure 30 shows weights of about 1e-6 at
    the start of a run), the atan sign of its friction features (Section 1.4.2) had a
    steepness the thesis does not give, and its baseline may be the implementation of the
    earlier thesis [19] (Section 2.4: "implemented in a similar approach in [19]"): without
    the feed-forward of Eq. (31), ``u_n = -K~ x~ + k_p r`` (Eq. 12), and with an integral gain
    of its own, ``k~_I`` of Eq. (17) times ``integral_gain_scale`` in the control law only (the
    reference model keeps the design's). Defaults: none (Table 12, zero weights, the
    controller's or the plant's ``k_atg``, the experiment's ``feedforward``, the design's
    ``k~_I``).
    """

    feedforward_offset: FeedforwardOffset | None = None
    anti_windup: AntiWindup | None = Field(
        None, description="of every controller of the preset unless it has its own"
    )
    gain_scale: float | None = Field(
        None, gt=0, le=1e6, description="every adaptation gain of the preset times this"
    )
    initial_weights: list[float] | None = Field(
        None, description="initial weights of every controller of the preset (one per feature)"
    )
    k_atg: float | None = Field(
        None, gt=0, le=1e9, description="atan sign steepness of the preset's friction features"
    )
    feedforward: bool | None = Field(
        None, description="false: the preset's control law uses Eq. (12)'s k_p r, not K~_f"
    )
    integral_gain_scale: float | None = Field(
        None, gt=0, le=1e3, description="the preset's k~_I (Eq. 17) times this, control law only"
    )

    @field_validator("feedforward_offset", mode="before")
    @classmethod
    def _indexed(cls, v: object) -> object:
        return _offset_from_mapping(v)


def resolved_feedforward_offset(
    preset: str,
    own: FeedforwardOffset | None,
    defaults: dict[str, ControllerDefaults],
) -> FeedforwardOffset | None:
    """The controller's own offset, else its preset's ``controller_defaults`` entry."""
    if own is not None:
        return own
    entry = defaults.get(preset)
    return entry.feedforward_offset if entry is not None else None


def resolved_law_defaults(
    preset: str, defaults: dict[str, ControllerDefaults]
) -> tuple[float, list[float] | None]:
    """``(gain_scale, initial_weights)`` of a preset's ``controller_defaults`` (1, None)."""
    entry = defaults.get(preset)
    if entry is None:
        return 1.0, None
    return (entry.gain_scale or 1.0), entry.initial_weights


# observer (output feedback)
NonNegative = Annotated[float, Field(ge=0, le=1e12)]
Positive = Annotated[float, Field(gt=0, le=1e12)]

#: Presets whose controllers run with the observer unless ``observer.kind`` says ``none``.
OBSERVER_PRESETS = frozenset({"of_dfmrac", "of_mrac"})

# Defaults (control.observer documents and tests them; kept here so the config stays
# scipy-free; tests/unit/control/test_observer.py checks they agree).
DEFAULT_V = 0.5
DEFAULT_Q0 = (0.0, 0.0, 1.0e-4)
DEFAULT_R0 = (1.0e-10, 1.0e-10)
DEFAULT_FEEDBACK = "measured"


class ObserverConfig(Strict):
    """Riccati parameters of the observer (Lavretsky 2012; Lavretsky & Wise 2013, Ch. 14)."""

    kind: Literal["riccati", "none"] = Field(
        "riccati", description="riccati: the observer-based reference model; none: Eq. (4)"
    )
    feedback: Literal["estimate", "measured"] = Field(
        DEFAULT_FEEDBACK,
        description="the nominal control on x^ (estimate, Lavretsky) or on [y, x^_2, x_I] "
        "(measured: the observer replaces only the velocity of Eq. 4)",
    )
    v: Positive = Field(
        DEFAULT_V, description="LTR parameter v > 0 of Q_v = Q_0 + (v+1)/v B B^T, R_v"
    )
    q0: list[NonNegative] = Field(
        list(DEFAULT_Q0), min_length=3, max_length=3, description="Q_0 diagonal (x1, x2, x_I)"
    )
    r0: list[Positive] = Field(
        list(DEFAULT_R0), min_length=2, max_length=2, description="R_0 diagonal (y, x_I)"
    )


class ControllerObserver(Strict):
    """Mixin of a controller's config: the optional ``observer`` key."""

    observer: ObserverConfig | None = Field(
        None, description="output feedback: observer-based reference model (control.observer)"
    )

    def observer_settings(self) -> ObserverConfig | None:
        """The observer this controller runs with, or None (Eq. 4 and ``x_m``)."""
        obs = self.observer
        if obs is None and getattr(self, "preset", None) in OBSERVER_PRESETS:
            obs = ObserverConfig()
        return obs if obs is not None and obs.kind != "none" else None
