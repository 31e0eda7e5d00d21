"""The solvers, one module per method family, behind one contract (`backpack.solvers.problem`).

`METHODS` maps a method name to ``solve(problem, t, u0, v0, keep)``; each
solver checks itself whether it accepts the problem.

* ``"rk4"`` -- `rk4`: the paper's fixed-step RK4 (step map for linear designs,
  stage by stage for cubic ones), checked against its stability limit.
* ``"analytic"``, ``"exact"`` -- `analytic`: closed forms for a sum of
  sinusoids and for the exact square wave.
* ``"scipy"`` -- `dop853`: scipy's DOP853 at rtol 1e-10, atol 1e-12.
"""
from . import analytic, dop853, rk4

#: method name -> solve(problem, t, u0, v0, keep) -> (u, v)
METHODS = {
    "rk4": rk4.solve,
    "analytic": analytic.solve,
    "exact": analytic.solve_exact,
    "scipy": dop853.solve,
}
