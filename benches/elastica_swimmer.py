"""gelsim against PyElastica on the drag-driven magnetic swimmer (issue 7 item 5).

The flat swimmer of launch_configs/swimmer_flat.yaml (30 x 5 x 0.5 mm PA strip, its two
halves magnetized away from the middle, 5 mT along z at 1 Hz) flaps in a viscous fluid
that both codes model alike: a custom medium of 10 mPa s and 1 kg/m^3, no gravity and no
bubble, no material damping (CHANGES below, as `gelsim run --set` takes them). The
fluid acts by gelsim's per-length drag law (linear and quadratic, normal, edgewise and
along the strip, read from gelsim by examples/strip_params.rs); PyElastica gets it as
distributed forces. What PyElastica lacks is the fluid's added mass (normal to the
strip, 0.8 % of the strip's mass at this density; gelsim keeps it, implicitly) and the
drag of turning about the strip's axis and normal, which this symmetric flapping does
not excite.

Both codes are compared with the same reference, gelsim at its finest setting (REF):
the error of a run is the largest distance, over cycles 3 to 5, between its wing tip's
height and the reference's, as a share of the reference tip's swing (half its peak to
peak). Each code is refined until it reaches each target; the CPU time of that run is
the cost (gelsim's includes process start and setup).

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
import warnings
from pathlib import Path

import numpy as np

import elastica as ea
from elastica_common import MagneticTorque, cheapest_within, child_cpu_s, strip_rod

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "launch_configs" / "swimmer_flat.yaml"
CHANGES = [
    "environment.gravity_m_per_s2=[0, 0, 0]",
    "environment.bubble=null",
    "environment.medium={kind: custom, density_kg_per_m3: 1, viscosity_pa_s: 0.01}",
    "material.damping_time_s=0",
]
DURATION_S = 5.0
SAMPLE_S = 0.05
# The window compared: cycles 3 to 5 (the start has settled by then).
WINDOW_S = (2.0, DURATION_S)
TARGETS = (2e-2, 5e-3)
# gelsim: segments and mechanics steps (the scene's 12.5 ms, larger and smaller).
GELSIM_SEGMENTS = (10, 20, 40, 80)
GELSIM_DT_S = (0.05, 0.025, 0.0125, 0.00625)
REF = (160, 0.0015625)
PEER_ELEMENTS = (10, 20, 40, 80, 160)
# PyElastica's explicit step, in axial wave transit times of one element: 0.5 grew
# without bound at 20 elements.
COURANT = 0.4


def run_gelsim(gelsim, segments, dt_s, tmp):
    """Tip heights at the sample times, CPU s of the whole process, wall s."""
    trace = tmp / f"trace_{segments}_{dt_s}.csv"
    args = [gelsim, "run", str(SCENE), "--duration", str(DURATION_S), "--trace", str(trace),
            "--trace-interval", str(SAMPLE_S),
            "--set", f"robot.segments={segments}", "--set", f"solver.dt_s={dt_s}"]
    for change in CHANGES:
        args += ["--set", change]
    cpu0, wall0 = child_cpu_s(), time.perf_counter()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    cpu, wall = child_cpu_s() - cpu0, time.perf_counter() - wall0
    lines = trace.read_text().splitlines()
    header = lines[0].split(",")
    t_col, z_col = header.index("time_s"), header.index("tip_strip_z_m")
    rows = [line.split(",") for line in lines[1:]]
    t = np.array([float(r[t_col]) for r in rows])
    z = np.array([float(r[z_col]) for r in rows])
    return t, z, cpu, wall


class PlateDrag(ea.NoForces):
    """gelsim's drag law on every element, -(c v + q |v| v) per axis of the element
    frame (normal d1, edgewise d2, along d3) with the element's current length, half of
    it on each of the element's nodes."""

    def __init__(self, linear, quadratic):
        super().__init__()
        # strip_params gives (along, edgewise, normal); the rod's frame is (d1, d2, d3).
        self.linear = np.array([linear[2], linear[1], linear[0]])[:, None]
        self.quadratic = np.array([quadratic[2], quadratic[1], quadratic[0]])[:, None]

    def apply_forces(self, system, time=0.0):
        v = 0.5 * (system.velocity_collection[:, :-1] + system.velocity_collection[:, 1:])
        q = system.director_collection
        local = np.einsum("ijk,jk->ik", q, v)
        f_local = -(self.linear * local + self.quadratic * np.abs(local) * local)
        f = np.einsum("jik,jk->ik", q, f_local * system.lengths)
        system.external_forces[:, :-1] += 0.5 * f
        system.external_forces[:, 1:] += 0.5 * f


class TipHeight(ea.CallBackBaseClass):
    def __init__(self, every, out):
        super().__init__()
        self.every, self.out = every, out

    def make_callback(self, system, time, current_step):
        if current_step % self.every == 0:
            self.out.append((time, system.position_collection[2, -1]))


class Swimmer(ea.BaseSystemCollection, ea.Forcing, ea.CallBacks):
    pass


def field_law(spec):
    """B(t) of the scene's oscillating field, T (as gelsim's FieldProgram has it)."""
    assert spec["kind"] == "oscillating", spec
    axis = np.asarray(spec["axis"], dtype=float)
    offset = np.asarray(spec["offset_t"], dtype=float)
    omega, phase = 2.0 * math.pi * spec["frequency_hz"], math.radians(spec["phase_deg"])
    return lambda t: offset + spec["amplitude_t"] * math.sin(omega * t + phase) * axis


def run_peer(p, elements, duration_s):
    """Tip heights at the sample times, CPU s, dt s; None if the explicit step diverged
    at every tried dt."""
    length = p["length_m"]
    area = p["width_m"] * p["thickness_m"]
    ds = length / elements
    fluid = p["fluid_per_metre"]
    assert p["magnetization"] == "mirrored" and elements % 2 == 0
    # The halves point away from the middle: -d3 before it, +d3 after.
    sign = np.where(np.arange(elements) < elements // 2, -1.0, 1.0)
    # Explicit step: COURANT (halved on divergence), made to divide the sampling
    # interval.
    dt = COURANT * ds / math.sqrt(p["axial_modulus_pa"] / p["density_kg_per_m3"])
    for _attempt in range(6):
        every = math.ceil(SAMPLE_S / dt)
        step = SAMPLE_S / every
        system = Swimmer()
        rod = strip_rod(p, elements, [-0.5 * length, 0.0, 0.0], plate_inertia=True)
        system.append(rod)
        system.add_forcing_to(rod).using(
            MagneticTorque, moment_per_length_am=sign * p["magnetization_a_per_m"] * area,
            field_t=field_law(p["field"]),
        )
        system.add_forcing_to(rod).using(
            PlateDrag, linear=fluid["linear_n_s_per_m2"],
            quadratic=fluid["quadratic_n_s2_per_m3"],
        )
        samples = []
        system.collect_diagnostics(rod).using(TipHeight, every=every, out=samples)
        system.finalize()
        steps = int(round(duration_s / step))
        cpu0 = time.process_time()
        with contextlib.redirect_stdout(io.StringIO()):  # its "Final time" line
            ea.integrate(ea.PositionVerlet(), system, steps * step, steps, progress_bar=False)
        cpu = time.process_time() - cpu0
        t = np.array([s[0] for s in samples])
        z = np.array([s[1] for s in samples])
        if np.all(np.isfinite(z)) and np.max(np.abs(z)) < length:
            return t, z, cpu, step
        dt *= 0.5
    return None


def window(t, z):
    keep = (t >= WINDOW_S[0] - 1e-9) & (t <= WINDOW_S[1] + 1e-9)
    return t[keep], z[keep]


def refine(name, runs, reference, swing):
    """The cheapest run within each target ([`cheapest_within`]), the error being the
    largest difference of the tip heights over the window, a share of the swing."""
    ref_t, ref_z = reference

    def error(result):
        t, z = window(result[0], result[1])
        assert len(t) == len(ref_t) and np.allclose(t, ref_t, atol=1e-6), t[:3]
        return float(np.max(np.abs(z - ref_z))) / swing

    return cheapest_within(name, runs, error, lambda err: f"{100 * err:.3f} % of the swing",
                           TARGETS)


def main():
    # PyElastica warns that the strip's mass second moment is below its tolerance: true of
    # a 0.5 mm gel sheet in SI units, and harmless (it only warns).
    logging.disable(logging.WARNING)
    # A diverging explicit run overflows before it is caught (and retried at half dt).
    warnings.simplefilter("ignore", RuntimeWarning)
    gelsim, params_bin = sys.argv[1], sys.argv[2]
    p = json.loads(subprocess.run([params_bin, str(SCENE), *CHANGES], check=True,
                                  capture_output=True, text=True).stdout)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        ref_t, ref_z, ref_cpu, _ = run_gelsim(gelsim, REF[0], REF[1], tmp)
        ref_t, ref_z = window(ref_t, ref_z)
        swing = 0.5 * float(ref_z.max() - ref_z.min())
        mass = p["density_kg_per_m3"] * p["width_m"] * p["thickness_m"]
        print(f"swimmer: L = {p['length_m'] * 1e3:g} mm, {p['field']['amplitude_t'] * 1e3:g} "
              f"mT at {p['field']['frequency_hz']:g} Hz, fluid drag per metre "
              f"{p['fluid_per_metre']['linear_n_s_per_m2']} N s/m^2 (added mass "
              f"{100 * p['fluid_per_metre']['added_mass_kg_per_m'][2] / mass:.2f} % of the "
              f"strip's, not in PyElastica); reference gelsim {REF[0]} segments at "
              f"{REF[1] * 1e3:g} ms (CPU {ref_cpu:.2f} s): tip swing {swing * 1e3:.4f} mm "
              f"over {WINDOW_S[0]:g}-{WINDOW_S[1]:g} s")

        def gelsim_runs():
            for dt in GELSIM_DT_S:
                for n in GELSIM_SEGMENTS:
                    t, z, cpu, wall = run_gelsim(gelsim, n, dt, tmp)
                    yield (f"N = {n:3d}, dt {dt * 1e3:g} ms", (t, z, cpu, f"(wall {wall:.3f} s)"))

        def peer_runs():
            run_peer(p, 10, 10 * SAMPLE_S)  # numba compiles here, untimed
            for n in PEER_ELEMENTS:
                r = run_peer(p, n, DURATION_S)
                yield (f"N = {n:3d}",
                       None if r is None else (r[0], r[1], r[2], f"(dt {r[3]:.2e} s)"))

        ours = refine("gelsim", gelsim_runs(), (ref_t, ref_z), swing)
        peer = refine("PyElastica", peer_runs(), (ref_t, ref_z), swing)
    print("\nCPU time to reach each tip error (cheapest run within it):\n")
    print("| tip error target (of the swing) | gelsim | PyElastica | PyElastica / gelsim |")
    print("|---|---|---|---|")
    cell = lambda r: "not reached" if r is None else f"{r[0]}: {100 * r[1]:.2f} %, {r[2]:.3f} s"
    for target in TARGETS:
        a, c = ours.get(target), peer.get(target)
        ratio = f"{c[2] / a[2]:.0f}x" if a and c else "n/a"
        print(f"| {100 * target:g} % | {cell(a)} | {cell(c)} | {ratio} |")


if __name__ == "__main__":
    main()
