#!/usr/bin/env python3
"""Independent hand evaluation of the printed equations of Fekete (2013) and Mason et al. (2008).

Written from the thesis text only (not from the Rust code) to pin the Rust tests and to
quantify the discrepancies documented in DISCREPANCIES.md. Run: python3 tools/hand_check.py
"""
from math import sin, cos, tan, atan, sqrt, radians, degrees

# Table 3.6: f(a) = C1 + C2*a  (a = flexion in degrees)
L1 = (0.492, 0.0024)
L3 = (0.86, -0.0022)
BETA = (26.56, -0.3861)  # degrees
PHI = (0.567, -0.0026)
LT, LP, LF = 0.11, 0.1475, 0.164
L30 = 0.45  # m, Mason et al. 2008


def lin(c, a):
    return c[0] + c[1] * a


def fekete(a, l1=None, l3=None, beta=None, phi=None, lt=LT, lp=LP, lf=LF):
    l1 = lin(L1, a) if l1 is None else l1
    l3 = lin(L3, a) if l3 is None else l3
    beta = lin(BETA, a) if beta is None else beta  # deg
    phi = lin(PHI, a) if phi is None else phi
    gamma = a * phi  # deg
    delta = a - gamma
    b, g, d, al = radians(beta), radians(gamma), radians(delta), radians(a)
    fpt = l1 * sin(g) / (lp * sin(b) + lt * cos(b))  # Eq. 3.3
    phitf = atan(((l1 - lp) * tan(b) - lt) * tan(g) / (l1 * tan(g) + lp * tan(b) + lt))  # 3.6
    ftf = fpt * cos(b) / cos(phitf) + cos(g) / cos(phitf)  # 3.7
    fq = l3 * sin(al - g) / lf  # 3.9
    fpf = sqrt(fq**2 + fpt**2 - 2 * fq * fpt * cos(b + d + g))  # 3.12
    ys_per_l30 = l3 * sin(al - g)  # 3.37 / l30
    return dict(l1=l1, l3=l3, beta=beta, phi=phi, gamma=gamma, delta=delta,
                fpt=fpt, phitf=degrees(phitf), ftf=ftf, fq=fq, fpf=fpf, ys=ys_per_l30 * L30,
                mk_bw=0.5 * L30 * ys_per_l30)  # Eq. 4.1 / BW  [m]


G = (1.102, -2.21e-3, -1.49e-4, 1.14e-6)
K = (0.486, 1.32e-2, -1.15e-4, 3.35e-7)
LEFF = (0.046, 2.8e-4, -1.3e-5, 8e-8)  # m


def cub(c, a):
    return c[0] + c[1] * a + c[2] * a**2 + c[3] * a**3


def mason(a):
    mn = 0.5 * L30 * sin(radians(a) / 2)  # Eq. 2.5 / BW [m]
    leff = cub(LEFF, a)
    fq = mn / leff  # 2.6
    return dict(mn=mn, leff=leff, g=cub(G, a), k=cub(K, a), fq=fq, fpt=fq * cub(G, a), fpf=fq * cub(K, a))


if __name__ == "__main__":
    print("Fekete 2013 non-standard squat (per BW)")
    for a in [0, 10, 30, 45, 60, 90, 120]:
        f = fekete(a)
        print(f"a={a:3d} " + " ".join(f"{k}={v:.10g}" for k, v in f.items()))
    print("Mason 2008 standard squat (per BW)")
    for a in [0, 10, 30, 45, 60, 90, 120]:
        m = mason(a)
        print(f"a={a:3d} " + " ".join(f"{k}={v:.10g}" for k, v in m.items()))
    print("Table 4.1 form, Delta K = (1 - K_non/K_std)*100")
    for a in [30, 60, 90, 120]:
        f, m = fekete(a), mason(a)
        dm = (1 - f["mk_bw"] / m["mn"]) * 100
        print(f"a={a}: dMN={dm:.2f}%  (Mason+Eq4.1: dFq=dFpt=dFpf={dm:.2f}%)  "
              f"Fekete-vs-Mason: dFq={(1-f['fq']/m['fq'])*100:.2f}% dFpt={(1-f['fpt']/m['fpt'])*100:.2f}% "
              f"dFpf={(1-f['fpf']/m['fpf'])*100:.2f}%")
    print("Table 3.8 form, Delta Ys vs Mason d = l30 sin(a/2)")
    for a in [40, 80, 120, 160]:
        f = fekete(a)
        print(f"a={a}: dYs={(1 - f['ys'] / (L30 * sin(radians(a) / 2))) * 100:.2f}%")
    print("Peaks on 0..120 step 0.1")
    grid = [i / 10 for i in range(0, 1201)]
    for key in ["fq", "fpt", "fpf", "ftf"]:
        v = max((fekete(a)[key], a) for a in grid)
        print(f"Fekete {key}: max {v[0]:.4f} at {v[1]}")
    for key in ["fq", "fpt", "fpf"]:
        v = max((mason(a)[key], a) for a in grid)
        print(f"Mason {key}: max {v[0]:.4f} at {v[1]}")


def hypotheses():
    """Numbers for DISCREPANCIES.md: what would reproduce the thesis's printed values."""
    from math import asin
    print("\nHypotheses (not used by the code)")
    # Fpf as Fq*k (Van Eijden ratio applied to the non-standard Fq)
    for a in [90, 100, 110, 120]:
        f = fekete(a)
        print(f"a={a}: Fq*k = {f['fq'] * cub(K, a):.4f}")
    grid = [i / 10 for i in range(0, 1201)]
    v = max((fekete(a)["fq"] * cub(K, a), a) for a in grid)
    print(f"max Fq*k = {v[0]:.4f} at {v[1]}")
    # cos angle needed in Eq. 3.12 to give 3.51 at 90 deg
    f = fekete(90)
    c = (f["fq"] ** 2 + f["fpt"] ** 2 - 3.51**2) / (2 * f["fq"] * f["fpt"])
    print(f"Eq.3.12 angle giving Fpf(90)=3.51: {degrees(acos(c)):.2f} deg (printed beta+alpha = {f['beta'] + 90:.2f})")
    # beta that gives the printed Fpt at 90 (3.9) and 120 (6.8)
    for a, target in [(90, 3.9), (120, 6.8)]:
        lo, hi = -35.0, 30.0  # Fpt decreases monotonically in beta here (D > 0)
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if fekete(a, beta=mid)["fpt"] > target:
                lo = mid
            else:
                hi = mid
        f = fekete(a, beta=lo)
        print(f"a={a}: beta for Fpt={target}: {lo:.3f} deg (fit {lin(BETA, a):.3f}; diff {lo - lin(BETA, a):+.3f}); Ftf then {f['ftf']:.3f}, Fpf then {f['fpf']:.3f}")
    # Table 4.1 dM ~ 1 - lambda3 ?
    for a in [30, 60, 90, 120]:
        print(f"a={a}: 1 - lambda3 = {(1 - lin(L3, a)) * 100:.1f}%")
    # Table 3.8 at 160 (outside the model's range; linear fits extrapolated)
    f = fekete(160)
    print(f"a=160 (extrapolated): dYs={(1 - f['ys'] / (L30 * sin(radians(80)))) * 100:.2f}%")


from math import acos  # noqa: E402

if __name__ == "__main__":
    hypotheses()
