"""gelsim against PyElastica on the hard-magnetic cantilever (issue 7 item 5).

Both simulators settle the cantilever of launch_configs/cantilever_elastica.yaml (the
same length, section, modulus, density, magnetization and field, read from gelsim by
examples/strip_params.rs) from straight to its static shape. Both are compared with the
same reference: the Euler elastica theta'' = -beta sin(phi - theta), theta(0) = 0,
theta'(1) = 0, solved by shooting for the scene's beta (with distributed torques only,
the rod carries no internal force, so shear and stretch do not enter and the elastica
is exact for both models). Each is refined in segments until its tip error
|tip - tip_ref| / L reaches each target; the CPU time of that run is the cost.

Run through benches/elastica_peer.sh, which makes the venv and builds gelsim.
"""

import contextlib
import io
import json
import logging
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import elastica as ea
from elastica_common import MagneticTorque, cheapest_within, child_cpu_s, strip_rod

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "launch_configs" / "cantilever_elastica.yaml"
TARGETS = (1e-2, 1e-3)
GELSIM_SEGMENTS = (5, 10, 20, 40, 80)
# The scene's 1 ms, and larger implicit steps (backward Euler settles at any step).
GELSIM_DT_S = (0.001, 0.01, 0.05, 0.1)
PEER_SEGMENTS = (10, 20, 40, 80, 160)


def elastica_tip(beta, phi):
    """Tip (x/L, z/L) of the clamped elastica under a uniform field at angle phi."""

    def rhs(_s, y):
        theta, dtheta = y[0], y[1]
        return [dtheta, -beta * math.sin(phi - theta), math.cos(theta), math.sin(theta)]

    def shoot(slope):
        sol = solve_ivp(rhs, (0.0, 1.0), [0.0, slope, 0.0, 0.0], rtol=1e-12, atol=1e-13)
        return sol.y[:, -1]

    slope = brentq(lambda a: shoot(a)[1], 0.0, 3.0 * beta + 1.0, xtol=1e-14)
    end = shoot(slope)
    return end[2], end[3]


def run_gelsim(gelsim, segments, dt_s, tmp):
    """Run the scene at `segments` and `dt_s`; returns (tip m, CPU s of the whole process,
    setup included, wall s)."""
    out = tmp / f"summary_{segments}_{dt_s}.json"
    cpu0, wall0 = child_cpu_s(), time.perf_counter()
    subprocess.run([gelsim, "run", str(SCENE), "--out", str(out),
                    "--set", f"robot.segments={segments}", "--set", f"solver.dt_s={dt_s}"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    cpu, wall = child_cpu_s() - cpu0, time.perf_counter() - wall0
    summary = json.loads(out.read_text())
    # The scene clamps the root at the origin.
    return summary["final_state"]["limbs"][0]["tip_m"], cpu, wall


class Cantilever(ea.BaseSystemCollection, ea.Constraints, ea.Forcing, ea.Damping):
    pass


def run_peer(p, segments, duration_s, simulate=True):
    """Settle the cantilever in PyElastica; returns (tip x/L, z/L, CPU s, dt s) or None
    if the explicit step diverged at every tried dt."""
    length, width, thick = p["length_m"], p["width_m"], p["thickness_m"]
    e, g, rho = p["axial_modulus_pa"], p["shear_modulus_pa"], p["density_kg_per_m3"]
    area = width * thick
    ds = length / segments
    # First bending mode of the clamped strip: every velocity and angular velocity decays
    # at nu = 2 omega_1, which damps that mode critically.
    ei = e * width * thick**3 / 12.0
    omega1 = 1.875**2 * math.sqrt(ei / (rho * area * length**4))
    # Explicit step: half the axial wave transit time of one element, halved on divergence.
    dt = 0.5 * ds / math.sqrt(e / rho)
    for _attempt in range(6):
        system = Cantilever()
        rod = strip_rod(p, segments, np.zeros(3))
        system.append(rod)
        system.constrain(rod).using(
            ea.OneEndFixedBC, constrained_position_idx=(0,), constrained_director_idx=(0,)
        )
        system.add_forcing_to(rod).using(
            MagneticTorque, moment_per_length_am=p["magnetization_a_per_m"] * area,
            field_t=lambda _t: np.asarray(p["field_t"], dtype=float)
        )
        system.dampen(rod).using(
            ea.AnalyticalLinearDamper, uniform_damping_constant=2.0 * omega1, time_step=dt
        )
        system.finalize()
        steps = int(round((duration_s if simulate else 10 * dt) / dt))
        cpu0 = time.process_time()
        with contextlib.redirect_stdout(io.StringIO()):  # its "Final time" line
            ea.integrate(ea.PositionVerlet(), system, steps * dt, steps, progress_bar=False)
        cpu = time.process_time() - cpu0
        tip = rod.position_collection[:, -1]
        if np.all(np.isfinite(tip)) and abs(tip[0]) <= 1.01 * length:
            return tip[0] / length, tip[2] / length, cpu, dt
        dt *= 0.5
    return None


def refine(name, runs, reference):
    """The cheapest run within each target ([`cheapest_within`]); PyElastica's runs stop
    once every target is met."""
    return cheapest_within(
        name, runs, lambda r: math.hypot(r[0] - reference[0], r[1] - reference[1]),
        lambda err: f"{err:.2e} L", TARGETS, stop_when_met=name != "gelsim",
    )


def main():
    # PyElastica warns that the strip's mass second moment is below its tolerance: true of
    # a 0.5 mm gel sheet in SI units, and harmless (it only warns).
    logging.disable(logging.WARNING)
    gelsim, params_bin = sys.argv[1], sys.argv[2]
    p = json.loads(subprocess.run([params_bin, str(SCENE)], check=True,
                                  capture_output=True, text=True).stdout)
    b = np.asarray(p["field_t"])
    bmag = float(np.linalg.norm(b))
    phi = math.atan2(b[2], b[0])
    beta = (12.0 * p["magnetization_a_per_m"] * bmag * p["length_m"] ** 2
            / (p["axial_modulus_pa"] * p["thickness_m"] ** 2))
    reference = elastica_tip(beta, phi)
    print(f"cantilever: L = {p['length_m'] * 1e3:g} mm, beta = {beta:.4f}, phi = "
          f"{math.degrees(phi):.1f} deg; elastica tip x/L = {reference[0]:.6f}, "
          f"z/L = {reference[1]:.6f}; both settle for {p['duration_s']} s of sim time")

    def gelsim_runs(dts):
        with tempfile.TemporaryDirectory() as tmp:
            for dt in dts:
                for n in GELSIM_SEGMENTS:
                    tip, cpu, wall = run_gelsim(gelsim, n, dt, Path(tmp))
                    length = p["length_m"]
                    yield (f"N = {n:3d}, dt {dt * 1e3:g} ms",
                           (tip[0] / length, tip[2] / length, cpu, f"(wall {wall:.3f} s)"))

    def peer_runs():
        run_peer(p, 10, p["duration_s"], simulate=False)  # numba compiles here, untimed
        for n in PEER_SEGMENTS:
            r = run_peer(p, n, p["duration_s"])
            yield (f"N = {n:3d}",
                   None if r is None else (r[0], r[1], r[2], f"(dt {r[3]:.2e} s)"))

    scene_dt = refine("gelsim", gelsim_runs(GELSIM_DT_S[:1]), reference)
    any_dt = refine("gelsim", gelsim_runs(GELSIM_DT_S[1:]), reference)
    for target, run in scene_dt.items():
        if target not in any_dt or run[2] < any_dt[target][2]:
            any_dt[target] = run
    peer = refine("PyElastica", peer_runs(), reference)
    print("\nCPU time to reach each tip error (cheapest run within it):\n")
    print("| tip error target | gelsim at the scene's dt | gelsim, any dt | PyElastica "
          "| PyElastica / gelsim (scene dt, any dt) |")
    print("|---|---|---|---|---|")
    cell = lambda r: "not reached" if r is None else f"{r[0]}: {r[1]:.1e} L, {r[2]:.3f} s"
    for target in TARGETS:
        a, b_, c = scene_dt.get(target), any_dt.get(target), peer.get(target)
        ratio = lambda g: f"{c[2] / g[2]:.0f}x" if g and c else "n/a"
        print(f"| {target:.0e} L | {cell(a)} | {cell(b_)} | {cell(c)} "
              f"| {ratio(a)}, {ratio(b_)} |")


if __name__ == "__main__":
    main()
