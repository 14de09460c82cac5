"""Independent plain-Python quarter-car model (RK4), standard library only.
States: zs, vs (body), zu, vu (wheel). d = zs - zu (suspension extension, m).
Suspension force F (tension positive, acts -F on body, +F on wheel):
  F = ks*d + cs*(vs-vu) + k3*d^3 + asym + bump
Tyre force Ft = kt*(zu - r) + ct*(vu - rdot)  (ct option; rdot taken 0 if ct_no_rdot)
"""
import math

P = dict(ms=300.0, mu=40.0, ks=20000.0, cs=1500.0, kt=200000.0,
         k3=0.0, c_reb=None, c_comp=None, ct=0.0, kb=0.0, dlim=0.0, bump_eps=0.0)

def ramp_fn(pts):
    """piecewise linear through pts [(t,v)], held flat outside; value and slope"""
    def f(t):
        if t <= pts[0][0]:
            return pts[0][1], 0.0
        for (t0, v0), (t1, v1) in zip(pts, pts[1:]):
            if t0 <= t < t1:
                s = (v1 - v0) / (t1 - t0)
                return v0 + s * (t - t0), s
        return pts[-1][1], 0.0
    return f

def susp_force(d, dd, p):
    F = p['ks'] * d + p['k3'] * d ** 3
    if p['c_reb'] is not None:
        F += (p['c_reb'] if dd > 0 else p['c_comp']) * dd
    else:
        F += p['cs'] * dd
    if p['kb'] and d < -p['dlim']:
        F += p['kb'] * (d + p['dlim'])
    return F

def deriv(t, y, road, p):
    zs, vs, zu, vu = y
    r, rd = road(t)
    d, dd = zs - zu, vs - vu
    F = susp_force(d, dd, p)
    Ft = p['kt'] * (zu - r) + p['ct'] * vu
    return (vs, -F / p['ms'], vu, (F - Ft) / p['mu']), F

def simulate(road_pts, t_end, dt=1e-4, sample=0.001, **kw):
    p = dict(P); p.update(kw)
    road = ramp_fn(road_pts)
    # breakpoints: land steps on them (ramp corners)
    bps = sorted(t for t, _ in road_pts)
    y = (0.0, 0.0, 0.0, 0.0)
    t = 0.0
    out = []
    nsamp = int(round(t_end / sample))
    k = 0
    def rec(t, y):
        dy, F = deriv(t, y, road, p)
        out.append((t, y[0], y[1], y[2], y[3], y[0] - y[2], dy[1], road(t)[0]))
    rec(0.0, y)
    for k in range(1, nsamp + 1):
        tgt = k * sample
        while t < tgt - 1e-12:
            h = min(dt, tgt - t)
            for b in bps:
                if t + 1e-12 < b < t + h - 1e-12:
                    h = b - t
                    break
            # derivative evaluated at t+ (road slope right-continuous inside step)
            tm = t + 0.5 * h
            def f(tt, yy):
                return deriv(min(max(tt, t + 1e-13), t + h - 1e-13), yy, road, p)[0]
            k1 = f(t, y)
            k2 = f(tm, tuple(a + 0.5 * h * b for a, b in zip(y, k1)))
            k3 = f(tm, tuple(a + 0.5 * h * b for a, b in zip(y, k2)))
            k4 = f(t + h, tuple(a + h * b for a, b in zip(y, k3)))
            y = tuple(a + h / 6 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in zip(y, k1, k2, k3, k4))
            t += h
        rec(tgt, y)
    return out  # t, zs, vs, zu, vu, d, a_s, r

if __name__ == '__main__':
    import sys
    for name, pts in [('step5', [(0.5, 0), (0.55, 0.05)]), ('bump4', [(0.5, 0), (0.55, 0.04), (0.65, 0.04), (0.7, 0)]),
                      ('down3', [(0.5, 0), (0.53, -0.03)]),]:
        o = simulate(pts, 4.0, dt=1e-4, sample=0.001)
        cols = list(zip(*o))
        print(name, ' '.join(f"{n}:[{min(c):.4f},{max(c):.4f}]" for n, c in zip(['t','zs','vs','zu','vu','d','as','r'], cols)))
