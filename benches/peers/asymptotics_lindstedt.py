"""Lindstedt-Poincare with the `asymptotics` package (PyPI, on SymPy), on the
equations of benches/lindstedt.rs: the free pendulum q'' + q = q^3/(6 mu^2) -
q^5/(120 mu^4) + ... and the Duffing oscillator q'' + q = -b q^3/mu^2, each
with q(0) = A, q'(0) = 0. With u = q/A and eps = A^2/mu^2 (b A^2/mu^2) the
order N in 1/mu is order N/2 in eps.

    python3 asymptotics_lindstedt.py pendulum|duffing N    prints: seconds omega_N-coefficient
"""
import sys
import time
from fractions import Fraction
from math import factorial

from asymptotics import ODE


def equation(name, order):
    if name == "duffing":
        return "u'' + u + eps*u**3"
    # sin's Taylor series through the order needed: -mu sin(q/mu) = -q + q^3/(6 mu^2) - ...
    terms = ["u''", "u"]
    for j in range(1, order + 1):
        sign = "-" if j % 2 == 1 else "+"
        terms.append(f"{sign} eps**{j}*u**{2 * j + 1}/{factorial(2 * j + 1)}")
    return " + ".join(terms).replace("+ -", "- ")


def main():
    name, n = sys.argv[1], int(sys.argv[2])
    order = n // 2
    start = time.perf_counter()
    ode = ODE(equation(name, order), dependent="u", small_param="eps",
              independent="t", conditions=["u(0) = 1", "u'(0) = 0"])
    sol = ode.expand_lindstedt(order=order)
    seconds = time.perf_counter() - start
    eps = sol.small_param
    top = sol.omega_expansion.expand().coeff(eps, order)
    print(seconds, Fraction(str(top)))


if __name__ == "__main__":
    main()
