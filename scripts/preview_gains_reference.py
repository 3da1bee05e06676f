#!/usr/bin/env python3
"""Reference preview gains for nao-motion's test, computed independently of the crate: the
discrete algebraic Riccati equation of Kajita's augmented cart-table system solved by the
structure-preserving doubling algorithm (quadratic convergence, pure Python, no numpy).
Parameters as nao-motion's defaults: z_c 0.25 m, T 0.01 s, g 9.81, Qe 1, R 1e-6, N 80."""
zc, T, g, Qe, R, N = 0.25, 0.01, 9.81, 1.0, 1e-6, 80

def mm(a, b): return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))] for i in range(len(a))]
def tr(a): return [list(r) for r in zip(*a)]
def add(a, b): return [[x + y for x, y in zip(r, s)] for r, s in zip(a, b)]
def inv(a):
    n = len(a); m = [list(r) + [float(i == j) for j in range(n)] for i, r in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c])); m[c], m[p] = m[p], m[c]
        d = m[c][c]; m[c] = [v / d for v in m[c]]
        for r in range(n):
            if r != c:
                f = m[r][c]; m[r] = [v - f * w for v, w in zip(m[r], m[c])]
    return [r[n:] for r in m]

A = [[1, T, T * T / 2], [0, 1, T], [0, 0, 1]]
B = [[T ** 3 / 6], [T * T / 2], [T]]
C = [[1, 0, -zc / g]]
CA, CB = mm(C, A), mm(C, B)
At = [[1] + CA[0]] + [[0] + A[i] for i in range(3)]
Bt = [CB[0]] + B
Q = [[Qe, 0, 0, 0]] + [[0] * 4 for _ in range(3)]
I = [[float(i == j) for j in range(4)] for i in range(4)]
# SDA: A_k, G_k = B R^-1 B^T, H_k = Q  ->  H_k -> P
Ak, Gk, Hk = At, [[v / R for v in r] for r in mm(Bt, tr(Bt))], Q
for _ in range(60):
    W = inv(add(I, mm(Gk, Hk)))
    Ak, Gk, Hk = mm(mm(Ak, W), Ak), add(Gk, mm(mm(mm(Ak, W), Gk), tr(Ak))), add(Hk, mm(mm(mm(tr(Ak), Hk), W), Ak))
P = Hk
s = R + mm(mm(tr(Bt), P), Bt)[0][0]
K = [v / s for v in mm(mm(tr(Bt), P), At)[0]]
Ac = [[At[i][j] - Bt[i][0] * K[j] for j in range(4)] for i in range(4)]
X = [[-v[0]] for v in mm(mm(tr(Ac), P), [[1], [0], [0], [0]])]
Gp = [-K[0]]
for _ in range(N - 1):
    Gp.append(mm(tr(Bt), X)[0][0] / s); X = mm(tr(Ac), X)
print("G_i =", repr(K[0])); print("G_x =", [repr(v) for v in K[1:]])
for j in (1, 2, 10, 40, 80): print(f"G_p({j}) =", repr(Gp[j - 1]))
