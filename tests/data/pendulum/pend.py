"""Plain-Python RK4 of the damped pendulum with a torque step (and optionally Coulomb friction)."""
import math, sys
def simulate(u_step=5.0, t_step=0.5, g=9.81, L=1.0, m=1.0, c=0.5, Fc=0.0, eps=0.005,
             t_end=15.0, dt=1e-3, sample=0.01):
    def u(t): return u_step if t >= t_step else 0.0
    def f(t, th, w, us):
        fric = (Fc/(m*L*L))*math.tanh(w/eps) if Fc else 0.0
        return w, -(g/L)*math.sin(th) - c*w + us/(m*L*L) - fric
    th, w, t = 0.0, 0.0, 0.0
    out = [(0.0, 0.0, 0.0)]
    n = int(round(t_end/dt)); every = int(round(sample/dt))
    for k in range(n):
        t = k*dt
        h = dt
        us = u(t + 1e-12)   # the step grid lands on the breakpoint: u is constant within a step
        k1 = f(t, th, w, us)
        k2 = f(t+h/2, th+h/2*k1[0], w+h/2*k1[1], us)
        k3 = f(t+h/2, th+h/2*k2[0], w+h/2*k2[1], us)
        k4 = f(t+h, th+h*k3[0], w+h*k3[1], us)
        th += h/6*(k1[0]+2*k2[0]+2*k3[0]+k4[0]); w += h/6*(k1[1]+2*k2[1]+2*k3[1]+k4[1])
        if (k+1) % every == 0: out.append(((k+1)*dt, math.degrees(th), w))
    return out
if __name__ == "__main__":
    us = float(sys.argv[1]) if len(sys.argv) > 1 else 5.0
    r = simulate(us)
    print("theta range", min(x[1] for x in r), max(x[1] for x in r), "final", r[-1][1])
    print("w range", min(x[2] for x in r), max(x[2] for x in r))
