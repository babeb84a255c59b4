#!/usr/bin/python3
"""Figures and the results page of `swarm report`.

Called by `swarm report` once every run is done, with the manifest it wrote
(DIR/manifest.json: runner, mode, source tree, and per run its scenario file, output folder,
exit status and wall time). Reads each run's log (log.csv, or the manifest's "log": the run's
run.mcap exported to the same columns) and summary.json and the scenario YAML
files, draws the paper's figures (PNG, Agg backend) into DIR and writes DIR/README.md: the
scenario files, commit, runner, date, key parameters, the claims table (each claim of the
paper with the measured value and PASS/FAIL), the formation sweep and a per-run table.

Needs Debian's python3-matplotlib, python3-numpy and python3-yaml: run it with /usr/bin/python3.
"""

import argparse
import datetime
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

# Thresholds of the claims table.
SMALL = 1e-3        # centroid error, hull distance, motivating_bounded goal error [m]
REACHED = 1e-2      # sweep: formation reached [m]
NOT_REACHED = 0.05  # sweep: lambda2-max misses the formation [m]
SETTLE_WINDOW = 40.0  # experiment 1: det M >= alpha_bar over the last 40 s
FORMATION_RUNS = ["experiment2", "experiment4", "crossing"]
# The saturation study (cli/src/report_command.cpp): scenarios where the modes differ.
STUDY_CENTROID = ["remark2_offset", "far_goals"]
STUDY_SETTLE = ["disconnected_goals", "remark2_offset", "far_goals"]
STUDY_MODES = [("per_robot", "per-robot"), ("per_robot_guard", "per-robot + guard"),
               ("common_guard", "common + guard"), ("common_descent", "common + guard + descent")]
STUDY_UNLIMITED = [("unlimited", "no limits"), ("unlimited_guard", "no limits + guard")]


# ----------------------------------------------------------------------------- inputs

class Run:
    """One run: its manifest entry, scenario, summary and (lazily) log."""

    def __init__(self, entry):
        self.entry = entry
        self.name = entry["name"]
        self.group = entry["group"]
        self.out = entry["out"]
        self.ok = entry["ok"]
        with open(entry["scenario"]) as f:
            self.scenario = yaml.safe_load(f)
        self.params = self.scenario["parameters"]
        self.ids = [r["id"] for r in self.scenario["robots"]]
        self.summary = None
        path = os.path.join(self.out, "summary.json")
        if os.path.exists(path):
            with open(path) as f:
                self.summary = json.load(f)
        self._log = None

    def log_path(self):
        """The run's log: log.csv, or the manifest's "log" (exported from run.mcap)."""
        return self.entry.get("log") or os.path.join(self.out, "log.csv")

    @property
    def log(self):
        if self._log is None:
            path = self.log_path()
            with open(path) as f:
                header = f.readline().strip().split(",")
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
            self._log = {name: data[:, i] for i, name in enumerate(header)}
        return self._log

    def has_log(self):
        return os.path.exists(self.log_path())

    def value(self, key):
        """A summary field, or None when the run left no summary or the field is null."""
        return None if self.summary is None else self.summary.get(key)

    def final_positions(self):
        log = self.log
        return {i: np.array([log[f"x_{i}"][-1], log[f"y_{i}"][-1]]) for i in self.ids}


def fmt(x, digits=3):
    if x is None:
        return "n/a"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if math.isinf(x) or math.isnan(x):
        return str(x)
    if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e5):
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def git_commit(source_dir, out_dir):
    """Short hash, '-dirty' when the tree has changes outside the output folder."""
    def git(*args):
        return subprocess.run(["git", "-C", source_dir, *args], capture_output=True, text=True,
                              check=True).stdout.strip()
    try:
        commit = git("rev-parse", "--short", "HEAD")
        top = git("rev-parse", "--show-toplevel")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    spec = ["--", "."]
    rel = os.path.relpath(os.path.realpath(out_dir), os.path.realpath(top))
    if not rel.startswith(".."):
        spec.append(f":(exclude,top){rel}")
    try:
        dirty = git("-C", top, "status", "--porcelain", *spec)
    except subprocess.CalledProcessError:
        dirty = ""
    return commit + ("-dirty" if dirty else "")


# ----------------------------------------------------------------------------- figures

def robot_colors(ids):
    cmap = plt.get_cmap("tab10")
    return {i: cmap(k % 10) for k, i in enumerate(ids)}


def plot_trajectories(ax, run, title, circle_robot=None, show_goals=True):
    log, colors = run.log, robot_colors(run.ids)
    for robot in run.scenario["robots"]:
        i = robot["id"]
        x, y = log[f"x_{i}"], log[f"y_{i}"]
        ax.plot(x, y, color=colors[i], lw=1.4, label=f"robot {i}")
        ax.plot(x[0], y[0], "o", mfc="white", mec=colors[i], ms=7)
        ax.plot(x[-1], y[-1], "o", color=colors[i], ms=5)
        if show_goals and "goal" in robot:
            ax.plot(*robot["goal"], "*", color=colors[i], ms=13, mec="black", mew=0.6)
    if circle_robot is not None:
        c = (log[f"x_{circle_robot}"][-1], log[f"y_{circle_robot}"][-1])
        ax.add_patch(plt.Circle(c, run.params["rho1"], fill=False, color="green", lw=2.5,
                                label=rf"$\rho_1$ = {run.params['rho1']} m around robot {circle_robot}"))
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)


def marker_legend(ax, **where):
    from matplotlib.lines import Line2D
    handles, _ = ax.get_legend_handles_labels()
    handles += [Line2D([], [], ls="", marker="o", mfc="white", mec="gray", label="start"),
                Line2D([], [], ls="", marker="o", color="gray", ms=5, label="end"),
                Line2D([], [], ls="", marker="*", color="gray", mec="black", ms=11, label="goal")]
    ax.legend(handles=handles, fontsize=7, **(where or {"loc": "best"}))


def fig2(runs, out):
    lam, bnd = runs.get("motivating_lambda2"), runs.get("motivating_bounded")
    if not (lam and bnd and lam.has_log() and bnd.has_log()):
        return False
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.2))
    plot_trajectories(axes[0], lam, r"$\lambda_2$-max law $\tau_k = k_c\,\mathrm{tr}(M^{-1}\partial M/\partial x_k)$"
                      "\n(section III, Fig. 2): robot 1 held at (0.5, 0.5)", circle_robot=1)
    plot_trajectories(axes[1], bnd, "bounded controller (6), same start:\ngoals outside the "
                      r"$\rho_1$ circle are reached", circle_robot=1)
    # Same view in both panels: everything either run visits.
    xs = np.concatenate([r.log[f"x_{i}"] for r in (lam, bnd) for i in r.ids])
    ys = np.concatenate([r.log[f"y_{i}"] for r in (lam, bnd) for i in r.ids])
    pad = 0.08
    for ax in axes:
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlim(xs.min() - pad, xs.max() + pad)
        ax.set_ylim(ys.min() - pad, ys.max() + pad)
    marker_legend(axes[1], loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig2_motivating.png"), dpi=110)
    plt.close(fig)
    return True


def fig4(runs, out):
    run = runs.get("experiment1")
    if not (run and run.has_log()):
        return False
    log, colors = run.log, robot_colors(run.ids)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for robot in run.scenario["robots"]:
        i = robot["id"]
        label = f"robot {i}" + (" (scripted circle)" if "motion" in robot else "")
        axes[0].plot(log["t"], log[f"x_{i}"], color=colors[i], label=label)
    axes[0].set_xlabel("t [s]")
    axes[0].set_ylabel("x [m]")
    axes[0].set_title("Experiment 1 (Fig. 4a): x position of each robot", fontsize=10)
    axes[0].legend(fontsize=8)
    axes[0].grid(alpha=0.3)
    plot_det_m(axes[1], run, r"Experiment 1 (Fig. 4b): $\det M$ settles $\geq \bar\alpha$")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig4_experiment1.png"), dpi=110)
    plt.close(fig)
    return True


def mark_updates(ax, run):
    """A vertical line at each goal/gain update the run applied (summary.json "updates")."""
    for k, u in enumerate(run.value("updates") or []):
        ax.axvline(u["t_s"], color="tab:purple", ls="-.", lw=1.0,
                   label="update (goals/gains)" if k == 0 else None)


def plot_det_m(ax, run, title):
    """det M over time with the alpha_bar line (Fig. 4b and 5a)."""
    abar = run.params["alpha_bar"]
    ax.plot(run.log["t"], run.log["det_m"], color="black", label=r"$\det M$")
    ax.axhline(abar, color="red", ls="--", label=rf"$\bar\alpha$ = {fmt(abar)}")
    mark_updates(ax, run)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\det M$")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)


def fig5(runs, out):
    run = runs.get("experiment2")
    if not (run and run.has_log()):
        return False
    n = len(run.ids)
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), gridspec_kw={"width_ratios": [1, 1.2]})
    plot_trajectories(axes[0], run, "Experiment 2 (Fig. 5b): trajectories to the square")
    marker_legend(axes[0])
    plot_det_m(axes[1], run, r"Experiment 2 (Fig. 5a): $\det M$ over time")
    axes[1].axhline(n ** (n - 1), color="gray", ls=":", label=rf"$N^{{N-1}}$ = {n ** (n - 1)}")
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig5_experiment2.png"), dpi=110)
    plt.close(fig)
    return True


def connectivity_figure(run, out):
    if not run.has_log():
        return None
    log = run.log
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    axes[0].plot(log["t"], log["lambda2"], color="tab:blue")
    axes[0].axhline(0, color="black", lw=0.8)
    for ax in axes:
        mark_updates(ax, run)
    if run.value("updates"):
        axes[0].legend(fontsize=8)
    axes[0].set_ylabel(r"$\lambda_2(L)$")
    axes[0].set_title(f"{run.name}: connectivity and closest pair", fontsize=10)
    axes[0].grid(alpha=0.3)
    axes[1].plot(log["t"], log["min_pair_distance"], color="tab:orange", label="min pair distance")
    axes[1].axhline(run.params["r"], color="red", ls="--", label=f"r = {run.params['r']} m")
    axes[1].set_ylabel("distance [m]")
    axes[1].set_xlabel("t [s]")
    axes[1].set_ylim(bottom=0)
    axes[1].legend(fontsize=8)
    axes[1].grid(alpha=0.3)
    fig.tight_layout()
    name = f"{run.name}_connectivity.png"
    fig.savefig(os.path.join(out, name), dpi=100)
    plt.close(fig)
    return name


SWEEP_LINES = [("lambda2_max", None, r"$\lambda_2$-max"),
               ("bounded", 1.0, r"bounded, $\bar\alpha$ = 1"),
               ("bounded", 2.0, r"bounded, $\bar\alpha$ = 2"),
               ("bounded", 20.0, r"bounded, $\bar\alpha$ = 20")]


def sweep_table(sweep_runs):
    """{(controller, alpha_bar or None): {side: error or None}} and the sorted sides."""
    table, sides = {}, set()
    for run in sweep_runs:
        c = run.entry["controller"]
        key = (c, None if c == "lambda2_max" else float(run.entry["alpha_bar"]))
        side = round(float(run.entry["side"]), 4)
        sides.add(side)
        table.setdefault(key, {})[side] = run.value("max_final_goal_error")
    return table, sorted(sides)


def sweep_figure(sweep_runs, out):
    table, sides = sweep_table(sweep_runs)
    fig, ax = plt.subplots(figsize=(8, 5))
    floor = 1e-9
    for (c, a, label), marker in zip(SWEEP_LINES, "osD^"):
        errs = table.get((c, a), {})
        xs = [s for s in sides if errs.get(s) is not None]
        ax.plot(xs, [max(errs[s], floor) for s in xs], marker=marker, label=label)
    ax.axhline(REACHED, color="gray", ls="--", lw=1, label=f"reached (< {REACHED} m)")
    ax.set_yscale("log")
    ax.set_xlabel("side s of the goal square [m]")
    ax.set_ylabel(r"final formation error $\max_k |x_k - x_{dk}|$ [m]" "\n(below 1e-9 m drawn at 1e-9)")
    ax.set_title("Reachable formations (section VI): four robots, square of side s", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep.png"), dpi=110)
    plt.close(fig)


# ----------------------------------------------------------------------------- claims

class Claim:
    def __init__(self, text, measured, passed):
        self.text, self.measured, self.passed = text, measured, passed


def missing(runs, names):
    gone = [n for n in names if n not in runs or runs[n].summary is None]
    return ("missing: " + ", ".join(gone) + " (run failed)") if gone else None


def study_claims(study_runs):
    """C10-C15: the guard, common saturation and the descent condition (issue 16)."""
    out = []
    by = {(r.entry["study_scenario"], int(r.entry["rate"]), r.entry["mode"]): r for r in study_runs}

    text = ("With the discrete connectivity guard (issue 16) D > α at every tick: λ2 > 0 and no "
            "infeasible tick in every study run with the guard on, at 100 Hz and 1 kHz, with "
            "and without speed limits")
    guarded = [r for r in study_runs if r.entry["mode"] not in ("per_robot", "unlimited")]
    unguarded = [r for r in study_runs if r.entry["mode"] == "unlimited"]
    lost = [r for r in unguarded if r.summary is not None and r.value("disconnected_ticks") > 0]
    gone = [r.name for r in guarded if r.summary is None]
    if not guarded or gone:
        out.append(Claim(text, "missing: " + (", ".join(gone) or "study") + " (run failed)", False))
    else:
        disc = sum(r.value("disconnected_ticks") for r in guarded)
        infeasible = sum(r.value("guard_infeasible_ticks") for r in guarded)
        low = min(r.value("min_lambda2") for r in guarded)
        acted = [r for r in guarded if r.value("guard_connectivity_ticks") > 0]
        out.append(Claim(text, f"{len(guarded)} guarded runs: min λ2 {fmt(low)}, disconnected ticks "
                         f"{disc}, infeasible ticks {infeasible}; D forced a shortening on "
                         f"{sum(r.value('guard_connectivity_ticks') for r in acted)} ticks of "
                         f"{len(acted)} runs; without limits and guard {len(lost)} of "
                         f"{len(unguarded)} runs lost connectivity",
                         disc == 0 and infeasible == 0 and low > 0))

    def per_case(names, rate, mode, key):
        runs = [by.get((n, rate, mode)) for n in names]
        if any(r is None or r.summary is None for r in runs):
            return None, "missing: " + ", ".join(f"{n} {rate} Hz {mode}" for n, r in zip(names, runs)
                                                 if r is None or r.summary is None) + " (run failed)"
        vals = [r.value(key) for r in runs]
        return vals, "; ".join(f"{n} {fmt(v) if not isinstance(v, bool) else ('yes' if v else 'no')}"
                               for n, v in zip(names, vals))

    cases = ("goals 10 m apart off-centre (remark2_offset) and 70 m away with kf = 10 (far_goals)")
    for mode, label, expect in [("per_robot", "per-robot clipping (the default)", "fails here"),
                                ("common_guard", "common saturation", "kept")]:
        text = (f"Prop. IV.3 in the discrete loop at 100 Hz with {label}: centroid error < 1e-3 m, "
                f"{cases}")
        vals, measured = per_case(STUDY_CENTROID, 100, mode, "centroid_error")
        ok = vals is not None and all(v is not None and v < SMALL for v in vals)
        out.append(Claim(text, "centroid error [m]: " + measured if vals else measured, ok))

    settle_cases = "disconnected_goals, remark2_offset and far_goals"
    for rate, mode, label in [(100, "per_robot", "100 Hz, per-robot clipping"),
                              (100, "common_descent", "100 Hz, common saturation + guard with descent"),
                              (1000, "per_robot", "1 kHz, per-robot clipping")]:
        text = (f"The swarm comes to rest ({label}): settled (every robot below "
                f"1 mm/s over the last 10 % of the run) in {settle_cases}")
        vals, measured = per_case(STUDY_SETTLE, rate, mode, "settled")
        chat, _ = per_case(STUDY_SETTLE, rate, mode, "chatter")
        if vals is not None:
            measured = "settled: " + measured + "; chatter [m/s]: " + ", ".join(fmt(c) for c in chat)
        out.append(Claim(text, measured, vals is not None and all(vals)))
    return out


def claims(runs, shipped, sweep_runs):
    out = []
    all_runs = shipped + sweep_runs

    # C1: connectivity never lost.
    mins = [(r.name, r.value("min_lambda2")) for r in shipped]
    sweep_min = [r.value("min_lambda2") for r in sweep_runs]
    bad = [r.name for r in all_runs if r.value("min_lambda2") is None]
    parts = [f"{n} {fmt(v)}" for n, v in mins]
    if sweep_min:
        parts.append(f"sweep ({len(sweep_min)} runs) min "
                     f"{fmt(min(v for v in sweep_min if v is not None)) if any(v is not None for v in sweep_min) else 'n/a'}")
    measured = "min λ2 per run: " + "; ".join(parts)
    disc = sum(r.value("disconnected_ticks") or 0 for r in all_runs)
    measured += f"; disconnected ticks in all runs: {disc}"
    if bad:
        measured = "missing: " + ", ".join(bad) + " (run failed); " + measured
    ok = not bad and all(r.value("min_lambda2") > 0 for r in all_runs) and disc == 0
    out.append(Claim("Connectivity is never lost (Prop. IV.1): min λ2 > 0 over every run", measured, ok))

    # C2: edges do break.
    m = missing(runs, ["experiment4"])
    others = "; ".join(f"{r.name} {r.value('edges_broken')}/{r.value('edges_at_start')}"
                       for r in shipped if r.name != "experiment4" and r.summary)
    if m:
        out.append(Claim("Edges do break (the network is not edge-preserving): edges_broken > 0 in experiment 4",
                         m, False))
    else:
        e4 = runs["experiment4"]
        out.append(Claim("Edges do break (the network is not edge-preserving): edges_broken > 0 in experiment 4",
                         f"experiment4: {e4.value('edges_broken')} of {e4.value('edges_at_start')} start edges broken"
                         f" (others, broken/at start: {others})",
                         e4.value("edges_broken") > 0))

    # C3: det M settles >= alpha_bar in experiment 1.
    text = "Experiment 1 (Fig. 4): det M settles ≥ ᾱ = 20: min det M over the last 40 s ≥ ᾱ"
    e1 = runs.get("experiment1")
    if e1 is None or not e1.has_log():
        out.append(Claim(text, "missing: experiment1 (run failed)", False))
    else:
        t, d = e1.log["t"], e1.log["det_m"]
        t0 = max(t[-1] - SETTLE_WINDOW, t[0])
        low = float(np.min(d[t >= t0]))
        abar = e1.params["alpha_bar"]
        out.append(Claim(text, f"min det M for t in [{fmt(t0)}, {fmt(t[-1])}] s: {fmt(low)} "
                         f"(ᾱ = {fmt(abar)})", low >= abar))

    # C4: final det M < N^(N-1) in experiment 2.
    text = "Experiment 2 (Fig. 5): final det M < N^(N−1) = 64 (connectivity is not maximized)"
    m = missing(runs, ["experiment2"])
    if m:
        out.append(Claim(text, m, False))
    else:
        e2 = runs["experiment2"]
        n = len(e2.ids)
        fd = e2.value("final_det_m")
        out.append(Claim(text, f"final det M = {fmt(fd)} (N^(N−1) = {n ** (n - 1)}; "
                         f"ᾱ = {fmt(e2.params['alpha_bar'])})", fd is not None and fd < n ** (n - 1)))

    # C5: no collisions.
    parts, ok, gone = [], True, []
    for r in all_runs:
        d, c = r.value("min_pair_distance"), r.value("collisions")
        if d is None or c is None:
            gone.append(r.name)
            ok = False
            continue
        ok = ok and d > r.params["r"] and c == 0
        if r.group == "shipped":
            parts.append(f"{r.name} {fmt(d)} (r = {r.params['r']})")
    sweep_d = [(r.value("min_pair_distance"), r.params["r"]) for r in sweep_runs if r.summary]
    if sweep_d:
        parts.append(f"sweep min {fmt(min(d for d, _ in sweep_d))} (r = {sweep_d[0][1]})")
    coll = sum(r.value("collisions") or 0 for r in all_runs)
    measured = "min pair distance: " + "; ".join(parts) + f"; collision ticks in all runs: {coll}"
    if gone:
        measured = "missing: " + ", ".join(gone) + " (run failed); " + measured
    out.append(Claim("No collisions (avoidance (7)): min pair distance > r in every run", measured, ok))

    # C6, C7: centroid and convex hull in the formation runs.
    for key, text in [("centroid_error",
                       "Mean position converges to the mean goal (Prop. IV.3): centroid error < 1e-3 m "
                       "in experiments 2, 4 and crossing"),
                      ("goal_hull_distance",
                       "Robots end inside the goals' convex hull (Thm. IV.1): hull distance < 1e-3 m "
                       "in experiments 2, 4 and crossing")]:
        m = missing(runs, FORMATION_RUNS)
        if m:
            out.append(Claim(text, m, False))
            continue
        vals = [(n, runs[n].value(key)) for n in FORMATION_RUNS]
        out.append(Claim(text, "; ".join(f"{n} {fmt(v)} m" for n, v in vals),
                         all(v is not None and v < SMALL for _, v in vals)))

    # C8: lambda2-max confines, bounded reaches the wider formation.
    text = ("λ2-max forces every robot inside the ρ1 circle around robot 1 (section III, Fig. 2); "
            "the bounded controller reaches the wider formation from the same start")
    lam, bnd = runs.get("motivating_lambda2"), runs.get("motivating_bounded")
    if not (lam and bnd and lam.has_log() and bnd.has_log() and bnd.summary):
        out.append(Claim(text, "missing: motivating_lambda2 / motivating_bounded (run failed)", False))
    else:
        def dists(run):
            p = run.final_positions()
            return [float(np.linalg.norm(p[i] - p[run.ids[0]])) for i in run.ids[1:]]
        dl, db = max(dists(lam)), min(dists(bnd))
        ge = bnd.value("max_final_goal_error")
        rho1 = lam.params["rho1"]
        out.append(Claim(text, f"motivating_lambda2: max final distance to robot 1 = {fmt(dl)} m "
                         f"(ρ1 = {rho1}); motivating_bounded: min final distance to robot 1 = {fmt(db)} m, "
                         f"goal error = {fmt(ge)} m",
                         dl < rho1 and db > bnd.params["rho1"] and ge is not None and ge < SMALL))

    # C9: the sweep.
    text = ("The set of reachable formations is larger and tuned by ᾱ (section VI): for some side s, "
            "λ2-max misses the square (> 0.05 m) while bounded ᾱ = 1 reaches it (< 1e-2 m); the "
            "largest reachable side decreases as ᾱ grows")
    table, sides = sweep_table(sweep_runs)
    gone = [r.name for r in sweep_runs if r.value("max_final_goal_error") is None]
    if not sweep_runs or gone:
        out.append(Claim(text, "missing: " + (", ".join(gone) or "sweep") + " (run failed)", False))
    else:
        lam_e, b1 = table[("lambda2_max", None)], table[("bounded", 1.0)]
        wins = [s for s in sides if lam_e[s] > NOT_REACHED and b1[s] < REACHED]
        largest = {}
        for a in (1.0, 2.0, 20.0):
            reached = [s for s in sides if table[("bounded", a)][s] < REACHED]
            largest[a] = max(reached) if reached else 0.0
        lam_reached = [s for s in sides if lam_e[s] < REACHED]
        decreasing = largest[1.0] >= largest[2.0] >= largest[20.0] and largest[1.0] > largest[20.0]
        measured = (("λ2-max misses, ᾱ = 1 reaches: s = " + ", ".join(fmt(s) for s in wins) + " m")
                    if wins else "no side where λ2-max misses and ᾱ = 1 reaches")
        measured += ("; largest reachable side: λ2-max "
                     + (fmt(max(lam_reached)) if lam_reached else "none")
                     + ", ᾱ = 1: " + fmt(largest[1.0]) + ", ᾱ = 2: " + fmt(largest[2.0])
                     + ", ᾱ = 20: " + fmt(largest[20.0]) + " m (0: none); table below")
        out.append(Claim(text, measured, bool(wins) and decreasing))
    return out


# ----------------------------------------------------------------------------- page

def rel(path, base):
    return os.path.relpath(path, base)


def display_path(path, source_dir, out_dir):
    """Source-tree files as `scenarios/x.yaml`; files under DIR relative to the page."""
    real, src, out = (os.path.realpath(p) for p in (path, source_dir, out_dir))
    if real.startswith(out + os.sep):
        return rel(real, out)
    if real.startswith(src + os.sep):
        return rel(real, src)
    return real


def study_table(study_runs, modes):
    """Markdown rows of the saturation study: one row per scenario and rate, one cell per mode."""
    by = {(r.entry["study_scenario"], int(r.entry["rate"]), r.entry["mode"]): r for r in study_runs}
    keys = sorted({(r.entry["study_scenario"], int(r.entry["rate"])) for r in study_runs})
    L = ["| scenario | rate [Hz] | " + " | ".join(label for _, label in modes) + " |",
         "|---|---|" + "---|" * len(modes)]
    for name, rate in keys:
        cells = []
        for mode, _ in modes:
            r = by.get((name, rate, mode))
            if r is None or r.summary is None:
                cells.append("failed")
                continue
            v = r.value
            settled = "yes" if v("settled") else "**no**"
            lost = f" / **lost {v('disconnected_ticks')} ticks**" if v("disconnected_ticks") else ""
            cells.append(f"{fmt(v('centroid_error'))} / {settled} / {fmt(v('chatter'))} / "
                         f"{fmt(v('guard_connectivity_ticks'))} ({fmt(v('guard_shortened_ticks'))})"
                         + lost)
        L.append(f"| {name} | {rate} | " + " | ".join(cells) + " |")
    return L


def page(manifest, runs, shipped, sweep_runs, study_runs, claim_rows, figures, conn_figs):
    out_dir, src = manifest["out_dir"], manifest["source_dir"]
    quick = manifest["quick"]
    runner = manifest["runner"]
    runner_text = ("`swarm run --lockstep` (separate DDS processes: simworld, coordinator, one agent "
                   "per robot, recorder)" if runner == "run" else "`swarm sim` (in-process reference runner)")
    commit = git_commit(src, out_dir)
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    L = []
    L.append("# Reproducing the paper: figures and claims")
    L.append("")
    L.append("Generated by `swarm report" + (" --runner sim" if runner == "sim" else "")
             + (" --quick" if quick else "") + "` (`report/plot.py` draws the figures and writes "
             "this page from the runs' `log.csv` and `summary.json`). Do not edit by hand.")
    L.append("")
    L.append(f"- Commit: `{commit}`")
    L.append(f"- Runner: {runner_text}")
    L.append(f"- Date: {date}")
    L.append("- Mode: " + ("**quick** (shipped scenarios capped at 5 s, sweep sides 0.5, 1.5, 3.0 m "
                           "for 10 s; claims computed the same way and may FAIL)" if quick else "full"))
    failed = [r.name for r in shipped + sweep_runs + study_runs if not r.ok]
    L.append(f"- Runs: {len(shipped)} shipped scenarios, {len(sweep_runs)} sweep runs, "
             f"{len(study_runs)} saturation study runs (always `swarm sim`)"
             + (f"; **failed: {', '.join(failed)}**" if failed else "; all ended normally"))
    L.append("")

    L.append("## Claims")
    L.append("")
    L.append("| # | claim of the paper | measured | verdict |")
    L.append("|---|---|---|---|")
    for k, c in enumerate(claim_rows, 1):
        L.append(f"| C{k} | {c.text} | {c.measured} | **{'PASS' if c.passed else 'FAIL'}** |")
    L.append("")
    L.append("How each is measured: C1 `min_lambda2` of every summary (λ2 of the weighted "
             "Laplacian at every tick) and `disconnected_ticks`; C2 `edges_broken` = pairs with "
             "w > 0 at tick 0 that reach w = 0 at some tick; C3 the minimum of the logged `det_m` "
             "over the last 40 s of experiment 1 (the whole run when shorter); C4 `final_det_m` of "
             "experiment 2; C5 `min_pair_distance` and `collisions` (ticks with a pair closer than "
             "r) of every summary; C6 `centroid_error` = |mean final position − mean goal|; C7 "
             "`goal_hull_distance` = farthest final position outside the goals' convex hull; C8 "
             "final positions from the last log row; C9 `max_final_goal_error` of each sweep run "
             "(reached: < 1e-2 m; missed: > 0.05 m); C10–C15 the saturation study below: C10 "
             "`disconnected_ticks`, `min_lambda2` and `guard_infeasible_ticks` of every run with "
             "the guard, C11–C12 `centroid_error`, C13–C15 `settled` (and `chatter`, the mean "
             "|u(k) − u(k−1)| over the last 10 % of the run). C11 and C13 state the paper's "
             "continuous-time result where the default discrete loop is known not to keep it "
             "(docs/controllers.md): FAIL is the expected verdict there.")
    L.append("")

    L.append("## Figures")
    L.append("")
    captions = {
        "fig2_motivating.png": "**Fig. 2 (section III).** Left: the λ2-maximizing law pulls every "
        "robot inside the ρ1 circle (green) around robot 1, held at (0.5, 0.5). Right: from the "
        "same start the bounded controller takes the robots to goals (stars) outside it.",
        "fig4_experiment1.png": "**Fig. 4 (experiment 1).** Robot 4 drives a circle; robots 1–3 "
        "(kf = 0) move only to keep det M ≥ ᾱ = 20 and to avoid collisions.",
        "fig5_experiment2.png": "**Fig. 5 (experiment 2).** Four unicycles to a square formation "
        "while keeping connectivity and avoiding collisions; det M rises from its small start value "
        "and ends below N^(N−1) = 64.",
    }
    for name in ["fig2_motivating.png", "fig4_experiment1.png", "fig5_experiment2.png"]:
        if name in figures:
            L.append(captions[name])
            L.append("")
            L.append(f"![{name}]({name})")
        else:
            L.append(f"{name}: not drawn (run failed).")
        L.append("")

    L.append("## Formation sweep")
    L.append("")
    L.append("Four single integrators from a slightly irregular square of side 1.0 m about the "
             "origin to the square of side s (robot k to corner k); Table I ranges ρ1 = 0.7 m, "
             "ρ2 = 2.3 m, kc = 1, kf = 1, ka = 0.1, R = 0.7 m, r = 0.4 m, α = 0, v_max = 0.5 m/s, "
             f"100 Hz, {fmt(sweep_runs[0].scenario['duration']) if sweep_runs else '?'} s. "
             "Scenario files: " + ", ".join(f"[`{display_path(r.entry['scenario'], src, out_dir)}`]"
                                             f"({rel(r.entry['scenario'], out_dir)})" for r in sweep_runs)
             + ".")
    L.append("")
    table, sides = sweep_table(sweep_runs)
    L.append("| side s [m] | " + " | ".join(label.replace("$", "").replace(r"\lambda_2", "λ2")
                                             .replace(r"\bar\alpha", "ᾱ") for _, _, label in SWEEP_LINES)
             + " |")
    L.append("|---" * (len(SWEEP_LINES) + 1) + "|")
    for s in sides:
        cells = []
        for c, a, _ in SWEEP_LINES:
            e = table.get((c, a), {}).get(s)
            cells.append("failed" if e is None else fmt(e) + (" ✓" if e < REACHED else ""))
        L.append(f"| {fmt(s)} | " + " | ".join(cells) + " |")
    L.append("")
    L.append("Final formation error max_k |x_k − x_dk| in metres; ✓: reached (< 1e-2 m).")
    L.append("")
    if "sweep.png" in figures:
        L.append("![sweep.png](sweep.png)")
        L.append("")

    L.append("## Saturation and the guard")
    L.append("")
    L.append("Every shipped scenario at 100 Hz and 1 kHz, in four ways of meeting the speed limits "
             "(issue 16; docs/controllers.md): per-robot clipping (the default), the same with the "
             "discrete connectivity guard (`guard: {}`), common saturation with the guard "
             "(`limits: {saturation: common}`), and that with the guard's descent condition "
             "(`guard: {descent: true}`); then without limits, with and without the guard. "
             "Always run in-process (`swarm sim`): the distributed "
             "processes do not apply the factor yet. Scenario files: `study/*.yaml`.")
    L.append("")
    L.append("Each cell: centroid error [m] / settled / chatter [m/s] / ticks the guard shortened "
             "for D (all shortened ticks), and the ticks with λ2 ≤ 0 where connectivity was lost.")
    L.append("")
    L.extend(study_table(study_runs, STUDY_MODES))
    L.append("")
    L.append("The same without the scenario's speed limits (a 100 Hz step can then jump the "
             "barrier; the guard's job):")
    L.append("")
    L.extend(study_table(study_runs, STUDY_UNLIMITED))
    L.append("")

    L.append("## Runs")
    L.append("")
    L.append("| run | scenario file | wall [s] | status | min λ2 | min det M | final det M | min pair [m] "
             "| collisions | edges broken / at start | max goal error [m] | centroid error [m] | hull distance [m] |")
    L.append("|---" * 13 + "|")
    for r in shipped:
        f = r.entry["scenario"]
        v = r.value
        L.append(f"| {r.name} | [`{display_path(f, src, out_dir)}`]({rel(f, out_dir)}) | "
                 f"{r.entry['wall_s']:.1f} | {r.entry['status']} | {fmt(v('min_lambda2'))} | "
                 f"{fmt(v('min_det_m'))} | {fmt(v('final_det_m'))} | {fmt(v('min_pair_distance'))} | "
                 f"{fmt(v('collisions'))} | {fmt(v('edges_broken'))} / {fmt(v('edges_at_start'))} | "
                 f"{fmt(v('max_final_goal_error'))} | {fmt(v('centroid_error'))} | "
                 f"{fmt(v('goal_hull_distance'))} |")
    if sweep_runs:
        wall = sum(r.entry["wall_s"] for r in sweep_runs)
        L.append(f"| sweep ({len(sweep_runs)} runs) | `sweep/*.yaml` | {wall:.1f} | "
                 f"{sum(r.ok for r in sweep_runs)} ok | "
                 f"{fmt(min((r.value('min_lambda2') for r in sweep_runs if r.summary), default=None))} | "
                 "| | "
                 f"{fmt(min((r.value('min_pair_distance') for r in sweep_runs if r.summary), default=None))} | "
                 f"{fmt(sum(r.value('collisions') or 0 for r in sweep_runs))} | | | | |")
    L.append("")
    L.append("Each run's files: `runs/NAME/log.csv`, `runs/NAME/summary.json` and "
             "`runs/NAME/processes/*.log` (sweep: `sweep/runs/NAME/`). In the repository only "
             "the summaries are kept; `swarm report` writes the per-tick logs again.")
    L.append("")

    L.append("## Scenario files and key parameters")
    L.append("")
    if quick:
        L.append("Quick mode ran shortened copies (in `quick-scenarios/`) of the shipped files.")
        L.append("")
    L.append("| scenario | file | model | controller | N | kc | kf | ka | ᾱ | ρ1 [m] | ρ2 [m] | R [m] | r [m] "
             "| v_max [m/s] | rate [Hz] | duration [s] |")
    L.append("|---" * 16 + "|")
    for r in shipped:
        p, s = r.params, r.scenario
        f = r.entry["scenario"]
        src_note = ""
        if r.entry["source"] != f:
            src_note = f" (from `{display_path(r.entry['source'], src, out_dir)}`)"
        L.append(f"| {r.name} | [`{display_path(f, src, out_dir)}`]({rel(f, out_dir)}){src_note} | "
                 f"{s['model']} | {s['controller']} | {len(r.ids)} | {p['kc']} | {p['kf']} | {p['ka']} | "
                 f"{p['alpha_bar']} | {p['rho1']} | {p['rho2']} | {p['R']} | {p['r']} | "
                 f"{s.get('limits', {}).get('v_max', '∞')} | {s.get('rate', 100)} | {s['duration']} |")
    L.append("")

    L.append("## Connectivity and closest pair, per run")
    L.append("")
    for r in shipped:
        name = conn_figs.get(r.name)
        L.append(f"### {r.name}")
        L.append("")
        L.append(f"![{name}]({name})" if name else f"{r.name}: no log (run failed).")
        L.append("")
    return "\n".join(L)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--manifest", required=True, help="DIR/manifest.json written by swarm report")
    args = ap.parse_args()
    with open(args.manifest) as f:
        manifest = json.load(f)
    out_dir = manifest["out_dir"]
    all_runs = [Run(e) for e in manifest["runs"]]
    shipped = [r for r in all_runs if r.group == "shipped"]
    sweep_runs = [r for r in all_runs if r.group == "sweep"]
    study_runs = [r for r in all_runs if r.group == "study"]
    runs = {r.name: r for r in shipped}

    figures = set()
    for name, draw in [("fig2_motivating.png", fig2), ("fig4_experiment1.png", fig4),
                       ("fig5_experiment2.png", fig5)]:
        if draw(runs, out_dir):
            figures.add(name)
    if sweep_runs:
        sweep_figure(sweep_runs, out_dir)
        figures.add("sweep.png")
    conn = {}
    for r in shipped:
        name = connectivity_figure(r, out_dir)
        if name:
            conn[r.name] = name

    rows = claims(runs, shipped, sweep_runs) + study_claims(study_runs)
    text = page(manifest, runs, shipped, sweep_runs, study_runs, rows, figures, conn)
    with open(os.path.join(out_dir, "README.md"), "w") as f:
        f.write(text + "\n")
    passed = sum(c.passed for c in rows)
    print(f"plot.py: {len(figures) + len(conn)} figures, {passed}/{len(rows)} claims PASS",
          file=sys.stderr)


if __name__ == "__main__":
    main()
