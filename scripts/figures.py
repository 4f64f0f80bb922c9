#!/usr/bin/env python3
"""The docs' tables of measured results, generated from the JSON that nac-sim's commands write.

    scripts/figures.py run [NAME ...]     run the commands, write docs/figures/NAME.json, render
    scripts/figures.py render             write every table into the docs from docs/figures/
    scripts/figures.py check [--fresh]    the docs hold exactly what the JSON renders; with
                                          --fresh the deterministic figures are run again and
                                          must match the JSON (distances, goldens, medians)
    scripts/figures.py list               the figures, their commands and where they appear
    scripts/figures.py selftest           the check catches a table edited by hand and a moved
                                          figure (on copies)

Options: --nac-sim BIN (default target/release/nac-sim), --python PY (an interpreter with the
nac_sim package and pycma, for `pycma`; with mujoco, for `bench_mujoco`), --robot-data DIR
(example-robot-data's share folder, for `arms`).

A table sits in a Markdown file between `<!-- figure: NAME -->` and `<!-- /figure -->`; its
last line names the JSON it was made from and the commit, machine and date that JSON was
measured at. Only the standard library is used.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Optional

ROOT = Path(__file__).resolve().parents[1]
FIGURES_DIR = ROOT / "docs" / "figures"
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"(<!-- figure: (?P<name>[a-z_0-9]+) -->\n)(?P<body>.*?)(<!-- /figure -->)", re.S)

#: Keys whose values depend on the machine or the clock, left out of the fresh comparison.
VOLATILE_KEYS = {"wall_s", "threads", "wall_time_s", "elapsed_s"}
#: Report lines that depend on the machine or the clock.
VOLATILE_LINES = re.compile(r"^\s*(wall time)\b|, \d+ threads?$")


# ---------------------------------------------------------------------------------------------
# Running commands


@dataclass
class Context:
    """Where the commands run and with what."""

    nac_sim: Path
    python: Optional[str]
    robot_data: Optional[Path]
    work: Path
    corpus: Optional[Path] = None
    commands: list = field(default_factory=list)

    def execute(self, args: list[str], cwd: Path, program: Optional[list[str]] = None,
                env: Optional[dict] = None) -> tuple[subprocess.CompletedProcess, str]:
        """Runs `nac-sim ARGS` (or `program ARGS`) in `cwd` with `env` added to the environment,
        recording the command with this machine's paths named ($ROBOT_DATA, …); returns the
        finished process and the command as shown."""
        cwd.mkdir(parents=True, exist_ok=True)
        command = (program or [str(self.nac_sim)]) + [str(a) for a in args]
        shown = " ".join([f"{k}={v}" for k, v in (env or {}).items()]
                         + ["nac-sim" if program is None else Path(program[-1]).name] + [str(a) for a in args])
        for path, name in ((self.robot_data, "$ROBOT_DATA"), (self.corpus, "$CORPUS"), (self.python, "$PYTHON")):
            if path:
                shown = shown.replace(str(path), name)
        self.commands.append(shown.replace(str(self.work) + "/", "").replace(str(ROOT) + "/", ""))
        print(f"  $ {shown}", file=sys.stderr)
        out = subprocess.run(command, cwd=cwd, capture_output=True, text=True,
                             env={**os.environ, **{k: str(v) for k, v in (env or {}).items()}})
        return out, shown

    def run(self, args: list[str], cwd: Optional[Path] = None, program: Optional[list[str]] = None,
            env: Optional[dict] = None) -> str:
        """Runs `nac-sim ARGS` (or `program ARGS`) in `cwd` (see `execute`); returns its standard
        output, and fails the figure on a non-zero exit."""
        cwd = cwd or self.work
        out, shown = self.execute(args, cwd, program, env)
        if out.returncode != 0:
            raise SystemExit(f"figures: `{shown}` failed ({out.returncode}):\n{out.stderr[-2000:]}")
        return out.stdout.replace(str(cwd) + "/", "")

    def attempt(self, args: list[str], cwd: Path) -> tuple[int, str, str]:
        """Runs `nac-sim ARGS` in `cwd` like `run`, but returns (exit code, stdout, stderr), the
        corpus's folder shown as $CORPUS, instead of failing on a non-zero exit."""
        out, _ = self.execute(args, cwd)

        def clean(text: str) -> str:
            text = text.replace(str(cwd) + "/", "")
            return text.replace(str(self.corpus), "$CORPUS") if self.corpus else text

        return out.returncode, clean(out.stdout), clean(out.stderr)

    def json(self, path: Path) -> Any:
        return json.loads(path.read_text(encoding="utf-8"))


def stamp() -> dict:
    """The commit, machine and date a figure is measured at."""

    def git(*args: str) -> str:
        out = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True)
        return out.stdout.strip() if out.returncode == 0 else ""

    commit = git("rev-parse", "--short=10", "HEAD") or "unknown"
    # "+changes": the code measured differs from the commit (edits of docs and of this script
    # change no figure).
    code = re.compile(r"^(src/|vendor/|urdf/|assets/demo|python/src/|python/nac_sim/|scripts/mujoco_swing.py|Cargo\.)")
    changed = [l for l in git("status", "--porcelain", "--untracked-files=no").splitlines() if code.match(l[3:])]
    cpu = ""
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in Path("/proc/cpuinfo").read_text().splitlines() if l.startswith("model name"))
    except (OSError, StopIteration):
        cpu = platform.processor() or platform.machine()
    return {
        "commit": commit + ("+changes" if changed else ""),
        "machine": f"{os.cpu_count()} × {cpu}",
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d"),
    }


# ---------------------------------------------------------------------------------------------
# Formatting


def f(x: Any, digits: int = 2) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    return f"{x:.{digits}f}"


def table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def compare_table(c: dict) -> str:
    label = c["score"]
    rows = []
    for r in c["rows"]:
        q = r["final_score"]
        b = r["best_score"]

        def reached(ep, n):
            return f"{'—' if ep is None else int(round(ep))} ({n}/{r['runs'] - r['failed']})"

        rows.append([
            r["algorithm"], str(r["rollouts"]), f"{r['failed']}/{r['runs']}",
            f"{f(q[1])} [{f(q[0])}, {f(q[2])}]", f"{f(b[1])} [{f(b[0])}, {f(b[2])}]",
            reached(r["episodes_to_50"], r["reached_50"]), reached(r["episodes_to_90"], r["reached_90"]),
        ])
    return table(["algorithm", "rollouts/update", "failed", f"final {label}: median [IQR]", f"best {label}: median [IQR]",
                  "episodes to 50 %", "episodes to 90 %"], rows)


def figure_value(bench: dict, name: str) -> dict:
    for fig in bench["figures"]:
        if fig["name"] == name:
            return fig
    raise KeyError(name)


# ---------------------------------------------------------------------------------------------
# The figures


@dataclass
class Figure:
    name: str
    what: str
    make: Callable[[Context], dict]
    render: Callable[[dict], str]
    #: Re-run by `check --fresh` (deterministic, and quick enough for CI).
    fresh: bool = False
    #: Needs --python, --robot-data or MuJoCo.
    needs: tuple = ()
    #: The parts of `data` that are deterministic (compared by `check --fresh`).
    stable: Callable[[dict], Any] = lambda data: data


FIGURES: dict[str, Figure] = {}


def figure(name: str, what: str, fresh: bool = False, needs: tuple = (), stable=None):
    def register(render):
        def wrap(make):
            FIGURES[name] = Figure(name, what, make, render, fresh, needs, stable or (lambda d: strip_volatile(d)))
            return make
        return wrap
    return register


def strip_volatile(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: strip_volatile(v) for k, v in value.items() if k not in VOLATILE_KEYS}
    if isinstance(value, list):
        return [strip_volatile(v) for v in value]
    if isinstance(value, str) and "\n" in value:
        return "\n".join(l for l in value.splitlines() if not VOLATILE_LINES.search(l))
    return value


# --- the default run (README) ---------------------------------------------------------------

def render_baseball_run(d: dict) -> str:
    lines = [l for l in d["stdout"].splitlines() if not l.lstrip().startswith("summary ")]
    return "```\n$ nac-sim baseball\n" + "\n".join(lines) + "\n```"


@figure("baseball_run", "the default `baseball` run's report", fresh=True)(render_baseball_run)
def make_baseball_run(ctx: Context) -> dict:
    out = ctx.run(["baseball", "--summary", "summary.json"], cwd=ctx.work / "baseball")
    summary = ctx.json(ctx.work / "baseball" / "summary.json")
    summary.pop("curve", None)
    return {"stdout": out, "summary": summary}


# --- the imitation swing ---------------------------------------------------------------------

def render_swing(d: dict) -> str:
    s = d["summary"]
    rows = [
        ["flight distance", f"{f(s['flight_distance_m'])} m ({'fair' if s['fair'] else 'foul'})"],
        ["exit speed", f"{f(s['exit_speed_mps'])} m/s"],
        ["launch angle, spray", f"{f(s['launch_angle_deg'], 1)}°, {f(s['spray_angle_deg'], 1)}°"],
        ["spin", f"{f(-s['backspin_rpm'], 0)} rpm topspin, {f(s['sidespin_rpm'], 0)} rpm sidespin" if s["backspin_rpm"] < 0
         else f"{f(s['backspin_rpm'], 0)} rpm backspin, {f(s['sidespin_rpm'], 0)} rpm sidespin"],
        ["bat speed at impact", f"{f(s['bat_speed_mps'])} m/s, {f(s['impact_from_knob_m'], 3)} m from the knob"],
        ["contact", f"at {f(s['contact_time_s'], 3)} s, collision efficiency {f(s['collision_efficiency'], 3)}, COR {f(s['cor'], 3)}"],
        ["hang time, apex", f"{f(s['hang_time_s'])} s, {f(s['apex_m'])} m"],
        ["joints", f"≤ {f(s['max_joint_speed_ratio'])} of their speed limits, {s['joint_limit_hits']} limit hits"],
        ["physics steps", str(s["physics_steps"])],
    ]
    return table(["figure", "value"], rows)


@figure("swing_imitation", "the imitation swing's figures", fresh=True)(render_swing)
def make_swing(ctx: Context) -> dict:
    ctx.run(["swing", "--no-rrd", "--summary", "swing.json"])
    return {"summary": ctx.json(ctx.work / "swing.json")}


# --- the flight model against measured balls -------------------------------------------------

MPH = 0.44704
#: Batted balls with their published distances and conditions (sources beside each).
BALLS = [
    {"label": "D. Ortiz, 1 May 2006: 120.7 mph, 37.7°, standard conditions (Hit Tracker, G. Rybarczyk; Boston Globe, 2 May 2006)",
     "mph": 120.7, "angle": 37.7, "air": {}, "measured_ft": 460},
    {"label": "N. Arenado, Coors Field (1580 m), 17 Sep 2016: 103.9 mph, 35° (Statcast's projected distance, MLB.com)",
     "mph": 103.9, "angle": 35.0, "air": {"atmosphere": {"elevation_m": 1580.0}}, "measured_ft": 444},
]


def backspin(angle: float) -> float:
    """Nathan's trajectory calculator's default backspin for a launch angle (a TrackMan fit)."""
    return -763.0 + 120.0 * angle


def render_flight(d: dict) -> str:
    rows = []
    for ball in d["balls"]:
        ft = ball["summary"]["carry_ft"]
        rows.append([ball["label"], f"{ball['measured_ft']} ft", f"{ft:.0f} ft ({100 * (ft / ball['measured_ft'] - 1):+.1f} %)"])
    best = max(d["extreme"], key=lambda b: b["summary"]["carry_ft"])
    rows.append(["122.4 mph at the best angle, 75 °F, sea level (the calculator's extreme: \"a bit less than 515 ft\")",
                 "≈ 515 ft", f"{best['summary']['carry_ft']:.0f} ft at {best['angle']:.0f}°"])
    lift, no_lift = (x["summary"]["carry_ft"] for x in d["lift"])
    rows.append(["100 mph, 28°, 2600 rpm: with / without Magnus lift", "—",
                 f"{lift:.0f} / {no_lift:.0f} ft ({100 * (lift / no_lift - 1):+.0f} %)"])
    return table(["batted ball", "measured", "nac-sim"], rows)


@figure("flight_measured", "the flight model against measured batted balls", fresh=True)(render_flight)
def make_flight(ctx: Context) -> dict:
    def fly(mph, angle, air, spin=None, extra=()):
        config = ctx.work / "air.json"
        config.write_text(json.dumps({"air": air}))
        out = ctx.work / "flight.json"
        ctx.run(["flight", "--speed", f"{mph * MPH:.6f}", "--launch-angle", str(angle),
                 "--backspin-rpm", f"{backspin(angle) if spin is None else spin:.6f}", "--config", config,
                 "--summary", out, *extra])
        return ctx.json(out)

    balls = [dict(b, summary=fly(b["mph"], b["angle"], b["air"])) for b in BALLS]
    warm = {"atmosphere": {"temperature_c": 23.9, "elevation_m": 0.0}}
    extreme = [{"angle": a, "summary": fly(122.4, float(a), warm)} for a in range(20, 36)]
    lift = [{"summary": fly(100.0, 28.0, {}, 2600.0)}, {"summary": fly(100.0, 28.0, {}, 2600.0, ["--no-lift"])}]
    return {"balls": balls, "extreme": extreme, "lift": lift}


# --- comparisons of learners -----------------------------------------------------------------

def compare_data(ctx: Context, args: list[str], out: str) -> dict:
    ctx.run(["compare", *args, "--out", out])
    c = ctx.json(ctx.work / out / "compare.json")
    for row in c["rows"]:
        row.pop("band", None)
    return {"compare": c}


def render_compare(command: str):
    def render(d: dict) -> str:
        c = d["compare"]
        text = f"```sh\n{command}\n```\n\n" + compare_table(c)
        ref = c.get("reference")
        best = c.get("best_of_all")
        if ref is not None:
            text += f"\n\nThe targets of \"episodes to X %\" are measured against `--reference` {ref}."
        elif best is not None:
            text += f"\n\nThe targets of \"episodes to X %\" are measured against the best of the runs compared, {f(best)}."
        return text
    return render


BASEBALL_COMPARE = ["--task", "baseball", "--seeds", "10", "--episodes", "600", "--reference", "27.07"]


@figure("compare_baseball", "baseball, 10 seeds × 600 episodes per learner", fresh=True)(
    render_compare("nac-sim compare " + " ".join(BASEBALL_COMPARE)))
def make_compare_baseball(ctx: Context) -> dict:
    data = compare_data(ctx, BASEBALL_COMPARE, "compare_baseball")
    shutil.copyfile(ctx.work / "compare_baseball" / "compare.png", ROOT / "assets" / "screenshots" / "compare_baseball.png")
    return data


LONG_COMPARE = ["--task", "baseball", "--seeds", "5", "--episodes", "3000"]


@figure("compare_baseball_long", "baseball, 5 seeds × 3000 episodes per learner (about 13 min on 2 cores; not re-run in CI)")(
    render_compare("nac-sim compare " + " ".join(LONG_COMPARE) + " --out compare_baseball_long"))
def make_compare_long(ctx: Context) -> dict:
    return compare_data(ctx, LONG_COMPARE, "compare_baseball_long")


TOY_COMPARE = ["--task", "toy", "--seeds", "10"]


@figure("compare_toy", "the motor-primitive toy, 10 seeds", fresh=True)(render_compare("nac-sim compare " + " ".join(TOY_COMPARE)))
def make_compare_toy(ctx: Context) -> dict:
    return compare_data(ctx, TOY_COMPARE, "compare_toy")


# --- the paper's claims, measured -----------------------------------------------------------

def convergence(r: dict, unit: str) -> str:
    n = len(r["runs"])
    text = f"{r['algorithm']} at α = {r['alpha']:g}: {r['reached']}/{n} within the budget of {r['budget']:g} {unit}"
    if r["median"] is not None:
        text += f", median {r['median']:g} {unit}"
    if r["max_reached"] is not None:
        text += f" (slowest {r['max_reached']:g})"
    return text


def render_claims(d: dict) -> str:
    k = d["cartpole"]["extra"]
    gain = ", ".join(f"{x:.2f}" for x in k["optimal_gain"])
    paper = ", ".join(f"{x:g}" for x in k["paper_gain"])
    worst = max(abs(a / b - 1) for a, b in zip(k["optimal_gain"], k["paper_gain"]))
    learned = ", ".join(f"{x:.2f}" for x in d["cartpole"]["final_parameters"][:4])
    rows = [["Fig. 3: optimal cart-pole gain K ≈ [" + paper + "]",
             f"Riccati: [{gain}] (≤ {100 * worst:.1f} % from the paper's) with a point-mass pole, zero-order hold at 60 Hz, "
             f"γ = 0.99, u = Kx, θ > 0 when the pole leans towards −x; `nac-sim cartpole` learns [{learned}] "
             f"({100 * k['final_gain_error']:.1f} % from it) and is within 5 % after {k['converged_at_simulated_s'] / 60:.1f} simulated min"],
            ["Fig. 3: NAC under 10 min, vanilla over 2 h",
             f"{len(d['bench_cartpole'][0]['runs'])} random initial gains K*∘U(0.5, 1.5), simulated minutes to within 5 % of K*: "
             + "; ".join(convergence(r, "min") for r in d["bench_cartpole"])]]
    for t in d["bench_toy"]:
        a, b = t["results"]
        ratio = f" ({b['median'] / a['median']:.0f}×)" if a["median"] and b["median"] else ""
        rows.append([f"Fig. 4: eNAC < 10³ episodes, GPOMDP ~10⁶ (cost within {100 * t['threshold']:g} % of the possible improvement)",
                     "; ".join(convergence(r, "episodes") for r in t["results"]) + ratio])
    return ("```sh\nnac-sim cartpole --summary k.json; nac-sim bench cartpole --summary c.json; nac-sim bench toy --summary t.json\n```\n\n"
            + table(["claim", "measured here"], rows))


@figure("claims", "the paper's Fig. 3 and Fig. 4 claims, measured (about 10 min; not re-run in CI)")(render_claims)
def make_claims(ctx: Context) -> dict:
    ctx.run(["cartpole", "--no-rrd", "--summary", "k.json"])
    ctx.run(["bench", "cartpole", "--summary", "c.json"])
    ctx.run(["bench", "toy", "--summary", "t.json"])
    cartpole = ctx.json(ctx.work / "k.json")
    cartpole.pop("curve", None)
    return {"cartpole": cartpole, "bench_cartpole": ctx.json(ctx.work / "c.json"), "bench_toy": ctx.json(ctx.work / "t.json")}


# --- pycma on the same problem ---------------------------------------------------------------

def render_pycma(d: dict) -> str:
    runs = d["runs"]

    def quartiles(values):
        v = sorted(values)

        def q(p):
            x = p * (len(v) - 1)
            i = int(math.floor(x))
            return v[i] + (v[min(i + 1, len(v) - 1)] - v[i]) * (x - i)

        return f"{f(q(0.5))} [{f(q(0.25))}, {f(q(0.75))}]"

    ours = d["nac_sim_cmaes"]
    rows = [
        ["pycma 4.5 through `evaluate_batch`", quartiles([r["final_mean_m"] for r in runs]), quartiles([r["best_m"] for r in runs])],
        ["nac-sim's CMA-ES (`compare_baseball` above)", f"{f(ours['final_score'][1])} [{f(ours['final_score'][0])}, {f(ours['final_score'][2])}]",
         f"{f(ours['best_score'][1])} [{f(ours['best_score'][0])}, {f(ours['best_score'][2])}]"],
    ]
    return ("```sh\nfor seed in $(seq 1 10); do python python/examples/cma_swing.py 600 $seed; done\n```\n\n"
            + table([f"{len(runs)} seeds × 600 swings", "final mean swing (m): median [IQR]", "best mean swing (m): median [IQR]"], rows))


@figure("pycma", "pycma against nac-sim's CMA-ES on the same θ", needs=("python",))(render_pycma)
def make_pycma(ctx: Context) -> dict:
    runs = []
    for seed in range(1, 11):
        out = ctx.work / f"pycma_{seed}.json"
        ctx.run([str(ROOT / "python/examples/cma_swing.py"), "600", str(seed), "--json", str(out)], program=[ctx.python])
        runs.append(ctx.json(out))
    compare = json.loads((FIGURES_DIR / "compare_baseball.json").read_text())["data"]["compare"]
    cmaes = next(r for r in compare["rows"] if r["algorithm"] == "cmaes")
    return {"runs": runs, "nac_sim_cmaes": cmaes}


# --- the full-body batter against measured hitters ------------------------------------------

#: Welch, Banks, Cook & Draovitch 1995 (J. Orthop. Sports Phys. Ther. 22:193), professional
#: hitters: peak hip and shoulder angular speeds, in that order, then the bat's linear speed.
WELCH = {"pelvis_dps": 714.0, "shoulders_dps": 937.0, "bat_mps": 31.0}
BATTER_EPISODES = 1600
BATTER_RUNS = [("hitter", "from the hitter's demonstration (the default)"),
               ("arc", "from the plain arc (`scene.demo_turns: []`)"),
               ("strong", "from the hitter's demonstration, every joint twice as strong")]


def batter_limits() -> dict:
    """The batter's joints' URDF limits: {joint: (effort N·m, velocity rad/s)}."""
    text = (ROOT / "urdf" / "batter.urdf").read_text(encoding="utf-8")
    return {m.group(1): (float(m.group(2)), float(m.group(3))) for m in re.finditer(
        r'<joint name="([a-z_]+)" type="revolute">.*?<limit [^>]*effort="([0-9.]+)" velocity="([0-9.]+)"', text, re.S)}


def episodes_to(curve: list, share: float) -> Optional[int]:
    """The first episode count at which the mean swing carried `share` of the run's final distance."""
    goal = share * curve[-1]["distance_m"]
    return next((c["episodes"] for c in curve if c["distance_m"] >= goal), None)


def render_batter(d: dict) -> str:
    runs = [d["runs"][k] for k, _ in BATTER_RUNS]
    welch_hit = d["welch_blow"]

    def peak(run, link):
        p = next(p for p in run["summary"]["final_swing"]["sequence"] if p["link"] == link)
        contact = run["summary"]["final_swing"]["contact_time_s"]
        return p, contact

    def speed(run, link):
        p, contact = peak(run, link)
        lead = round(1000 * (contact - p["time_s"]))
        when = f"{lead} ms before contact" if lead > 0 else "at contact" if lead == 0 else f"{-lead} ms after contact"
        return f"{math.degrees(p['peak_speed_radps']):.0f}°/s, {when}"

    def hill_power_bound(run, joint, curvature):
        """The largest power the joint's Hill law allows (W): effort × speed limit × the peak of
        x (1 − x) / (1 + x / κ) over x = ω / ω_max."""
        effort, velocity = run["limits"][joint]
        shape = max(x * (1 - x) / (1 + x / curvature) for x in (i / 10000 for i in range(10001)))
        return effort * velocity * shape

    def power(run):
        joints = run["summary"]["final_swing"]["joints"]
        names = run["joint_names"]
        k = max(range(len(joints)), key=lambda i: joints[i]["peak_power_w"])
        bound = hill_power_bound(run, names[k], run["hill_curvature"])
        return (f"{joints[k]['peak_power_w']:.0f} W at `{names[k]}` ({100 * joints[k]['peak_power_w'] / bound:.0f} % of "
                f"its Hill bound); all 18: {sum(j['peak_power_w'] for j in joints):.0f} W")

    def order(run):
        """The peaks in time, those at the same time joined by `=`."""
        seq = sorted(run["summary"]["final_swing"]["sequence"], key=lambda p: p["time_s"])
        names = {"pelvis": "pelvis", "upper_trunk": "trunk", "lead_upper_arm": "lead arm", "bat": "bat"}
        groups: list = []
        for p in seq:
            if groups and abs(p["time_s"] - groups[-1][0]) < 1e-9:
                groups[-1][1].append(names[p["link"]])
            else:
                groups.append((p["time_s"], [names[p["link"]]]))
        text = " → ".join(" = ".join(g) for _, g in groups)
        ordered = [p["link"] for p in seq] == ["pelvis", "upper_trunk", "lead_upper_arm", "bat"]
        return text + (" (in order)" if ordered and len(groups) == 4 else
                       " (in order, the later ones still speeding up at contact)" if ordered else " (out of order)")

    def swing(run, key, fmt):
        return fmt(run["summary"]["final_swing"][key])

    def square(run):
        s = run["blow"]["impact"]
        return f"{s['exit_speed_mps']:.1f} m/s (q = {s['collision_efficiency']:.3f})"

    rows = [
        ["peak pelvis speed", f"{WELCH['pelvis_dps']:.0f}°/s (hips)", *[speed(r, "pelvis") for r in runs]],
        ["peak upper-trunk speed", f"{WELCH['shoulders_dps']:.0f}°/s (shoulders)", *[speed(r, "upper_trunk") for r in runs]],
        ["peak lead upper-arm speed", "—", *[speed(r, "lead_upper_arm") for r in runs]],
        ["peak bat angular speed", "—", *[speed(r, "bat") for r in runs]],
        ["order of the peaks", "hips → shoulders → bat", *[order(r) for r in runs]],
        ["bat speed at contact", f"{WELCH['bat_mps']:.0f} m/s", *[swing(r, "bat_speed_mps", lambda v: f"{v:.1f} m/s") for r in runs]],
        ["exit speed, square blow on the tee (nac-sim's impact)",
         f"{welch_hit['impact']['exit_speed_mps']:.1f} m/s (q = {welch_hit['impact']['collision_efficiency']:.3f})",
         *[square(r) for r in runs]],
        ["exit speed, the simulated swing", "—", *[swing(r, "exit_speed_mps", lambda v: f"{v:.1f} m/s") for r in runs]],
        ["launch, backspin", "—", *[f"{r['summary']['final_swing']['launch_angle_deg']:.1f}°, {r['summary']['final_swing']['backspin_rpm']:.0f} rpm" for r in runs]],
        ["carry (nac-sim's flight model)",
         f"{welch_hit['carry_m']:.0f} m at {welch_hit['launch']['launch_angle_deg']:.1f}°, {welch_hit['launch']['backspin_rpm']:.0f} rpm",
         *[f"{r['summary']['final_distance_m']:.1f} m (imitation {r['summary']['initial_distance_m']:.1f} m)" for r in runs]],
        ["episodes to 90 % of the final distance", "—",
         *[f"{episodes_to(r['summary']['curve'], 0.9)} of {r['summary']['episodes']}" for r in runs]],
        ["peak joint power: the largest, and the sum of the joints' peaks", "—", *[power(r) for r in runs]],
    ]
    header = ["", "Welch et al. 1995, professional hitters", *[f"nac-sim batter, learned {what}" for _, what in BATTER_RUNS]]
    return table(header, rows)


@figure("batter_hitters", "the full-body batter's learned swings beside Welch et al. 1995's hitters (about 8 min on 2 cores; not re-run in CI)")(render_batter)
def make_batter(ctx: Context) -> dict:
    runs = {}
    for name, _ in BATTER_RUNS:
        work = ctx.work / f"batter_{name}"
        work.mkdir(parents=True, exist_ok=True)
        learn = ["--episodes", str(BATTER_EPISODES), "--no-rrd", "--summary", "summary.json",
                 "--run-dir", "run", "--policy-out", "policy.json"]
        limits = batter_limits()
        if name == "hitter":
            ctx.run(["baseball", "--batter", "human", *learn], cwd=work)
        elif name == "strong":
            limits = {j: (2 * e, v) for j, (e, v) in limits.items()}
            strong = {"swing": {"scene": {"joint_limits": {j: {"effort": e, "velocity": v} for j, (e, v) in limits.items()}}}}
            (work / "strong.json").write_text(json.dumps(strong, indent=1))
            ctx.run(["baseball", "--batter", "human", "--config", "strong.json", *learn], cwd=work)
        else:
            config = json.loads(ctx.run(["baseball", "--batter", "human", "--print-config"], cwd=work))
            config["swing"]["scene"]["demo_turns"] = []
            (work / "arc.json").write_text(json.dumps(config, indent=1))
            ctx.run(["baseball", "--config", "arc.json", *learn], cwd=work)
        summary = ctx.json(work / "summary.json")
        summary["curve"] = [{"episodes": c["episodes"], "distance_m": c["distance_m"]} for c in summary["curve"]]
        final = summary["final_swing"]
        ctx.run(["flight", "--bat-speed", f"{final['bat_speed_mps']:.6f}", "--launch-angle", f"{final['launch_angle_deg']:.6f}",
                 "--backspin-rpm", f"{final['backspin_rpm']:.6f}", "--summary", "blow.json"], cwd=work)
        policy = ctx.json(work / "policy.json")
        runs[name] = {"summary": summary, "blow": ctx.json(work / "blow.json"), "joint_names": policy["joint_names"],
                      "limits": limits,
                      "hill_curvature": policy["swing"]["scene"]["actuators"]["torque_velocity"]["curvature"]}
    # Welch's bat speed, launched as the default run's learned swing.
    hitter = runs["hitter"]["summary"]["final_swing"]
    ctx.run(["flight", "--bat-speed", f"{WELCH['bat_mps']}", "--launch-angle", f"{hitter['launch_angle_deg']:.6f}",
             "--backspin-rpm", f"{hitter['backspin_rpm']:.6f}", "--summary", "welch.json"])
    return {"runs": runs, "welch_blow": ctx.json(ctx.work / "welch.json")}


# --- the arms --------------------------------------------------------------------------------

# (name, URDF in the share folder, end link, further options): the ten arms of tests/it/any_arm.rs,
# then PR2's right arm with the counterbalance spring its URDF leaves out.
ARMS = [
    ("UR5", "robots/ur_description/urdf/ur5_robot.urdf", "tool0"),
    ("Panda", "robots/panda_description/urdf/panda.urdf", "panda_hand"),
    ("xArm7", "robots/xarm_description/urdf/xarm7.urdf", "link_eef"),
    ("Jaco2", "robots/kinova_description/robots/kinova.urdf", "j2s6s200_end_effector"),
    ("Z1", "robots/z1_description/urdf/z1.urdf", "link06"),
    ("SO-100", "robots/so_arm_description/urdf/so100.urdf", "gripper"),
    ("SO-101", "robots/so_arm_description/urdf/so101.urdf", "gripper_link"),
    ("Talos left arm", "robots/talos_data/robots/talos_left_arm.urdf", "gripper_left_base_link"),
    ("human body, pelvis to hand", "robots/human_description/robots/human.urdf", "right_hand"),
    ("Tiago", "robots/tiago_description/robots/tiago.urdf", "arm_tool_link"),
    ("PR2 right arm, counterbalanced", "robots/pr2_description/urdf/pr2.urdf", "r_gripper_palm_link",
     ["--counterbalance", "r_shoulder_lift_joint=1"]),
]


def render_arms(d: dict) -> str:
    rows = []
    for arm in d["arms"]:
        s, p = arm["summary"], arm["policy"]
        a, b = s["initial_swing"], s["final_swing"]
        scene = p["swing"]["scene"]
        m = scene["mount_position"]
        ball_z = scene["tee_height"] + scene["ball_radius"]
        mount = math.sqrt(m[0] ** 2 + m[1] ** 2 + (m[2] - ball_z) ** 2)
        bat = arm["bat"]
        rows.append([
            f"{arm['name']} (`{arm['end_link']}`)", str(len(a["joints"])), bat["name"], f"{mount:.2f} m",
            f"{s['duration_s'] / s['duration_scale']:.2f} s", f"{a['bat_speed_mps']:.2f} m/s",
            f"{bat['length_m'] - a['impact_from_knob_m']:.3f} m", f"{a['flight_distance_m']:.2f} m",
            f"{b['flight_distance_m']:.2f} m ({b['flight_distance_m'] / a['flight_distance_m']:.2f}×)",
            f"{b['bat_speed_mps']:.2f} m/s (≤ {b['bat_speed_bound_mps']:.1f})",
        ])
    return table(["arm (end link)", "joints", "bat", "mount from ball", "demo", "demo bat speed", "contact from tip", "carry",
                  "after 300 episodes", "learned bat speed (bound)"], rows)


@figure("arms", "eleven arms of example-robot-data, 300 episodes each (about 5 min; not re-run in CI)", needs=("robot_data",))(render_arms)
def make_arms(ctx: Context) -> dict:
    data = ctx.robot_data
    arms = []
    for name, urdf, end_link, *options in ARMS:
        stem = name.split(",")[0].replace(" ", "_")
        cwd = ctx.work / "arms"
        out = ctx.run(["baseball", "--urdf", data / urdf, "--end-link", end_link,
                       "--package-path", f"example-robot-data={data}", "--episodes", "300", "--seed", "1", "--no-rrd",
                       "--run-dir", f"{stem}.run", "--policy-out", f"{stem}.policy.json", "--summary", f"{stem}.json",
                       *(options[0] if options else [])], cwd=cwd)
        bat_line = next(l.strip()[4:].strip() for l in out.splitlines() if l.strip().startswith("bat "))
        bat = {"name": bat_line.split(" (")[0], "length_m": float(bat_line.split("(")[1].split(" ")[0])}
        summary = ctx.json(cwd / f"{stem}.json")
        summary.pop("curve", None)
        arms.append({"name": name, "end_link": end_link, "bat": bat, "summary": summary,
                     "policy": {"swing": {"scene": ctx.json(cwd / f"{stem}.policy.json")["swing"]["scene"]}}})
    return {"arms": arms}


# --- the corpus's other arms -------------------------------------------------------------------

CORPUS_ARMS = ROOT / "tests" / "fixtures" / "corpus_arms.json"
LEARNED_RATIO = 1.5


def arm_outcome(arm: dict) -> str:
    """`learns`, `refused` or `short` (ran, but below LEARNED_RATIO or off the sweet spot)."""
    if arm["exit"] != 0:
        return "refused"
    s = arm["summary"]
    a, b = s["initial_swing"], s["final_swing"]
    ratio = b["flight_distance_m"] / a["flight_distance_m"] if a["flight_distance_m"] > 0 else 0.0
    return "learns" if ratio >= LEARNED_RATIO else "short"


def render_corpus_arms(d: dict) -> str:
    rows, counts = [], {"learns": 0, "refused": 0, "short": 0}
    for arm in d["arms"]:
        outcome = arm_outcome(arm)
        counts[outcome] += 1
        if arm["exit"] != 0:
            rows.append([f"{arm['name']} (`{arm['end_link']}`)", "", "refused", arm["refusal"].replace("|", "\\|")])
            continue
        a, b = arm["summary"]["initial_swing"], arm["summary"]["final_swing"]
        ratio = b["flight_distance_m"] / a["flight_distance_m"] if a["flight_distance_m"] > 0 else 0.0
        rows.append([f"{arm['name']} (`{arm['end_link']}`)", str(len(a["joints"])),
                     "learns" if outcome == "learns" else f"below {LEARNED_RATIO}×",
                     f"{a['flight_distance_m']:.2f} → {b['flight_distance_m']:.2f} m ({ratio:.2f}×), bat {b['bat_speed_mps']:.2f} m/s"])
    total = len(d["arms"])
    summary = (f"{total} arms: {counts['learns']} learn (≥ {LEARNED_RATIO}× in 300 episodes), "
               f"{counts['refused']} refused in one line, {counts['short']} below {LEARNED_RATIO}×.\n\n")
    return summary + table(["arm (end link)", "joints", "outcome", "300 episodes of the defaults, seed 1"], rows)


@figure("corpus_arms", "the URDF corpus's other arms, 300 episodes each (about 15 min; not re-run in CI)",
        needs=("corpus",))(render_corpus_arms)
def make_corpus_arms(ctx: Context) -> dict:
    arms = []
    for arm in json.loads(CORPUS_ARMS.read_text(encoding="utf-8"))["arms"]:
        stem = "".join(c if c.isalnum() else "_" for c in arm["name"])
        cwd = ctx.work / "corpus_arms"
        code, out, err = ctx.attempt(["baseball", "--urdf", ctx.corpus / arm["urdf"], "--end-link", arm["end_link"],
                                      "--episodes", "300", "--seed", "1", "--no-rrd", "--run-dir", f"{stem}.run",
                                      "--policy-out", f"{stem}.policy.json", "--summary", f"{stem}.json",
                                      *arm.get("options", [])], cwd)
        entry = {"name": arm["name"], "end_link": arm["end_link"], "exit": code}
        if code == 0:
            summary = ctx.json(cwd / f"{stem}.json")
            summary.pop("curve", None)
            entry["summary"] = summary
        else:
            lines = [l for l in err.strip().splitlines() if l.strip()]
            entry["refusal"] = lines[-1].removeprefix("error: ") if lines else f"exit {code}"
        arms.append(entry)
    return {"arms": arms}


def render_corpus_arms_counts(d: dict) -> str:
    counts = {"learns": 0, "refused": 0, "short": 0}
    for arm in d["arms"]:
        counts[arm_outcome(arm)] += 1
    return table(["corpus arms (300 episodes of the defaults, seed 1)", "learn ≥ 1.5×", "refused in one line", "below 1.5×"],
                 [[str(len(d["arms"])), str(counts["learns"]), str(counts["refused"]), str(counts["short"])]])


figure("corpus_arms_counts", "the counts of corpus_arms (its JSON; run corpus_arms)", needs=("corpus",))(
    render_corpus_arms_counts)(make_corpus_arms)


# --- the URDF corpus against urdfdom ---------------------------------------------------------

def render_urdf_corpus(d: dict) -> str:
    c = d["corpus"]
    rows = [[package, outcome, str(n)] for package, outcomes in c["outcomes"].items() for outcome, n in outcomes.items()]
    totals: dict = {}
    for outcomes in c["outcomes"].values():
        for outcome, n in outcomes.items():
            totals[outcome] = totals.get(outcome, 0) + n
    rows += [["**all**", outcome, f"**{n}**"] for outcome, n in sorted(totals.items())]
    classes = "; ".join(f"*{k['class']}*: {k['why']}" for k in c["classes"])
    left = len(c["disagreements"])
    return (f"{c['files']} files, judged by Pinocchio {c['pinocchio']} (urdfdom); disagreements left: {left}.\n\n"
            + table(["package", "outcome", "files"], rows) + f"\n\nnac-sim's own refusals: {classes}.\n")


@figure("urdf_corpus", "every .urdf of four PyPI robot packages against urdfdom through Pinocchio (about 1 min; CI runs the comparison, not this count)",
        needs=("corpus", "python"))(render_urdf_corpus)
def make_urdf_corpus(ctx: Context) -> dict:
    out = ctx.work / "corpus.json"
    ctx.run(["test", "--release", "--test", "it", "urdf_corpus", "--", "--nocapture"], cwd=ROOT, program=["cargo"],
            env={"NAC_SIM_URDF_CORPUS": ctx.corpus, "NAC_SIM_PINOCCHIO_PYTHON": ctx.python,
                 "NAC_SIM_URDF_CORPUS_JSON": out})
    return {"corpus": ctx.json(out)}


# --- benchmarks ------------------------------------------------------------------------------

def render_bench_swing(d: dict) -> str:
    s, b = d["swing"], d["baseball"]
    run = json.loads((FIGURES_DIR / "baseball_run.json").read_text())["data"]["summary"] if (FIGURES_DIR / "baseball_run.json").exists() else None

    def med(bench, name, digits=2):
        x = figure_value(bench, name)
        return f"{f(x['median'], digits)} {x['unit']} (min {f(x['min'], digits)}, max {f(x['max'], digits)}, {x['repeats']} repeats)"

    rows = [["physics steps per second, full scene, arm still, one core", med(s, "swing.steps_per_second", 0)],
            ["one swing rollout including the flight, one core", med(s, "swing.rollout_ms")],
            ["physics steps of that rollout", f(figure_value(s, "swing.rollout_physics_steps")["value"], 0)],
            ["free flight to the ground (40 m/s, 30°, 2000 rpm), adaptive", med(s, "swing.flight_ms", 3)],
            ["the same flight by fixed-step RK4 at 1 ms", med(s, "swing.flight_rk4_ms")],
            ["one-swing recording", f"{f(figure_value(s, 'swing.recording_kib')['value'], 0)} KiB"]]
    for fig in b["figures"]:
        rows.append([BASEBALL_LABELS.get(fig["name"], fig["name"]), f"{f(fig['median'])} {fig['unit']}"])
    if run:
        rows.append(["default `baseball` run (docs/figures/baseball_run.json)", f"{f(run['wall_s'], 1)} s wall, {run['episodes']} episodes"])
    return table(["figure (`nac-sim bench swing`, `bench baseball --quick`)", "value"], rows)


@figure("bench_swing", "`bench swing` and `bench baseball --quick` (timings; not re-run in CI)")(render_bench_swing)
def make_bench_swing(ctx: Context) -> dict:
    ctx.run(["bench", "swing", "--json", "swing.json"])
    ctx.run(["bench", "baseball", "--quick", "--json", "baseball.json"])
    return {"swing": ctx.json(ctx.work / "swing.json"), "baseball": ctx.json(ctx.work / "baseball.json")}


MUJOCO_LABELS = {
    "mujoco.rollout_ratio": "one rollout, nac-sim / MuJoCo, per round (the ratio to quote)",
    "mujoco.nac_sim_rollout_ms": "nac-sim: one rollout (451 steps and the flight)",
    "mujoco.rollout_ms": "MuJoCo 4.1 `implicitfast`: one rollout (451 steps)",
    "mujoco.nac_sim_step_us": "nac-sim: per physics step",
    "mujoco.step_us": "MuJoCo: per physics step",
    "mujoco.nac_sim_joint_error_rad": "nac-sim: joint error to the impact against its own converged step",
    "mujoco.joint_error_rad": "MuJoCo: joint error to the impact against a 40× finer step",
    "mujoco.instruction_ratio": "instructions per rollout, nac-sim / MuJoCo (callgrind; the load does not change it)",
    "mujoco.nac_sim_rollout_instructions": "nac-sim: instructions per rollout (the episode, flight included)",
    "mujoco.nac_sim_physics_instructions": "nac-sim: of which Rapier's physics steps",
    "mujoco.rollout_instructions": "MuJoCo: instructions per rollout (its `mj_step` calls)",
}

BASEBALL_LABELS = {
    "baseball.rollouts_per_second_1": "baseball rollouts per second, 1 thread",
    "baseball.rollouts_per_second_2": "baseball rollouts per second, 2 threads",
    "baseball.parallel_efficiency": "parallel efficiency, 2 threads",
    "baseball.update_s": "one update of the default run, recording off",
    "baseball.recorded_update_s": "one update of the default run, recording on",
}


def render_bench_mujoco(d: dict) -> str:
    figs = {fig["name"]: fig for fig in d["mujoco"]["figures"]}
    rows = []
    for name, label in MUJOCO_LABELS.items():
        fig = figs.get(name)
        if fig:
            spread = f"{f(fig['min'], 3)} … {f(fig['max'], 3)}" if fig["repeats"] > 1 else ""
            value = (f"{fig['median'] / 1e6:.2f} M" if fig["unit"] == "instructions"
                     else f"{f(fig['median'], 3)} {fig['unit']}")
            rows.append([label, value, spread, str(fig["repeats"])])
    return ("```sh\nnac-sim bench mujoco --repeats 40 --python PY\n```\n\n"
            + table(["figure", "median", "range", "samples"], rows))


@figure("bench_mujoco", "the swing in nac-sim and MuJoCo side by side (timings; not re-run in CI)", needs=("mujoco",))(render_bench_mujoco)
def make_bench_mujoco(ctx: Context) -> dict:
    ctx.run(["bench", "mujoco", "--repeats", "40", "--python", ctx.python, "--json", "mujoco.json"])
    return {"mujoco": ctx.json(ctx.work / "mujoco.json")}


ARM_NAMES = {
    "arm7": "arm7 (shipped)",
    "z1": "Z1",
    "ur5": "UR5",
    "panda": "Panda",
    "xarm7": "xArm7",
    "human_body": "human body, pelvis to hand",
}


def render_bench_mujoco_arms(d: dict) -> str:
    figs = {fig["name"]: fig["median"] for fig in d["arms"]["figures"]}
    rows = []
    for key, label in ARM_NAMES.items():
        if f"arms.{key}.joints" not in figs:
            continue
        g = lambda what: figs[f"arms.{key}.{what}"]
        rows.append([label, str(int(g("joints"))), str(int(g("steps"))), str(int(g("limit_hits"))),
                     f"{g('nac_sim_step_instructions') / 1e3:.1f} k",
                     f"{g('nac_sim_physics_step_instructions') / 1e3:.1f} k",
                     f"{g('mujoco_step_instructions') / 1e3:.1f} k",
                     f"{f(g('physics_ratio'), 2)} ×", f"{f(g('ratio'), 2)} ×"])
    return ("```sh\nnac-sim bench mujoco-arms --python PY --robot-data DIR\n```\n\n"
            + table(["arm", "driven joints", "physics steps", "stops struck", "nac-sim episode per step",
                     "of which Rapier's step", "MuJoCo step", "Rapier / MuJoCo", "episode / MuJoCo"], rows))


@figure("bench_mujoco_arms", "instructions per physics step against driven joints, nac-sim and MuJoCo (callgrind; about 10 min; not re-run in CI)",
        needs=("mujoco", "robot_data"))(render_bench_mujoco_arms)
def make_bench_mujoco_arms(ctx: Context) -> dict:
    ctx.run(["bench", "mujoco-arms", "--python", ctx.python, "--robot-data", str(ctx.robot_data), "--json", "arms.json"])
    return {"arms": ctx.json(ctx.work / "arms.json")}


def accuracy_stable(d: dict) -> Any:
    """The errors (name and value), not the timings."""
    return [(fig["name"], fig["value"]) for fig in d["accuracy"]["figures"] if ".error." in fig["name"]]


ACCURACY_COLUMNS = [("rollout_ms", "rollout (imitation, one core)", 1), ("error.joint_rad", "joint angle to the impact", 4),
                    ("error.bat_speed_mps", "bat speed", 3), ("error.exit_speed_mps", "exit speed", 3),
                    ("error.launch_angle_deg", "launch", 2), ("error.backspin_rpm", "backspin", 1),
                    ("error.distance_m", "distance", 3)]


def render_bench_accuracy(d: dict) -> str:
    settings: dict[str, dict] = {}
    for fig in d["accuracy"]["figures"]:
        parts = fig["name"].split(".")
        drive, substeps = parts[1], parts[2].replace("substeps_", "")
        settings.setdefault(f"{drive.replace('_', ' ')}, {substeps}", {})[".".join(parts[3:])] = fig
    rows = []
    for setting, values in settings.items():
        row = [("**" + setting + " (default)**") if setting == "implicit pd, 1" else setting]
        for key, _, digits in ACCURACY_COLUMNS:
            v = values.get(key)
            row.append("" if v is None else f"{f(v['median'], digits)} {v['unit']}")
        rows.append(row)
    return ("```sh\nnac-sim bench accuracy --repeats 3\n```\n\nLargest differences over the eight swings from motor rows at 64 substeps; "
            "rollout times are medians on the machine below.\n\n" + table(["drive, substeps"] + [c[1] for c in ACCURACY_COLUMNS], rows))


@figure("bench_accuracy", "each drive and substep count against motor rows at 64 substeps", fresh=True,
        stable=accuracy_stable)(render_bench_accuracy)
def make_bench_accuracy(ctx: Context) -> dict:
    ctx.run(["bench", "accuracy", "--repeats", "3", "--json", "accuracy.json"])
    return {"accuracy": ctx.json(ctx.work / "accuracy.json")}


# ---------------------------------------------------------------------------------------------
# Rendering and checking


#: Figures drawn from another figure's JSON (a short view of a long table).
SOURCE_OF = {"corpus_arms_counts": "corpus_arms"}


def source(name: str) -> str:
    """The figure whose JSON `name` is drawn from: its own, or the one SOURCE_OF names."""
    return SOURCE_OF.get(name, name)


def load(name: str) -> Optional[dict]:
    path = FIGURES_DIR / f"{source(name)}.json"
    return json.loads(path.read_text(encoding="utf-8")) if path.exists() else None


def rendered(name: str) -> str:
    record = load(name)
    if record is None:
        return f"_Not generated yet: `scripts/figures.py run {name}`._\n"
    body = FIGURES[name].render(record["data"])
    g = record["generated"]
    shown = record["commands"] if len(record["commands"]) <= 3 else record["commands"][:1]
    commands = "; ".join(f"`{c}`" for c in shown)
    if len(record["commands"]) > len(shown):
        commands += f" and {len(record['commands']) - len(shown)} more"
    return (f"{body}\n\n<sub>Generated by `scripts/figures.py` from `docs/figures/{source(name)}.json` ({commands}): "
            f"commit {g['commit']}, {g['machine']}, {g['date']}.</sub>\n")


def rel(doc: Path) -> str:
    try:
        return str(doc.relative_to(ROOT))
    except ValueError:
        return doc.name


def render_docs(write: bool, docs: Optional[list[Path]] = None) -> list[str]:
    """Renders every block; writes the files (or returns the names of those that differ)."""
    stale = []
    for doc in docs or DOCS:
        text = doc.read_text(encoding="utf-8")

        def replace(m: re.Match) -> str:
            name = m.group("name")
            if name not in FIGURES:
                raise SystemExit(f"figures: {rel(doc)} names an unknown figure '{name}'")
            return m.group(1) + rendered(name) + m.group(4)

        new = BLOCK.sub(replace, text)
        if new != text:
            stale.append(rel(doc))
            if write:
                doc.write_text(new, encoding="utf-8")
    return stale


def differences(a: Any, b: Any, path: str = "") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'the docs' if k in a else 'the fresh run'}")
            else:
                out += differences(a[k], b[k], f"{path}/{k}")
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in differences(x, y, f"{path}[{i}]")]
    return [] if a == b else [f"{path}: {json.dumps(a)[:200]} in the docs, {json.dumps(b)[:200]} now"]


def make(name: str, ctx_args: dict) -> dict:
    fig = FIGURES[name]
    with tempfile.TemporaryDirectory(prefix=f"nac-sim-figure-{name}-") as work:
        ctx = Context(work=Path(work), **ctx_args)
        print(f"figure {name}: {fig.what}", file=sys.stderr)
        generated = stamp()
        data = fig.make(ctx)
        return {"figure": name, "generated": generated, "commands": ctx.commands, "data": data}


def selftest() -> None:
    """The check on copies of the docs: a clean copy passes, a digit changed by hand in a table
    fails, and a moved figure is named by the fresh comparison."""
    with tempfile.TemporaryDirectory(prefix="nac-sim-figures-selftest-") as tmp:
        copies = []
        for doc in DOCS:
            copy = Path(tmp) / rel(doc).replace("/", "__")
            copy.write_text(doc.read_text(encoding="utf-8"), encoding="utf-8")
            copies.append(copy)
        clean = render_docs(write=False, docs=copies)
        if clean:
            raise SystemExit(f"figures selftest: the docs are stale before any edit: {clean}")
        tampered = None
        for copy in copies:
            text = copy.read_text(encoding="utf-8")
            m = next((m for m in BLOCK.finditer(text) if re.search(r"\d", m.group("body"))), None)
            if m:
                body = m.group("body")
                i = re.search(r"\d", body).start()
                digit = str((int(body[i]) + 1) % 10)
                copy.write_text(text[: m.start("body") + i] + digit + text[m.start("body") + i + 1:], encoding="utf-8")
                tampered = copy
                break
        if tampered is None:
            raise SystemExit("figures selftest: no generated table with a figure in the docs")
        caught = render_docs(write=False, docs=copies)
        if caught != [tampered.name]:
            raise SystemExit(f"figures selftest: a digit changed in {tampered.name} was not caught ({caught})")
    moved = differences({"a": [1.0, {"b": 2.0}], "wall_s": 3.0}, {"a": [1.0, {"b": 2.5}], "wall_s": 4.0})
    if len(moved) != 2 or differences(strip_volatile({"x": 1, "wall_s": 3.0}), strip_volatile({"x": 1, "wall_s": 9.0})):
        raise SystemExit(f"figures selftest: the fresh comparison is wrong: {moved}")
    print("figures selftest: a table edited by hand and a moved figure are caught")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("action", choices=["run", "render", "check", "list", "selftest"])
    p.add_argument("names", nargs="*")
    p.add_argument("--nac-sim", default=str(ROOT / "target" / "release" / "nac-sim"))
    p.add_argument("--python", default=None)
    p.add_argument("--robot-data", default=None)
    p.add_argument("--corpus", default=None, help="the folder of scripts/fetch-urdf-corpus.sh")
    p.add_argument("--fresh", action="store_true")
    args = p.parse_args()
    unknown = [n for n in args.names if n not in FIGURES]
    if unknown:
        raise SystemExit(f"figures: unknown figure(s) {unknown}; known: {sorted(FIGURES)}")
    python = os.path.abspath(args.python) if args.python and "/" in args.python else args.python
    ctx_args = {"nac_sim": Path(args.nac_sim).resolve(), "python": python,
                "robot_data": Path(args.robot_data).resolve() if args.robot_data else None,
                "corpus": Path(args.corpus).resolve() if args.corpus else None}

    if args.action == "list":
        for name, fig in FIGURES.items():
            where = [str(d.relative_to(ROOT)) for d in DOCS if f"<!-- figure: {name} -->" in d.read_text(encoding="utf-8")]
            print(f"{name:24} {'fresh in CI' if fig.fresh else 'quoted':12} {', '.join(where) or '(unused)'}: {fig.what}")
        return
    if args.action == "run":
        FIGURES_DIR.mkdir(parents=True, exist_ok=True)
        for name in args.names or [n for n, fig in FIGURES.items() if not fig.needs]:
            fig = FIGURES[name]
            missing = [n for n in fig.needs if (n == "python" or n == "mujoco") and not args.python
                       or n == "robot_data" and not args.robot_data or n == "corpus" and not args.corpus]
            if missing:
                raise SystemExit(f"figures: {name} needs --{missing[0].replace('_', '-')}")
            record = make(name, ctx_args)
            (FIGURES_DIR / f"{source(name)}.json").write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
        print("\n".join(f"rendered {d}" for d in render_docs(write=True)), file=sys.stderr)
        return
    if args.action == "selftest":
        selftest()
        return
    if args.action == "render":
        for d in render_docs(write=True):
            print(f"rendered {d}")
        return
    # check
    failures = []
    stale = render_docs(write=False)
    if stale:
        failures.append(f"the tables in {', '.join(stale)} are not what docs/figures/ renders (run scripts/figures.py render)")
    for name in FIGURES:
        record = load(name)
        absolute = [t for c in (record or {}).get("commands", []) for t in re.split(r"[\s=]", c) if t.startswith("/")]
        if absolute:
            failures.append(f"docs/figures/{name}.json names this machine's paths ({absolute[0]}); "
                            f"its rendering would differ in another checkout")
    used = {m.group("name") for d in DOCS for m in BLOCK.finditer(d.read_text(encoding="utf-8"))}
    for name in sorted(used):
        if load(name) is None:
            failures.append(f"docs/figures/{name}.json is missing (run scripts/figures.py run {name})")
    if args.fresh:
        for name in args.names or [n for n, fig in FIGURES.items() if fig.fresh]:
            old = load(name)
            if old is None:
                continue
            new = make(name, ctx_args)
            diff = differences(FIGURES[name].stable(old["data"]), FIGURES[name].stable(new["data"]))
            if diff:
                failures.append(f"{name} moved (run scripts/figures.py run {name}):\n    " + "\n    ".join(diff[:12]))
            else:
                print(f"figure {name}: a fresh run gives the figures in the docs", file=sys.stderr)
    if failures:
        raise SystemExit("figures: " + "\nfigures: ".join(failures))
    print("figures: the docs hold what the JSON renders" + (", and the fresh runs match" if args.fresh else ""))


if __name__ == "__main__":
    main()
