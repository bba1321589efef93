#!/usr/bin/python3
"""Independent peer of dribble's 1-DoF stroboscopic return map (issue 3).

Written from docs/model.md (sections 1, 3.2, 3.4, 3.5, 5, 8) without sharing
any code with model/: the ball moves on the vertical line x = y = 0, so

  floor (Hunt-Crossley, damping sign corrected, section 3.2)
      d = r - z, d' = -vz,  F_floor = S_n(d) (K + D d')  (+z)   while the floor is closed
  finger (cantilever at the fixed arc length a0, section 3.4; hand at y = -(dz + a0))
      z_hand(t) = z0 + A sin(2 pi t / T + phi0)                   (ideal sine hand, 3.5)
      x_b = z_hand - z,  d_H = dx + r - x_b,  d_H' = vz - vz_hand
      K_f = 3 E I / a0^3 (I = b h^3 / 12), in series with ball_stiffness if > 0
      F_finger = -(K_f d_H + lam d_H d_H')  (down)                while the finger is closed
  no friction, no rotation (1-DoF has neither).

Guards (section 5), as solve_ivp terminal events, chosen by the contact mode:
  floor open:    d rising -> touchdown; if d > 0: K + D d' rising -> re-press
  floor closed:  d falling -> lift-off;  K + D d' falling -> lift-off by force
  finger open:   d_H rising -> touchdown (if 0 < d_H < r)
  finger closed: d_H falling -> lift-off; K_f + lam d_H' falling -> lift-off by force
                 (the finger-force guard is the constant K_f when lam = 0, as in the study)
No state reset at any event (compliant contact): the integration just restarts.

Map P(z, vz): state at t0 = 0 to state at T. Fixed point by Newton on P(y) - y
with a central finite-difference Jacobian (h_j = rtol^(1/3) max(1, |y_j|)) and
backtracking; the monodromy is that Jacobian at the fixed point, its eigenvalues
the Floquet multipliers. Prints JSON.

Run with Debian's interpreter (python3-scipy): /usr/bin/python3 bench/peer/return_map_1dof.py
"""
import argparse
import json
import math
import os
import statistics
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

MATERIALS_E = {"C75S": 210e9}  # Pa, the catalogue value docs/model.md 3.4 uses


class Model:
    def __init__(self, study):
        m = study["model"]
        assert m["dof"] == 1, "the peer implements dof 1 only"
        self.g = m["gravity"]
        self.mass = m["ball"]["mass"]
        self.r = m["ball"]["radius"]
        fl = m["floor"]
        assert fl["law"] == "hunt_crossley"
        self.kf, self.df, self.n = fl["stiffness"], fl["damping"], fl.get("exponent", 1)
        fi = m["finger"]
        E = fi.get("youngs_modulus", MATERIALS_E[fi["material"]])
        I = fi["width"] * fi["thickness"] ** 3 / 12.0
        a0 = fi["contact_position"]
        assert fi.get("clamp_margin", 0.0) < a0 <= fi["length"]
        k = 3.0 * E * I / a0 ** 3
        kb = fi.get("ball_stiffness", 0.0)
        self.kh = k * kb / (k + kb) if kb > 0 else k
        self.lam = fi.get("damping", 0.0)
        self.dx = fi["mount"][0]
        assert not fi.get("slope_force", False)  # no effect at fixed a anyway
        h = m["hand"]
        assert h["model"] == "ideal" and h["trajectory"]["type"] == "sine"
        tr = h["trajectory"]
        self.z0, self.A, self.T, self.phi = tr["center"], tr["amplitude"], tr["period"], tr["phase"]
        self.w = 2.0 * math.pi / self.T
        ini = study["initial_state"]
        assert ini["position"][0] == 0.0 and ini["position"][1] == 0.0
        self.y0 = np.array([ini["position"][2], ini["velocity"][2]])
        self.t0 = ini.get("time", 0.0)

    # hand height and velocity
    def hand(self, t):
        s = self.w * t + self.phi
        return self.z0 + self.A * math.sin(s), self.A * self.w * math.cos(s)

    def deflection(self, t, z, vz):
        zh, vh = self.hand(t)
        return self.dx + self.r - (zh - z), vz - vh

    def rhs(self, t, y, floor, finger):
        z, vz = y[0], y[1]
        f = -self.mass * self.g
        if floor:
            d = self.r - z
            sd = d ** self.n if d >= 0 else -((-d) ** self.n)  # odd continuation
            f += sd * (self.kf - self.df * vz)
        if finger:
            zh, vh = self.hand(t)
            dh = self.dx + self.r - (zh - z)
            f -= self.kh * dh + self.lam * dh * (vz - vh)
        return [vz, f / self.mass]

    def mode_at(self, t, y):
        dh, _ = self.deflection(t, y[0], y[1])
        return (self.r - y[0] > 0.0, 0.0 < dh < self.r)

    def events(self, floor, finger):
        """Terminal events of the mode and the mode each one leads to."""
        ev = []
        if floor:
            e1 = lambda t, y: self.r - y[0]
            e1.direction = -1
            e2 = lambda t, y: self.kf - self.df * y[1]
            e2.direction = -1
            ev += [(e1, (False, finger)), (e2, (False, finger))]
        else:
            e1 = lambda t, y: self.r - y[0]
            e1.direction = 1
            # re-press after a lift-off by force: only while d > 0
            e2 = lambda t, y: (self.kf - self.df * y[1]) if self.r - y[0] > 0 else 1.0
            e2.direction = 1
            ev += [(e1, (True, finger)), (e2, (True, finger))]
        if finger:
            e3 = lambda t, y: self.deflection(t, y[0], y[1])[0]
            e3.direction = -1
            e4 = lambda t, y: self.kh + self.lam * self.deflection(t, y[0], y[1])[1] if self.lam > 0 else 1.0
            e4.direction = -1
            ev += [(e3, (floor, False)), (e4, (floor, False))]
        else:
            e3 = lambda t, y: self.deflection(t, y[0], y[1])[0]
            e3.direction = 1
            def e4(t, y):
                dh, dhr = self.deflection(t, y[0], y[1])
                return self.kh + self.lam * dhr if (self.lam > 0 and dh > 0) else 1.0
            e4.direction = 1
            ev += [(e3, (floor, True)), (e4, (floor, True))]
        for e, _ in ev:
            e.terminal = True
        return ev


class ReturnMap:
    def __init__(self, model, method, rtol, atol, max_events=200):
        self.m, self.method, self.rtol, self.atol = model, method, rtol, atol
        self.max_events = max_events
        self.evaluations = 0
        self.rhs_calls = 0
        self.event_log = []

    def __call__(self, y):
        """P(y): one hand period from t0, every contact event included."""
        self.evaluations += 1
        m = self.m
        t, t_end = m.t0, m.t0 + m.T
        y = np.array(y, dtype=float)
        mode = start_mode = m.mode_at(t, y)
        log = []
        for _ in range(self.max_events):
            ev = m.events(*mode)
            fl, fi = mode
            sol = solve_ivp(lambda tt, yy: m.rhs(tt, yy, fl, fi), (t, t_end), y,
                            method=self.method, rtol=self.rtol, atol=self.atol,
                            events=[e for e, _ in ev])
            self.rhs_calls += sol.nfev
            if sol.status == -1:
                raise RuntimeError(sol.message)
            if sol.status == 0:  # reached the end of the period
                y = sol.y[:, -1]
                break
            k = next(i for i, te in enumerate(sol.t_events) if len(te))
            t, y = sol.t_events[k][0], sol.y_events[k][0]
            new = ev[k][1]
            if new[1] and not mode[1]:  # finger touchdown must be admissible
                # (the located root may lie a rounding error before the crossing: d_H ~ -1e-17)
                dh, _ = m.deflection(t, y[0], y[1])
                if not (-1e-9 < dh < m.r):
                    raise RuntimeError("finger entry not admissible")
            log.append((t, k, mode, new))
            mode = new
        else:
            raise RuntimeError("event chatter")
        self.event_log = log
        if m.mode_at(t_end, y) != start_mode:
            raise RuntimeError("the section sits on an event")
        return y


def jacobian_fd(P, y, eps):
    n = len(y)
    J = np.empty((n, n))
    for j in range(n):
        h = eps * max(1.0, abs(y[j]))
        e = np.zeros(n)
        e[j] = h
        J[:, j] = (P(y + e) - P(y - e)) / (2.0 * h)
    return J


def fixed_point(P, y, eps, tol=1e-10, max_iter=20):
    """Newton on r = P(y) - y, FD Jacobian, backtracking; returns (y*, M, iterations, |r|)."""
    y = np.array(y, dtype=float)
    r = P(y) - y
    for it in range(max_iter + 1):
        M = jacobian_fd(P, y, eps)
        if np.linalg.norm(r) < tol:
            return y, M, it, float(np.linalg.norm(r))
        if it == max_iter:
            break
        delta = np.linalg.solve(M - np.eye(len(y)), -r)
        alpha, nr = 1.0, np.linalg.norm(r)
        for _ in range(12):
            yt = y + alpha * delta
            rt = P(yt) - yt
            if np.linalg.norm(rt) < (1.0 - 1e-4 * alpha) * nr:
                break
            alpha *= 0.5
        else:
            raise RuntimeError("line search failed")
        y, r = yt, rt
    raise RuntimeError("Newton did not converge: |r| = %g" % np.linalg.norm(r))


def multipliers(M):
    w = np.linalg.eigvals(M)
    w = sorted(w, key=lambda c: (-abs(c), -c.imag))
    return [[float(c.real), float(c.imag)] for c in w]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--study", default=os.path.join(here, "..", "..", "studies", "paper_1dof.json"))
    ap.add_argument("--method", default="DOP853", help="solve_ivp method (DOP853, LSODA, Radau, RK45)")
    ap.add_argument("--rtol", type=float, default=1e-10)
    ap.add_argument("--atol", type=float, default=1e-12)
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--offset", type=float, nargs=2, default=[1e-3, -1e-2],
                    help="guess = fixed point + offset (z [m], vz [m/s]); the C++ bench's 1 mm, -1 cm/s")
    a = ap.parse_args()
    with open(a.study) as f:
        model = Model(json.load(f))
    eps = a.rtol ** (1.0 / 3.0)
    P = ReturnMap(model, a.method, a.rtol, a.atol)

    # reference orbit from the study's initial state (not timed)
    ref, _, it_ref, _ = fixed_point(P, model.y0, eps)
    P(ref)
    events = [["floor" if k < 2 else "finger", ("touchdown" if new[k // 2] else "liftoff"), t]
              for t, k, mode, new in P.event_log]
    guess = ref + np.array(a.offset)

    times, cpu, evals, its = [], [], [], []
    for _ in range(a.repetitions):
        P.evaluations = P.rhs_calls = 0
        t0, c0 = time.perf_counter(), time.process_time()
        y, M, it, res = fixed_point(P, guess, eps)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        evals.append(P.evaluations)
        its.append(it)
    mult = multipliers(M)
    out = {
        "implementation": "scipy.integrate.solve_ivp (%s), scipy %s, numpy %s, python %s" % (
            a.method, __import__("scipy").__version__, np.__version__, sys.version.split()[0]),
        "method": a.method, "rtol": a.rtol, "atol": a.atol, "fd_relative_step": eps,
        "coordinates": ["ball_z", "ball_vz"],
        "fixed_point": {"ball_z": float(y[0]), "ball_vz": float(y[1])},
        "residual": res,
        "monodromy": M.tolist(),
        "multipliers": mult,
        "spectral_radius": max(math.hypot(*c) for c in mult),
        "events_per_period": events,
        "guess": guess.tolist(),
        "newton_iterations": its[-1],
        "map_evaluations": evals[-1],
        "rhs_calls": P.rhs_calls,
        "wall_time_s": times,
        "wall_time_per_map_evaluation_s": statistics.median(times) / evals[-1],
        "wall_time_median_s": statistics.median(times),
        "cpu_time_median_s": statistics.median(cpu),
    }
    json.dump(out, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
