"""What the PyElastica comparisons (elastica_peer.py, elastica_swimmer.py) share: the
strip as a Cosserat rod with gelsim's section stiffnesses, the magnetic torque on it, and
the CPU clock of gelsim's child processes."""

import math
import resource

import numpy as np

import elastica as ea


def child_cpu_s():
    """CPU seconds (user + system) of the finished child processes so far."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def strip_rod(p, elements, start, plate_inertia=False):
    """The strip of strip_params' `p` as a straight rod of `elements` along +x from
    `start`, its thickness along z (director d1), its width along y (d2 = d3 x d1).

    Mass per length is the strip's (a circle of the strip's area stands in for the
    section). Bending about d2 (the width axis) is E w h^3 / 12, about d1 E h w^3 / 12,
    twist G J with the thin plate's J ~ w h^3 / 3; shear G A, stretch E A. With
    `plate_inertia` the rotational inertia is the plate's section too (else the
    circle's)."""
    length, width, thick = p["length_m"], p["width_m"], p["thickness_m"]
    e, g, rho = p["axial_modulus_pa"], p["shear_modulus_pa"], p["density_kg_per_m3"]
    area = width * thick
    rod = ea.CosseratRod.straight_rod(
        elements,
        np.asarray(start, dtype=float),
        np.array([1.0, 0.0, 0.0]),
        np.array([0.0, 0.0, 1.0]),
        length,
        math.sqrt(area / math.pi),
        rho,
        youngs_modulus=e,
        shear_modulus=g,
    )
    rod.bend_matrix[0, 0, :] = e * thick * width**3 / 12.0
    rod.bend_matrix[1, 1, :] = e * width * thick**3 / 12.0
    rod.bend_matrix[2, 2, :] = g * width * thick**3 / 3.0
    rod.shear_matrix[0, 0, :] = g * area
    rod.shear_matrix[1, 1, :] = g * area
    rod.shear_matrix[2, 2, :] = e * area
    if plate_inertia:
        second = np.array([thick * width**3, width * thick**3, 0.0]) / 12.0
        second[2] = second[0] + second[1]
        ds = rod.rest_lengths
        for k in range(3):
            rod.mass_second_moment_of_inertia[k, k, :] = rho * second[k] * ds
            rod.inv_mass_second_moment_of_inertia[k, k, :] = 1.0 / (rho * second[k] * ds)
    return rod


class MagneticTorque(ea.NoForces):
    """Torque m x B(t) on every element, m = (moment per length) ds along the rod axis
    (director d3); `moment_per_length_am` is one value or one per element (signed), and
    `field_t(time)` the field, T."""

    def __init__(self, moment_per_length_am, field_t):
        super().__init__()
        self.moment_per_length = moment_per_length_am
        self.field = field_t

    def apply_torques(self, system, time=0.0):
        # External torques are held in the material frame: B there is Q B.
        b = np.einsum("ijk,j->ik", system.director_collection, self.field(time))
        m = self.moment_per_length * system.rest_lengths
        # (0, 0, m) x (b1, b2, b3) = (-m b2, m b1, 0).
        system.external_torques[0, :] += -m * b[1]
        system.external_torques[1, :] += m * b[0]


def cheapest_within(name, runs, error, shown, targets, stop_when_met=False):
    """Print every run and return, per target in `targets`, the cheapest run within it as
    (label, error, CPU s). `runs` yields (label, result) with result None (diverged) or
    a tuple whose last two items are the CPU s and a note; `error(result)` is its error,
    `shown(error)` that error as printed. With `stop_when_met` it stops once every
    target is met (the runs then come cheapest first)."""
    best = {}
    for label, result in runs:
        if result is None:
            print(f"  {name:10s} {label}: diverged")
            continue
        cpu, note = result[-2], result[-1]
        err = error(result)
        print(f"  {name:10s} {label}: tip error {shown(err)}, CPU {cpu:.3f} s {note}")
        for target in targets:
            if err <= target and (target not in best or cpu < best[target][2]):
                best[target] = (label, err, cpu)
        if stop_when_met and all(t in best for t in targets):
            break
    return best
