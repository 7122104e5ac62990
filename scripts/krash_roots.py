#!/usr/bin/python3
"""Characteristic roots of the KRASH predictor-corrector on an undamped
oscillator x'' = -w^2 x, evaluated twice per step (PECE, what OpenKRASH runs:
u_p = u(t-dt) + 2 dt u'(t); u'(t+dt) = f(u_p); u_c = u(t) + dt/2 (u'(t+dt) +
u'(t)); u(t+dt) = 0.8 u_c + 0.2 u_p; then f(u(t+dt)) for the next step) and
once (PEC: the next step reuses f(u_p)). Prints the largest root magnitude
and the energy ratio after 16 periods. PECE gives the figures of docs/method.md (0.984
at w dt = 0.1, 0.99998 at 0.01, stable to 1.5); PEC does not, which is why a
KRASH step costs two force evaluations.

Usage: /usr/bin/python3 scripts/krash_roots.py
"""
import numpy as np


def amplification(wh, once):
    A = np.array([[0.0, 1.0], [-wh * wh, 0.0]])  # dt * f'(u), dt = 1
    I, Z = np.eye(2), np.zeros((2, 2))
    if not once:  # state (u_n, u_{n-1})
        up = (2 * A, I)
        uc = (I + 0.5 * A @ up[0] + 0.5 * A, 0.5 * A @ up[1])
        un = tuple(0.8 * c + 0.2 * p for c, p in zip(uc, up))
        M = np.block([[un[0], un[1]], [I, Z]])
    else:  # state (u_n, u_{n-1}, dt f(u_p) of the last step)
        up = (Z, I, 2 * I)
        f1 = tuple(A @ c for c in up)
        uc = (I + 0.5 * f1[0], 0.5 * f1[1], 0.5 * f1[2] + 0.5 * I)
        un = tuple(0.8 * c + 0.2 * p for c, p in zip(uc, up))
        M = np.block([list(un), [I, Z, Z], list(f1)])
    return max(abs(np.linalg.eigvals(M)))


if __name__ == "__main__":
    print("w dt     PECE |r|   E(16 periods)   PEC |r|    E(16 periods)")
    for wh in (0.01, 0.1, 0.5, 1.0, 1.4, 1.5, 1.6):
        n = 16 * 2 * np.pi / wh
        r2, r1 = amplification(wh, False), amplification(wh, True)
        e2 = r2 ** (2 * n) if r2 <= 1 else float("inf")
        e1 = r1 ** (2 * n) if r1 <= 1 else float("inf")
        print(f"{wh:5.2f}  {r2:10.8f}  {e2:12.6g}   {r1:10.8f}  {e1:12.6g}")
