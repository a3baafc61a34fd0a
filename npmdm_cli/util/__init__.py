"""Shared helpers below every other layer: the kernel-function registry and the memo, the
signal behind an interruption (and the checked ``.npz`` loading, on numpy).

Standard library only (:func:`~npmdm_cli.util.jit.compile_kernel_functions` imports numba
when the engine calls it), so that the models, the control laws and the configuration can
use them without an upward import.
"""
