"""Compiled passes of the reachability-analysis TOPP solver, and their plain-Python reference.

The discretised problem (Pham & Pham, IEEE T-RO 2018, eqs. 6-9) lives on a grid
``s_0 < ... < s_N``. The state at grid point ``i`` is ``x_i = ṡ²(s_i)`` and the control on
interval ``i`` is the constant path acceleration ``u_i = s̈``, so ``x_{i+1} = x_i + 2 Δ_i u_i``
(eq. 4). Each stage ``i`` carries constraint rows in the two unknowns ``(u_i, x_i)``:

* linear rows ``α u + β x ≤ γ`` stored as ``lin[i, r] = (α, β, γ)``;
* ellipse rows ``‖P u + Q x‖ ≤ A`` stored by their Gram entries
  ``ell[i, r] = (P·P, P·Q, Q·Q, A²)`` (an exact second-order-cone constraint in 2-D).

For a fixed ``x`` every row bounds ``u`` to an interval, so the stage's feasible ``u`` are
``[L(x), U(x)]`` with ``L`` convex and ``U`` concave in ``x``; the feasible ``x`` of a stage are
where the concave function ``g(x) = U(x) - L(x)`` is non-negative, an interval. The kernel
finds its ends exactly by Newton's method on ``g`` started from the outside of the interval:
for a concave function the tangent overestimates, so the iterates never cross the end they
approach and converge monotonically (finitely on piecewise-linear ``g``, quadratically on the
smooth ellipse parts). A bracketing search is the fallback when Newton stalls (an infinite slope
at the tip of an ellipse). This is the per-stage 2-variable problem solved exactly, without a
generic LP library.

Passes:

* backward (eq. 9, controllable sets): ``K_N = {x_N}``;
  ``K_i = {x : ∃u, rows_i(u, x) and x + 2 Δ_i u ∈ K_{i+1}}``;
* forward (greedy, eq. 10): ``x_0`` given; ``u_i`` is the largest admissible ``u`` with
  ``x_i + 2 Δ_i u ∈ K_{i+1}``.

:func:`reach_backward` and :func:`reach_forward` are compiled with Numba; ``*_reference`` are
independent plain-Python implementations (bracketing searches instead of Newton) that the tests
compare against.

The kernels are split by concern, each NumPy twin next to its kernel with the suffix
``_reference``: :mod:`~armtraj.timing._topp_passes` (the passes, the stage rows, the reference
passes), :mod:`~armtraj.timing._topp_rows` (constraint rows and speed-bound pre-tightening),
:mod:`~armtraj.timing._topp_dense` (the dense check), :mod:`~armtraj.timing._topp_grid` (grid,
sample layout, grid times). This module re-exports them: ``from armtraj.timing import
_topp_kernels as K`` is how the solver and the tests reach them.

Numba's on-disk cache keys each kernel on its own file: a kernel that calls one in another
file is not recompiled when only the callee's file changes. Keep a kernel and the compiled
helpers it calls in one file (the modules above are cut that way).
"""

from __future__ import annotations

from armtraj.timing._topp_dense import between_bound, dense_check_simple
from armtraj.timing._topp_grid import merge_grid, point_layout, scaling_times
from armtraj.timing._topp_passes import (
    STAGE_BLOCK,
    STATUS_EMPTY,
    STATUS_OK,
    STATUS_START,
    reach_backward,
    reach_backward_grid,
    reach_backward_reference,
    reach_backward_update,
    reach_backward_update_grid,
    reach_forward,
    reach_forward_grid,
    reach_forward_reference,
    stage_bounds_reference,
    stage_rows,
    stage_ubounds,
)
from armtraj.timing._topp_rows import (
    SPEED_JOINT,
    SPEED_TOOL,
    acceleration_rows,
    speed_curvature_reference,
    speed_rows,
    velocity_rows,
)

__all__ = [
    "SPEED_JOINT",
    "SPEED_TOOL",
    "STAGE_BLOCK",
    "STATUS_EMPTY",
    "STATUS_OK",
    "STATUS_START",
    "acceleration_rows",
    "between_bound",
    "dense_check_simple",
    "merge_grid",
    "point_layout",
    "reach_backward",
    "reach_backward_grid",
    "reach_backward_reference",
    "reach_backward_update",
    "reach_backward_update_grid",
    "reach_forward",
    "reach_forward_grid",
    "reach_forward_reference",
    "scaling_times",
    "speed_curvature_reference",
    "speed_rows",
    "stage_bounds_reference",
    "stage_rows",
    "stage_ubounds",
    "velocity_rows",
]
