"""The double pendulum's equilibria and modes as a SymPy user writes them:
sympy.physics.mechanics builds the Lagrangian and Lagrange's equations, its
Linearizer linearizes at each of the four equilibria (theta1, theta2 in
{0, pi}; gravity along +x as in derivations/double_pendulum.toml), and the
characteristic polynomial det(K - lam M) is factored and solved for the
frequencies squared, with a mode shape per root: what `pendula modes
derivations/double_pendulum.toml` computes. Prints the seconds in-process
(after the imports) and the number of roots found."""

import time

import sympy as sp
from sympy.physics.mechanics import (LagrangesMethod, Lagrangian, Particle, Point,
                                     ReferenceFrame, dynamicsymbols)

start = time.perf_counter()
q1, q2 = dynamicsymbols("theta1 theta2")
q1d, q2d = dynamicsymbols("theta1 theta2", 1)
q1dd, q2dd = dynamicsymbols("theta1 theta2", 2)
m1, m2, l1, l2, g = sp.symbols("m1 m2 l1 l2 g", positive=True)
frame = ReferenceFrame("N")
origin = Point("O")
origin.set_vel(frame, 0)
p1 = origin.locatenew("P1", l1 * sp.cos(q1) * frame.x + l1 * sp.sin(q1) * frame.y)
p2 = p1.locatenew("P2", l2 * sp.cos(q2) * frame.x + l2 * sp.sin(q2) * frame.y)
p1.set_vel(frame, p1.pos_from(origin).dt(frame))
p2.set_vel(frame, p2.pos_from(origin).dt(frame))
bob1, bob2 = Particle("bob1", p1, m1), Particle("bob2", p2, m2)
bob1.potential_energy = -m1 * g * p1.pos_from(origin).dot(frame.x)
bob2.potential_energy = -m2 * g * p2.pos_from(origin).dot(frame.x)
lagrange = LagrangesMethod(Lagrangian(frame, bob1, bob2), [q1, q2])
lagrange.form_lagranges_equations()
linearizer = lagrange.to_linearizer(q_ind=[q1, q2], qd_ind=[q1d, q2d])
lam = sp.symbols("lam")
roots = 0
for a, b in [(0, 0), (0, sp.pi), (sp.pi, 0), (sp.pi, sp.pi)]:
    op = {q1: a, q2: b, q1d: 0, q2d: 0, q1dd: 0, q2dd: 0}
    mass, forcing, _ = linearizer.linearize(op_point=op)
    # M [q, q_t]' = A [q, q_t]: the lower blocks are M_q and -K
    mq = sp.simplify(mass[2:, 2:])
    stiffness = sp.simplify(-forcing[2:, :2])
    polynomial = sp.factor((stiffness - lam * mq).det())
    for root in sp.solve(polynomial, lam):
        shape = (stiffness - root * mq).nullspace(simplify=True)
        assert shape, root
        roots += 1
print(f"{time.perf_counter() - start:.6f} {roots}")
