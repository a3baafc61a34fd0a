"""Shared helpers below every other layer: the kernel-function registry and the memo.

Standard library only (numba is imported inside :func:`~npmdm_cli.util.jit.compile_kernel_functions`),
so the models, control laws and configuration can use them without an upward import.
"""
