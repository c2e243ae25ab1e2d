"""The one module that reaches below pymunk's Python API: its cffi bindings of Chipmunk.

The per-physics-step code (``Robot.pre_step``, ``World.step``, the tethers' updates) calls
Chipmunk's C functions on the C handles of pymunk's objects instead of pymunk's properties: a
property costs ~0.5-1 us (its ``__setattr__`` mixin, the ``Vec2d`` it builds), the bare C call
~0.1 us; the doubles read and written are the same, so the simulation is bit for bit the one of
the property API. pymunk keeps these handles and its step bookkeeping in underscore attributes;
this module is the only place that names them (pinned to pymunk>=7,<8), so a pymunk upgrade
touches one file. Everything here stays inside ``vortex_env.physics``.
"""

from __future__ import annotations

from operator import attrgetter

import pymunk
from pymunk._chipmunk_cffi import lib as cp  # pymunk's own C bindings (pymunk>=7,<8)

__all__ = ["body_handle", "constraint_handle", "cp", "space_handle", "space_needs_wrapper"]

#: the C handle (``cpBody*``) of a ``pymunk.Body``; a C-level getter, cheap in a loop
body_handle = attrgetter("_body")
#: the C handle (``cpConstraint*``) of a ``pymunk.Constraint``
constraint_handle = attrgetter("_constraint")
#: the C handle (``cpSpace*``) of a ``pymunk.Space``
space_handle = attrgetter("_space")


def space_needs_wrapper(space: pymunk.Space) -> bool:
    """True while ``space.step`` has pymunk-side work beyond ``cpSpaceStep``: a new body to
    check, removed shapes to keep alive for a step, deferred adds or removes, post-step
    callbacks, collision handlers (Python callbacks), threading."""
    return bool(space._bodies_to_check or space._removed_shapes or space._add_later
                or space._remove_later or space._post_step_callbacks or space._handlers
                or space.threaded)
