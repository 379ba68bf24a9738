//! The chapter-4 cross walker on the shipped scenes: flat sheets stay put, lit arches walk,
//! the gait follows the field (frequency, amplitude, sense), light off and SP2 bleaching
//! stop it, a field program steers it. Speeds are compared with thesis fig. 4.2F in the
//! README table (`cargo run --release --example thesis_table`).

mod common;

use common::shipped_scene as scene;
use gelsim::plan::gait::wrap_angle;
use gelsim::scene::Scene;
use gelsim::sim::Simulation;
use std::f64::consts::PI;

/// Sampled time series of a run.
struct Run {
    time_s: Vec<f64>,
    x_m: Vec<f64>,
    y_m: Vec<f64>,
    span_m: Vec<f64>,
    heading_rad: Vec<f64>,
}

/// Run `scene` for `duration_s`, sampling every step.
fn run(scene: &Scene, duration_s: f64) -> Run {
    let mut sim = Simulation::from_scene(scene).unwrap();
    let mut r = Run {
        time_s: vec![],
        x_m: vec![],
        y_m: vec![],
        span_m: vec![],
        heading_rad: vec![],
    };
    sim.run_until(duration_s, |sim| {
        let o = sim.observe();
        r.time_s.push(o.time_s);
        r.x_m.push(o.centroid_m[0]);
        r.y_m.push(o.centroid_m[1]);
        r.span_m.push(o.leg_span_m);
        r.heading_rad.push(o.heading_rad);
    })
    .unwrap();
    r
}

impl Run {
    fn index_at(&self, t_s: f64) -> usize {
        self.time_s.partition_point(|t| *t < t_s - 1e-9)
    }

    /// Mean speed along x between `from_s` and the end, m/s.
    fn speed_x(&self, from_s: f64) -> f64 {
        let i = self.index_at(from_s);
        let n = self.time_s.len() - 1;
        (self.x_m[n] - self.x_m[i]) / (self.time_s[n] - self.time_s[i])
    }

    /// Amplitude of the leg span's Fourier component at `frequency_hz` from `from_s` to the
    /// end, m: a Hann-windowed projection (the window keeps the 2f line and the mean from
    /// leaking into other frequencies).
    fn span_amplitude(&self, from_s: f64, frequency_hz: f64) -> f64 {
        let i = self.index_at(from_s);
        let n = self.time_s.len();
        let (t0, t1) = (self.time_s[i], self.time_s[n - 1]);
        let mean = self.span_m[i..].iter().sum::<f64>() / (n - i) as f64;
        let (mut c, mut s, mut w_sum) = (0.0, 0.0, 0.0);
        for k in i..n {
            let w = 0.5 - 0.5 * (2.0 * PI * (self.time_s[k] - t0) / (t1 - t0)).cos();
            let phase = 2.0 * PI * frequency_hz * self.time_s[k];
            c += w * (self.span_m[k] - mean) * phase.cos();
            s += w * (self.span_m[k] - mean) * phase.sin();
            w_sum += w;
        }
        2.0 * (c * c + s * s).sqrt() / w_sum
    }
}

/// Body length of the shipped cross along the legs, m (hub + 2 legs).
const BODY_LENGTH_M: f64 = 0.0075;
/// Field frequency of the shipped walker scenes, Hz.
const FIELD_HZ: f64 = 0.7;
/// Start-up transient skipped before measuring, s (the arch settles onto its tips and the
/// gait locks to the field within a few cycles).
const SETTLE_S: f64 = 10.0;

/// In the dark the flat sheet is held by the water film under it: its net displacement
/// stays below 1e-3 body lengths per field cycle (the lit walker makes ~4e-3).
#[test]
fn flat_walker_makes_no_net_progress() {
    let r = run(&scene("walker_floor_dark", &[]), 30.0);
    let cycles = (30.0 - SETTLE_S) * FIELD_HZ;
    let per_cycle = r.speed_x(SETTLE_S).abs() * (30.0 - SETTLE_S) / cycles;
    assert!(
        per_cycle < 1e-3 * BODY_LENGTH_M,
        "flat walker moves {per_cycle} m per cycle"
    );
}

/// The lit arch walks along +x, and its leg span breathes at the field frequency (plus a
/// 2f part from landing on front and back feet in turn), on the scene as shipped.
#[test]
fn lit_walker_walks_forward_with_span_at_field_frequency() {
    let r = run(&scene("walker_floor_lit", &[]), 30.0);
    let v = r.speed_x(SETTLE_S);
    eprintln!("lit walker: {:.2} µm/s", 1e6 * v);
    assert!(
        v * (30.0 - SETTLE_S) > 0.5e-3,
        "walks at least 0.5 mm in 20 s: {v} m/s"
    );
    let at_f = r.span_amplitude(SETTLE_S, FIELD_HZ);
    let at_2f = r.span_amplitude(SETTLE_S, 2.0 * FIELD_HZ);
    let floor = r.span_amplitude(SETTLE_S, 1.5 * FIELD_HZ);
    eprintln!(
        "leg span amplitude: {:.2} µm at f, {:.2} µm at 2f, {:.2} µm at 1.5f (floor)",
        1e6 * at_f,
        1e6 * at_2f,
        1e6 * floor
    );
    // The field's x component flattens the legs at one phase and curls them at the
    // opposite one: a component at f well above the spectrum between harmonics.
    assert!(at_f > 5.0 * floor, "span oscillates at the field frequency");
}

/// Mean speed rises with the field over 11.5–16 mT and with the frequency over 0.3–0.7 Hz
/// (thesis fig. 4.2F), and reversing the turning sense reverses the walk.
#[test]
fn speed_follows_frequency_field_and_sense() {
    let speed = |amplitude: &str, frequency: &str, sense: &str| {
        let s = scene(
            "walker_floor_lit",
            &[
                ("amplitude_t: 0.0145", amplitude),
                ("frequency_hz: 0.7", frequency),
                ("plane: zx", sense),
            ],
        );
        run(&s, 30.0).speed_x(SETTLE_S)
    };
    let ccw = "plane: zx";
    let f = [
        speed("amplitude_t: 0.0145", "frequency_hz: 0.3", ccw),
        speed("amplitude_t: 0.0145", "frequency_hz: 0.5", ccw),
        speed("amplitude_t: 0.0145", "frequency_hz: 0.7", ccw),
    ];
    let b = [
        speed("amplitude_t: 0.0115", "frequency_hz: 0.7", ccw),
        f[2],
        speed("amplitude_t: 0.016", "frequency_hz: 0.7", ccw),
    ];
    let f_16 = [
        speed("amplitude_t: 0.016", "frequency_hz: 0.3", ccw),
        speed("amplitude_t: 0.016", "frequency_hz: 0.5", ccw),
        b[2],
    ];
    let reversed = speed(
        "amplitude_t: 0.016",
        "frequency_hz: 0.7",
        "plane: zx\n  sense: cw",
    );
    eprintln!(
        "speed vs f (0.3, 0.5, 0.7 Hz) at 14.5 mT: {:.2?} µm/s",
        f.map(|v| 1e6 * v)
    );
    eprintln!(
        "speed vs B (11.5, 14.5, 16 mT) at 0.7 Hz: {:.2?} µm/s",
        b.map(|v| 1e6 * v)
    );
    eprintln!(
        "speed vs f (0.3, 0.5, 0.7 Hz) at 16 mT: {:.2?} µm/s",
        f_16.map(|v| 1e6 * v)
    );
    eprintln!("reversed sense at 16 mT: {:.2} µm/s", 1e6 * reversed);
    // Thesis fig. 4.2F: speed rises over 0.3–0.7 Hz. At 16 mT it does so step by step; at
    // 14.5 mT the gait only engages at 0.7 Hz (0.3 and 0.5 Hz shuffle at a few µm/s), so
    // there what is asserted is that 0.7 Hz beats both.
    assert!(
        f_16[0] < f_16[1] && f_16[1] < f_16[2],
        "speed rises with frequency at 16 mT: {f_16:?}"
    );
    assert!(f[2] > f[0].max(f[1]), "fastest at 0.7 Hz: {f:?}");
    assert!(b[0] < b[1] && b[1] < b[2], "speed rises with field: {b:?}");
    // Mirror symmetry x → −x maps the cw gait onto the ccw one. The two runs differ only
    // in rounding (e.g. the order rapier lists contacts in), which the rocking gait
    // amplifies over 40 s: they agree to a few per cent, checked at 10 %.
    assert!(
        (reversed + b[2]).abs() < 0.1 * b[2],
        "reversed {reversed} vs {}",
        b[2]
    );
}

/// The shipped 9° incline scenes (thesis fig. 4.6A–B): with its field set to climb the
/// walker climbs, and with the field turned the other way it descends faster (the slope's
/// share of its weight helps one way and hinders the other). Mean velocity along the
/// slope over 10–40 s.
#[test]
fn walker_climbs_the_incline_and_descends_it_faster() {
    let slope = 9.0_f64.to_radians();
    let along_slope = |name: &str| {
        let mut sim = Simulation::from_scene(&scene(name, &[])).unwrap();
        sim.run_until(SETTLE_S, |_| {}).unwrap();
        let a = sim.observe().centroid_m;
        sim.run_until(SETTLE_S + 30.0, |_| {}).unwrap();
        let b = sim.observe().centroid_m;
        ((b[0] - a[0]) * slope.cos() + (b[2] - a[2]) * slope.sin()) / 30.0
    };
    let [up, down] = std::thread::scope(|s| {
        ["walker_incline_up", "walker_incline_down"]
            .map(|name| s.spawn(move || along_slope(name)))
            .map(|job| job.join().unwrap())
    });
    eprintln!(
        "9° incline: up {:.2} µm/s, down {:.2} µm/s along the slope",
        1e6 * up,
        1e6 * down
    );
    // Climbs by more than the no-progress bound of 1e-3 body lengths per cycle.
    assert!(up > 1e-3 * BODY_LENGTH_M * FIELD_HZ, "climbs: {up} m/s");
    assert!(down < -up, "descends faster: {down} vs {up} m/s");
}

/// Switching the light off lets the arch relax flat with the swelling time τ_sw and the
/// walk stops. τ_sw is shortened to 20 s here so that three swelling times fit a short
/// run; the mechanism is the same at the preset's 450 s (time scales with τ_sw).
#[test]
fn light_off_flattens_the_walker_and_stops_it() {
    let tau = 20.0;
    let s = scene(
        "walker_floor_lit",
        &[
            (
                "preset: sp1_walker",
                "preset: sp1_walker\n  swelling_time_s: 20",
            ),
            ("pre_exposure_s: 1800", "pre_exposure_s: 200"),
            (
                "intensity_mw_per_cm2: 96",
                "intensity_mw_per_cm2: 96\n    stop_s: 0.001",
            ),
        ],
    );
    let mut sim = Simulation::from_scene(&s).unwrap();
    let curvature = |sim: &Simulation| sim.rest_shapes()[1].curvature_per_m;
    let kappa0 = curvature(&sim);
    sim.run_until(tau, |_| {}).unwrap();
    let ratio = curvature(&sim) / kappa0;
    // First-order swelling toward a non-negative target can never relax faster than
    // e^{-t/τ}; the SP fraction's own dark decay (1/k_D = 20 s) slows it further.
    eprintln!("rest curvature after τ_sw: {ratio:.3} of its lit value");
    assert!(ratio >= (-1.0f64).exp() - 1e-12, "ratio {ratio}");
    sim.run_until(5.0 * tau, |_| {}).unwrap();
    let flat = curvature(&sim) / kappa0;
    // Two equal time constants leave (1 + 5) e^{-5} = 0.04 after 5 τ; allow 0.1 for the
    // nonlinear κ(r).
    eprintln!("after 5 τ_sw: {flat:.4} of its lit value");
    assert!(flat < 0.1, "still curved: {flat}");
    let x0 = sim.observe().centroid_m[0];
    sim.run_until(5.0 * tau + 20.0, |_| {}).unwrap();
    let moved = sim.observe().centroid_m[0] - x0;
    eprintln!("after 5 τ_sw dark: moves {:.3} µm in 20 s", 1e6 * moved);
    // Flat again, the sheet is held like the dark walker: below 1e-3 body lengths per
    // cycle.
    assert!(moved.abs() < 1e-3 * BODY_LENGTH_M * 20.0 * FIELD_HZ);
}

/// What the SP2 walker of the shipped scene does over its hour, lit from flat on the floor
/// (thesis fig. 4.4 B–D).
struct Sp2Hour {
    /// Mean speed over the first 15 minutes (fig. 4.4D), m/s.
    walking_m_per_s: f64,
    /// Mean speed over the last third of the hour, m/s.
    late_m_per_s: f64,
    /// Start of that last third, s.
    late_from_s: f64,
    /// How far the heading (unwrapped across ±π) ranged over that last third, rad.
    late_heading_range_rad: f64,
    /// Each limb's name, its largest bend over the hour and its bend at the end (mean
    /// curvature, the tangent's turning over the arc length), 1/m.
    bends: Vec<(String, f64, f64)>,
}

fn sp2_hour() -> Sp2Hour {
    let shipped = scene("walker_sp2_transient", &[]);
    let hour = shipped.duration_s;
    let mut sim = Simulation::from_scene(&shipped).unwrap();
    let mut peaks = common::limb_bends(&sim);
    let mut x_at = Vec::new();
    let marks = [900.0, 2.0 * hour / 3.0, hour];
    // The heading unwrapped across ±π (its change per step, wrapped), with its extremes.
    let mut late_heading: Option<(f64, f64)> = None;
    let mut late_headings = (f64::INFINITY, f64::NEG_INFINITY);
    for mark in marks {
        sim.run_until(mark, |sim| {
            common::track_peak_bends(&mut peaks, sim);
            if sim.time_s() > marks[1] {
                let raw = sim.observe().heading_rad;
                let unwrapped =
                    late_heading.map_or(raw, |(last_raw, last)| last + wrap_angle(raw - last_raw));
                late_heading = Some((raw, unwrapped));
                late_headings = (
                    late_headings.0.min(unwrapped),
                    late_headings.1.max(unwrapped),
                );
            }
        })
        .unwrap();
        x_at.push(sim.observe().centroid_m[0]);
    }
    let names = sim.observe().limbs.into_iter().map(|l| l.name);
    let hour = Sp2Hour {
        walking_m_per_s: x_at[0] / marks[0],
        late_m_per_s: (x_at[2] - x_at[1]) / (marks[2] - marks[1]),
        late_from_s: marks[1],
        late_heading_range_rad: late_headings.1 - late_headings.0,
        bends: names
            .zip(peaks)
            .zip(common::limb_bends(&sim))
            .map(|((name, peak), end)| (name, peak, end))
            .collect(),
    };
    eprintln!(
        "SP2 lit from flat: {:.3} mm/s over 0–900 s, {:.4} mm/s over {:.0}–3600 s, heading \
         within {:.2e} rad there",
        1e3 * hour.walking_m_per_s,
        1e3 * hour.late_m_per_s,
        hour.late_from_s,
        hour.late_heading_range_rad,
    );
    for (name, peak, end) in &hour.bends {
        eprintln!("  {name}: bend peaks at {peak:.0} 1/m, {end:.1} 1/m at 3600 s");
    }
    hour
}

/// Thesis fig. 4.4 B–D: the SP2 walker bends, walks, then loses its walking ability under
/// continued light as it flattens. Lit from flat on the floor, it rises off it (the water
/// its lit bottom face gives off opens the squeeze film under it), walks over its first
/// 15 minutes, and bleaches through (its gel calibrated on the level cross,
/// `tests/rest_shape.rs`); flat again, it is held like the dark walker. The speeds and
/// bends are printed for the README.
#[test]
fn sp2_walker_walks_then_loses_its_gait_under_continued_light() {
    let hour = sp2_hour();
    // It walks (at least the 0.5 mm in 20 s the lit SP1 test asks for).
    assert!(
        hour.walking_m_per_s * 20.0 > 0.5e-3,
        "walks: {} m/s",
        hour.walking_m_per_s
    );
    // Every limb bleaches through: the bend that made the gait is mostly gone.
    for (name, peak, end) in &hour.bends {
        assert!(*end < 0.25 * peak, "{name} stays bent: {end} of {peak} 1/m");
    }
    // Over the last third of the hour it makes no more progress than the dark walker
    // (below 1e-3 body lengths per field cycle).
    let per_cycle = hour.late_m_per_s.abs() / FIELD_HZ;
    assert!(
        per_cycle < 1e-3 * BODY_LENGTH_M,
        "still walks after {} s: {per_cycle} m per cycle",
        hour.late_from_s
    );
    // Nor does it turn in place. The field's in-plane part pulls its wires toward ±x in
    // turn; the flat cross swings about that by at most m·B/(ζ ω) ≈ 0.1 of its
    // misalignment (m·B ≈ 5e-9 N·m), with ζ ≈ 1e-8 N·m·s the shear of the few-µm film it
    // lies on, μ ∫ r² dA/h. On a film that did not shear it swung ±165° every half cycle.
    assert!(
        hour.late_heading_range_rad < 1f64.to_radians(),
        "turns in place: heading ranges over {} rad",
        hour.late_heading_range_rad
    );
}

/// The steering program turns the walker counter-clockwise in each of its three
/// increments; the turn per increment is printed.
#[test]
fn steering_program_turns_the_walker() {
    let r = run(&scene("walker_steering", &[]), 150.0);
    let heading = |t: f64| r.heading_rad[r.index_at(t)].to_degrees();
    // Each increment: 25 s of biased walking then 15 s in the new plane.
    let marks = [15.0, 55.0, 95.0, 135.0];
    let turns: Vec<f64> = marks
        .windows(2)
        .map(|w| heading(w[1]) - heading(w[0]))
        .collect();
    eprintln!("turn per increment (commanded 30°): {turns:.1?} deg");
    // Each increment turns clearly (well above the ≈1° heading wobble of the rocking gait)
    // and at most a little past its commanded 30° (the bias aligns the body and stops).
    for t in &turns {
        assert!(*t > 5.0 && *t < 35.0, "increment turned {t} deg");
    }
    // The walker keeps walking while it turns: it leaves the x axis toward +y.
    assert!(r.y_m.last().unwrap() > &0.0);
}

/// The same scene run twice gives bit-identical observations.
#[test]
fn walker_runs_are_deterministic() {
    let s = scene("walker_floor_lit", &[]);
    let observe = || {
        let mut sim = Simulation::from_scene(&s).unwrap();
        sim.run_until(3.0, |_| {}).unwrap();
        serde_json::to_string(&sim.observe()).unwrap()
    };
    assert_eq!(observe(), observe());
}
