"""The state-space system: coupling parts, the Lur'e nonlinearity, indexing and broadcasting, the periodic state."""
import numpy as np
import pytest

from backpack import CubicSuspension, SlackSuspension, Suspension, Walker
from backpack.core.system import LinearSystem, interconnect, periodic_state


def integrator(state, output):
    # x' = u, y = x: one state, one input, one output
    return LinearSystem(np.zeros((1, 1)), np.ones((1, 1)), np.ones((1, 1)), np.zeros((1, 1)), states=(state,),
                        outputs=(output,), inputs=("u",))


def test_two_integrators_in_a_loop_are_a_harmonic_oscillator():
    # x1' = -x2 + w, x2' = x1: the textbook loop of two integrators, A = [[0, -1], [1, 0]], B = [1, 0]
    s = interconnect({"a": integrator("x1", "y1"), "b": integrator("x2", "y2")},
                     connections={("a", "u"): [(-1.0, "b", "y2")], ("b", "u"): [(1.0, "a", "y1")]},
                     inputs={"w": [(1.0, "a", "u")]}, outputs={"x2": [(1.0, "b", "y2")], "w": [(2.0, None, "w")]})
    np.testing.assert_array_equal(s.A, [[0.0, -1.0], [1.0, 0.0]])
    np.testing.assert_array_equal(s.B, [[1.0], [0.0]])
    np.testing.assert_array_equal(s.C, [[0.0, 1.0], [0.0, 0.0]])
    np.testing.assert_array_equal(s.D, [[0.0], [2.0]])
    assert s.states == ("x1", "x2") and s.inputs == ("w",) and s.outputs == ("x2", "w")


def test_an_algebraic_loop_through_a_feedthrough_is_solved_exactly():
    # y = x + d u with u = -y + w: u = (w - x) / (1 + d), so x' = -(x - w) / (1 + d)
    d = 0.5
    part = LinearSystem(np.zeros((1, 1)), np.ones((1, 1)), np.ones((1, 1)), np.full((1, 1), d), states=("x",),
                        outputs=("y",), inputs=("u",))
    s = interconnect({"p": part}, connections={("p", "u"): [(-1.0, "p", "y")]}, inputs={"w": [(1.0, "p", "u")]},
                     outputs={"y": [(1.0, "p", "y")]})
    np.testing.assert_allclose(s.A, [[-1.0 / (1 + d)]], rtol=1e-15)
    np.testing.assert_allclose(s.B, [[1.0 / (1 + d)]], rtol=1e-15)
    # y = x + d (w - x) / (1 + d) = x / (1 + d) + d w / (1 + d)
    np.testing.assert_allclose(s.C, [[1.0 / (1 + d)]], rtol=1e-15)
    np.testing.assert_allclose(s.D, [[d / (1 + d)]], rtol=1e-15)


def test_coupling_refuses_unknown_names_and_a_constant_that_drives_an_input():
    pack = Suspension(5.0, 60.0, 900.0).system("trunk")
    body = Suspension(70.0, 900.0, 2e4).system("force")
    with pytest.raises(ValueError, match="the output .*'pull'"):
        interconnect({"body": body, "pack": pack}, {("body", "force"): [(1.0, "pack", "pull")]}, {}, {})
    with pytest.raises(ValueError, match="'tension' of 'pack' has a constant term"):
        interconnect({"body": body, "pack": pack}, {("body", "force"): [(1.0, "pack", "tension")]}, {}, {})


def test_the_walker_is_its_two_blocks_coupled():
    # the coupled matrices against the equations of motion written out (module notes of backpack.core.walker)
    M, cl, kl, m, c, k = 68.0, 50.0, 2.0e4, 5.0, np.array([20.0, 60.0]), np.array([600.0, 1500.0])
    s = Walker(M, cl, kl, m, c, k).system()
    both = 1.0 / m + 1.0 / M
    for i in range(2):
        A = [[0, 1, 0, 0], [-kl / M, -cl / M, k[i] / M, c[i] / M], [0, 0, 0, 1],
             [kl / M, cl / M, -k[i] * both, -c[i] * both]]
        np.testing.assert_allclose(s.A[i], A, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(s.B[..., 0], [[0, 1, 0, -1]] * 2, rtol=1e-15, atol=1e-15)
    row = s.outputs.index("leg_force")
    np.testing.assert_allclose(s.C[..., row, :], [[-kl, -cl, 0, 0]] * 2, rtol=1e-15)
    np.testing.assert_allclose(s.D[..., row, 0], M, rtol=1e-15)
    # the slack excess s: up on the pack, down on the body; it leaves the ground force alone
    g = Walker(M, cl, kl, m, c, k, slack=True).system().nonlinearity
    np.testing.assert_allclose(g.G[0, :, 0], [0.0, -1.0 / M, 0.0, both], rtol=1e-15, atol=1e-18)
    assert g.H[0, row, 0] == 0.0 and g.H[0, s.outputs.index("tension"), 0] == 1.0


def test_a_slack_linearisation_keeps_free_flight_at_zero():
    # a cord gone slack cancels the suspension's stiffness: its linearisation is free flight, not a tiny root
    s = SlackSuspension(5.0, 60.0, 900.0).system()
    free = s.nonlinearity.tangent(s.A * 0 + np.array([[0.0, 1.0], [-180.0, -12.0]]), (0.1, 1.0))
    np.testing.assert_array_equal(free, s.A)           # taut is the stiffer of the two
    walker = Walker(70.0, 900.0, 2.0e4, 5.0, 90.0, 1050.0, slack=True).system()
    lam = np.linalg.eigvals(walker.tangent((0.3, 4.0, 0.8, 5.5)))
    assert np.all(lam.real <= 0.0)


def test_systems_index_and_broadcast_like_their_grid():
    grid = SlackSuspension(5.0, np.array([20.0, 60.0])[:, None], np.array([600.0, 900.0, 1500.0]))
    s = grid.system()
    one = s[1, 2]
    assert one.shape == () and one.nonlinearity.params[0] == 1500.0
    np.testing.assert_array_equal(one.A, grid[1, 2].system().A)
    big = grid[0, 0].system().broadcast_to((4,))
    assert big.shape == (4,) and big.nonlinearity.G.shape == (4, 2, 1) and big.offset.shape == (4, 5)
    with pytest.raises(ValueError, match="does not broadcast"):
        s.broadcast_to((3,))
    with pytest.raises(IndexError, match="grid's axes"):
        s[0, 0, 0]


def test_periodic_state_checks_its_samples_against_its_times():
    system = Suspension(5.0, 60.0, 900.0).system("trunk")
    t = np.arange(0.0, 2.0, 0.02)
    with pytest.raises(ValueError, match=r"`w` must hold one sample per time of `t` \(100\), got 101"):
        periodic_state(system, t, np.zeros(101))
    with pytest.raises(TypeError, match="`system` must be a backpack LinearSystem"):
        periodic_state(Suspension(5.0, 60.0, 900.0), t, np.zeros(100))


@pytest.mark.parametrize("system", [
    Walker(70.0, 1500.0, 2e4, 5.0, np.array([10.0, 20.0, 30.0]), np.array([500.0, 900.0, 1200.0]),
           slack=True).system("walk"),
    SlackSuspension(5.0, np.array([10.0, 20.0]), np.array([300.0, 900.0]), law="geometric").system("trunk"),
    CubicSuspension(3.5, 2.0, np.array([5.0, 6.0]), k3=np.array([1.0, 2.0]), c3=0.5).system("force"),
], ids=["walker slack", "slack geometric", "cubic"])
def test_the_solvers_rate_function_is_the_rate_to_the_last_bit(system):
    # RK4's inner loop uses rate_function; the committed outputs were computed with rate: the two must agree exactly
    g, shape = system.nonlinearity, system.A.shape[:-2]
    rng = np.random.default_rng(3)
    x = tuple(rng.normal(scale=0.2, size=shape) for _ in range(system.n_states))
    for slow, fast in zip(g.rate(x), g.rate_function(len(shape))(x)):
        np.testing.assert_array_equal(np.broadcast_to(fast, shape), np.broadcast_to(slow, shape))
