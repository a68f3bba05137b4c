"""compare policy runs (npz from exp.py) against an RK44 run: python cmp.py ref.npz run1.npz ..."""
import sys, numpy as np
ref = np.load(sys.argv[1])
T = 2 * np.pi / ref["spin"][0]
for f in sys.argv[2:]:
    r = np.load(f)
    size = np.abs(ref["end"]).max()
    out = f"{f.split('/')[-1]}: end-pos/halfwidth {np.abs(r['end'] - ref['end']).max() / size:.2e}"
    m1r, m1 = ref["t"] <= T + 1e-9, r["t"] <= T + 1e-9
    com = abs(r["com"][m1].max() - ref["com"][m1r].max()) / ref["com"][m1r].max()
    i1r, i1 = np.flatnonzero(m1r)[-1], np.flatnonzero(m1)[-1]
    spin = abs(r["spin"][i1] - ref["spin"][i1r]) / ref["spin"][i1r]
    out += f"  spin-1: maxCoM rel {com:.2e} (tol 2e-2) spin_end rel {spin:.2e} (tol 1e-4)"
    n = int(np.floor(ref["t"][-1] / T + 1e-6))
    rows = []
    for k in range(n):
        mr = (ref["t"] >= k * T - 1e-9) & (ref["t"] < (k + 1) * T - 1e-9)
        mi = (r["t"] >= k * T - 1e-9) & (r["t"] < (k + 1) * T - 1e-9)
        rows.append((r["com"][mi].mean() / ref["com"][mr].mean() - 1,
                     r["spin"][mi].mean() / ref["spin"][mr].mean() - 1,
                     r["slack"][mi].mean() - ref["slack"][mr].mean()))
    if rows:
        rows = np.array(rows)
        out += ("\n   per-spin means vs RK44: CoM rel " + " ".join(f"{x:+.1e}" for x in rows[:, 0])
                + "\n   spin rel " + " ".join(f"{x:+.1e}" for x in rows[:, 1])
                + "\n   slack frac diff " + " ".join(f"{x:+.3f}" for x in rows[:, 2]))
    print(out)
