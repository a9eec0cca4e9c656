"""Closed-form answers of the two foreign test systems, and the tolerances a plain master
reaches on them.

1. Two masses and a spring: point_mass (mass.py, mass 1) + spring_mass (spring_mass.py,
   the spring and mass 2), connected

       point_mass.x      -> spring_mass.x1
       spring_mass.force -> point_mass.force

       m1 x1'' =  k (x2 - x1 - L)
       m2 x2'' = -k (x2 - x1 - L)

   Normal modes: the centre of mass moves uniformly and the extension r = x2 - x1 - L
   oscillates at w = sqrt(k (m1 + m2) / (m1 m2)):

       M = m1 + m2,  X(t) = X0 + V0 t,  X0 = (m1 x1(0) + m2 x2(0)) / M,  V0 = likewise
       r(t) = r0 cos(w t) + (r0' / w) sin(w t)
       x1(t) = X(t) - (m2 / M) (r(t) + L),   x2(t) = X(t) + (m1 / M) (r(t) + L)

   Defaults: m1 = 1 kg, m2 = 3 kg, k = 3 pi^2 N/m (so w = 2 pi rad/s, a period of 1 s),
   L = 0, x1(0) = 0, v1(0) = 0, x2(0) = 0.1 m, v2(0) = 0.2 m/s: X0 = 0.075 m,
   V0 = 0.15 m/s, r0 = 0.1 m, r0' = 0.2 m/s.

   Each FMU integrates its own ODE exactly for its input held over the step, so the error
   is the communication step's alone. MASS_SPRING_TOLERANCE[scheme][step] bounds
   max over the communication points of max(|x1 - x1_exact|, |x2 - x2_exact|), in m, over
   0..2 s, for a fixed-step master with
   - scheme "jacobi": at each communication point settle point_mass.x -> spring_mass.x1
     -> spring_mass.force -> point_mass.force (the order the dependencies allow), then
     step both FMUs over the same interval (what cosim and examples/fmpy_master.py do);
   - scheme "gauss-seidel": step point_mass, pass its new x to spring_mass, step
     spring_mass, pass the new force back.
   Measured with foreign_master.py (FMPy): jacobi 2.323e-3 m at 1e-3 s and 2.314e-4 m at
   1e-4 s; gauss-seidel 2.692e-3 and 2.684e-4 (the error is first order in the step: the
   spring force is held over each step). The bounds add a margin of about 1.3.

2. The algebraic loop: gain_a (y = a u + b0 + b1 t) and cubic_b (y = c u + d u^3 + e),
   connected gain_a.y -> cubic_b.u and cubic_b.y -> gain_a.u. At every time t the loop's
   solution y_a = gain_a.y solves

       y_a = a (c y_a + d y_a^3 + e) + b(t),  b(t) = b0 + b1 t

   that is the depressed cubic y^3 + p y + q = 0 with p = (a c - 1) / (a d),
   q = (a e + b(t)) / (a d), and y_b = cubic_b.y = (y_a - b(t)) / a. For a d < 0 and
   a c < 1 (the defaults), p > 0, so the discriminant (q/2)^2 + (p/3)^3 > 0 and Cardano's
   formula gives the one real root

       y_a = cbrt(-q/2 + sqrt((q/2)^2 + (p/3)^3)) + cbrt(-q/2 - sqrt((q/2)^2 + (p/3)^3)).

   Defaults a = 0.5, b0 = 0.5, b1 = 0.5 /s, c = 0.5, d = -0.1, e = 0.6: p = 15,
   q = -20 (0.3 + b(t)). At t = 0, y_a = y_b = 1 exactly (y^3 + 15 y - 16 = (y - 1)
   (y^2 + y + 16)); at t = 1 s, y_a = 1.505740300282212, y_b = 1.011480600564424; at
   t = 2 s, y_a = 1.924681098436366, y_b = 0.849362196872734. The loop's fixed-point map
   y -> a (c y + d y^3 + e) + b has slope a (c + 3 d y^2) = 0.25 - 0.15 y^2, between 0.25
   and -0.31 for |y| <= 1.93, so plain iteration converges too (at most 22 iterations per
   communication point to 1e-14 from the previous point's answer), and Newton in a few.
   LOOP_TOLERANCE bounds the difference from the closed form of a master that solves the
   loop to convergence at each communication point (both are exact to rounding: measured
   6.0e-15 for y_a and 2.6e-15 for y_b at a step of 1e-3 s over 0..2 s).

    python tests/python/foreign/analytical.py   prints the two closed forms at a few times
"""

import math

# --- 1. two masses and a spring -------------------------------------------------------

MASS_SPRING = {"m1": 1.0, "m2": 3.0, "k": 3.0 * math.pi ** 2, "L": 0.0,
               "x1_0": 0.0, "v1_0": 0.0, "x2_0": 0.1, "v2_0": 0.2}

# scheme -> communication step (s) -> bound on the max position error over 0..2 s (m),
# for the masters described above (measured: see the module's docstring).
MASS_SPRING_STOP = 2.0
MASS_SPRING_TOLERANCE = {
    "jacobi": {1e-3: 3e-3, 1e-4: 3e-4},
    "gauss-seidel": {1e-3: 3.5e-3, 1e-4: 3.5e-4},
}


def two_masses(t, m1=1.0, m2=3.0, k=3.0 * math.pi ** 2, L=0.0,
               x1_0=0.0, v1_0=0.0, x2_0=0.1, v2_0=0.2):
    """(x1, v1, x2, v2) at time t, exactly."""
    M = m1 + m2
    X0 = (m1 * x1_0 + m2 * x2_0) / M
    V0 = (m1 * v1_0 + m2 * v2_0) / M
    w = math.sqrt(k * M / (m1 * m2))
    r0 = x2_0 - x1_0 - L
    rd0 = v2_0 - v1_0
    r = r0 * math.cos(w * t) + rd0 / w * math.sin(w * t)
    rd = -r0 * w * math.sin(w * t) + rd0 * math.cos(w * t)
    X, V = X0 + V0 * t, V0
    return (X - m2 / M * (r + L), V - m2 / M * rd,
            X + m1 / M * (r + L), V + m1 / M * rd)


# --- 2. the algebraic loop -------------------------------------------------------------

LOOP = {"a": 0.5, "b0": 0.5, "b1": 0.5, "c": 0.5, "d": -0.1, "e": 0.6}

# A master that iterates the loop to convergence at each communication point agrees with
# the closed form to rounding (measured 6.0e-15, foreign_master.py loop).
LOOP_TOLERANCE = 1e-12


def loop_solution(t, a=0.5, b0=0.5, b1=0.5, c=0.5, d=-0.1, e=0.6):
    """(y_a, y_b): gain_a.y and cubic_b.y solving the loop at time t (Cardano)."""
    b = b0 + b1 * t
    if d == 0.0:
        # Both linear: y_a = a (c y_a + e) + b.
        y_a = (a * e + b) / (1.0 - a * c)
    else:
        p = (a * c - 1.0) / (a * d)
        q = (a * e + b) / (a * d)
        disc = (q / 2.0) ** 2 + (p / 3.0) ** 3
        if disc <= 0.0:
            raise ValueError("the loop has three real roots at these parameters: "
                             "loop_solution is for the one-root case (a d < 0, a c < 1)")
        s = math.sqrt(disc)
        y_a = math.cbrt(-q / 2.0 + s) + math.cbrt(-q / 2.0 - s)
    # y_b from cubic_b itself (not (y_a - b) / a, which loses digits for small a).
    y_b = c * y_a + d * y_a ** 3 + e
    return y_a, y_b


if __name__ == "__main__":
    print("two masses and a spring (x1, v1, x2, v2):")
    for t in (0.0, 0.25, 0.5, 1.0, 2.0):
        print(f"  t = {t:4}: " + ", ".join(f"{x:+.12f}" for x in two_masses(t)))
    print("algebraic loop (y_a, y_b):")
    for t in (0.0, 0.5, 1.0, 2.0):
        print(f"  t = {t:4}: " + ", ".join(f"{y:.15f}" for y in loop_solution(t)))
