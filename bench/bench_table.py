#!/usr/bin/env python3
"""Prints the benchmark suite's medians as one table against the issues'
speed targets, and where a return map's time goes (the profiled runs).

Reads Google Benchmark's JSON (--benchmark_out, repetitions with aggregates).
Standard library only. Used by scripts/bench.sh."""
import json
import sys


def medians(path):
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        out[b["run_name"]] = b
    return data.get("context", {}), out


def ms(b):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
    return b["real_time"] * scale


def main():
    context, m = medians(sys.argv[1])
    rows = []  # (what, measured, target, met)

    def add(what, value, target, met):
        rows.append((what, value, target, "yes" if met else "NO") if met is not None
                    else (what, value, target, "-"))

    one = m.get("BM_FixedPointAndMonodromy1Dof")
    if one:
        add("1-DoF fixed point + monodromy (rtol 1e-10)", f"{ms(one):.2f} ms", "<= 0.5 ms",
            ms(one) <= 0.5)
    six = m.get("BM_FixedPointAndMonodromy6Dof")
    if six:
        add("6-DoF fixed point + monodromy (rtol 1e-10)", f"{ms(six):.1f} ms", "<= 20 ms",
            ms(six) <= 20.0)
    s1 = m.get("BM_StiffnessPeriodSweep/20/1/real_time")
    s2 = m.get("BM_StiffnessPeriodSweep/20/2/real_time")
    if s1 and s2:
        per_point_2 = ms(s2) / 400.0
        add("100x100 1-DoF sweep on 2 threads (from 20x20)", f"{per_point_2 * 10000 / 1e3:.1f} s",
            "<= 20 s", per_point_2 * 10 <= 20.0)
        speedup = ms(s1) / ms(s2)
        add("2-thread sweep speed-up", f"{speedup:.2f}", ">= 1.8", speedup >= 1.8)
    for name, label in (("BM_ClosedLoop6Dof", "6-DoF closed loop, 1 kHz controller"),
                        ("BM_ClosedLoop3Dof", "3-DoF closed loop, 1 kHz controller")):
        b = m.get(name)
        if b:
            factor = b.get("real_time_factor", float("nan"))
            six_dof = "6Dof" in name
            add(label, f"{factor:.1f}x real time", ">= 100x" if six_dof else "-",
                factor >= 100.0 if six_dof else None)
    for name, label in (("BM_ControllerStepContact", "Controller::Step in contact"),
                        ("BM_ControllerStepFlight", "Controller::Step in flight")):
        b = m.get(name)
        if b:
            us = ms(b) * 1e3
            add(label, f"{us:.2f} us", "<= 5 us", us <= 5.0)
    opt = m.get("BM_DefaultOptimisation/iterations:1")
    if opt:
        add(f"default study optimisation ({opt.get('evaluations', 0):.0f} evaluations)",
            f"{ms(opt) / 1e3:.2f} s", "<= 5 s", ms(opt) <= 5000.0)
    for name, label in (("BM_DefaultStudyIpoptFd", "default study, Ipopt, fd gradients"),
                        ("BM_DefaultStudyIpoptSensitivity",
                         "default study, Ipopt, sensitivity gradients")):
        b = m.get(name)
        if b:
            add(f"{label} ({b.get('evaluations', 0):.0f} evaluations)", f"{ms(b):.0f} ms", "-", None)
    g_fd, g_sens = m.get("BM_DesignGradient/0"), m.get("BM_DesignGradient/1")
    if g_fd and g_sens:
        add("one design gradient, fd of whole evaluations", f"{ms(g_fd):.1f} ms", "-", None)
        add("one design gradient, parameter sensitivities", f"{ms(g_sens):.1f} ms", "-", None)
    for name in ("BM_Paper1Dof", "BM_Paper1DofWithMetrics", "BM_Paper6Dof",
                 "BM_Paper6DofWithMetrics"):
        b = m.get(name)
        if b:
            add(f"{name[3:]} simulation", f"{ms(b):.1f} ms", "-", None)

    repetitions = max((b.get("repetitions", 1) for b in m.values()), default=1)
    load = ", ".join(f"{x:.2f}" for x in context.get("load_avg", []))
    print(f"machine: {context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz, "
          f"load average {load or '?'} (a busy machine inflates every figure); "
          f"medians of {repetitions} repetitions")
    width = max(len(r[0]) for r in rows) if rows else 10
    print(f"\n{'benchmark'.ljust(width)} | {'median':>18} | {'target':>10} | met")
    print(f"{'-' * width}-|-{'-' * 18}-|-{'-' * 10}-|----")
    for what, value, target, met in rows:
        print(f"{what.ljust(width)} | {value:>18} | {target:>10} | {met}")

    keys = [("rhs_pct", "model RHS"), ("jacobian_pct", "Jacobian (Newton)"),
            ("sens_rhs_pct", "sensitivity RHS (J s)"), ("lu_setup_pct", "LU factorisation"),
            ("lu_solve_pct", "LU back-substitution"), ("guards_pct", "guard functions"),
            ("quadratures_pct", "energy quadratures"), ("cvodes_internal_pct",
                                                        "CVODES internal (history, error test, roots)"),
            ("events_pct", "event handling (saltation, restart)"),
            ("samples_pct", "controller samples and their restarts"),
            ("loop_pct", "simulator loop and set-up"), ("timers_pct", "the profiling timers")]
    profiled = [("1-DoF", m.get("BM_ProfiledFixedPoint1Dof")),
                ("6-DoF", m.get("BM_ProfiledFixedPoint6Dof")),
                ("6-DoF CL", m.get("BM_ProfiledClosedLoop6Dof"))]
    profiled = [(n, b) for n, b in profiled if b]
    if profiled:
        print("\nwhere the time goes (percent of simulation time): fixed point + monodromy "
              "solves, and 5 periods of the 6-DoF closed loop (CL)")
        header = "".join(f" | {n:>8}" for n, _ in profiled)
        kw = max(len(label) for _, label in keys)
        print(f"{'part'.ljust(kw)}{header}")
        print(f"{'-' * kw}" + "".join("-|---------" for _ in profiled))
        for key, label in keys:
            print(f"{label.ljust(kw)}" + "".join(f" | {b.get(key, float('nan')):8.1f}"
                                                 for _, b in profiled))
        for key, label in (("steps_per_run", "CVODES steps per solve / run"),
                           ("simulations_per_run", "simulations per solve / run"),
                           ("us_per_step", "us per step (profiled)")):
            print(f"{label.ljust(kw)}" + "".join(f" | {b.get(key, float('nan')):8.1f}"
                                                 for _, b in profiled))


if __name__ == "__main__":
    main()
