//! Work–precision measurement (DESIGN §6): run one scene over a grid of mechanics steps,
//! resolutions (segments per limb or strip) and chemistry layers, measure the observables
//! users read (leg-span amplitude, mean velocity, final pose, limb tips), and compare
//! each run with a converged reference run of the same scene.

pub mod plot;
pub mod sweep;

use crate::scene::{Robot, Scene};
use crate::sim::observation::Observation;
use crate::sim::{SimError, Simulation};
use serde::Serialize;
use std::time::Instant;

/// Numerical resolution of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Setting {
    /// Mechanics step, s.
    pub dt_s: f64,
    /// Segments per limb (walker) or along the strip.
    pub segments: u32,
    /// Chemistry layers through the thickness.
    pub layers: u32,
}

impl Setting {
    /// What a second of sim time costs at this setting, relative to others: steps ×
    /// segments (a step's cost is about linear in the segments; README "Step cost").
    pub fn relative_cost_per_s(&self) -> f64 {
        f64::from(self.segments) / self.dt_s
    }

    /// The scene's own resolution.
    pub fn of(scene: &Scene) -> Self {
        Setting {
            dt_s: scene.solver.dt_s,
            segments: segments_of(scene),
            layers: scene.solver.chemistry_layers,
        }
    }
}

/// The grid to measure and the reference to measure it against.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Mechanics steps, s; each a power-of-two fraction of the largest.
    pub dt_s: Vec<f64>,
    /// Segments per limb or strip.
    pub segments: Vec<u32>,
    /// Chemistry layers (one value when the scene has no chemistry).
    pub layers: Vec<u32>,
    /// The converged reference.
    pub reference: Setting,
    /// The reference coarsened once in one resolution at a time (step doubled, segments
    /// halved, layers halved with chemistry), each with what it changes: how far these
    /// move the observables bounds the reference's own error.
    pub reference_checks: Vec<(&'static str, Setting)>,
    /// Sim time of every run, s.
    pub duration_s: f64,
}

impl Grid {
    /// The default grid around a scene's own settings: dt/2 … 4 dt, half to twice the
    /// segments, a quarter to all of the layers; the reference at dt/8, four times the
    /// segments and twice the layers.
    pub fn around(scene: &Scene, has_chemistry: bool) -> Self {
        let Setting {
            dt_s: dt,
            segments: n,
            layers,
        } = Setting::of(scene);
        let reference = Setting {
            dt_s: dt / 8.0,
            segments: 4 * n,
            layers: if has_chemistry { 2 * layers } else { layers },
        };
        Grid {
            dt_s: vec![dt / 2.0, dt, 2.0 * dt, 4.0 * dt],
            segments: vec![(n / 2).max(1), n, 2 * n],
            layers: if has_chemistry {
                vec![(layers / 4).max(2), (layers / 2).max(2), layers]
            } else {
                vec![layers]
            },
            reference,
            reference_checks: reference_checks(&reference, has_chemistry),
            duration_s: scene.duration_s,
        }
    }

    /// Measure against `reference` instead (its checks follow it).
    pub fn set_reference(&mut self, reference: Setting, has_chemistry: bool) {
        self.reference = reference;
        self.reference_checks = reference_checks(&reference, has_chemistry);
    }

    /// Every setting of the grid, finest step first.
    pub fn settings(&self) -> Vec<Setting> {
        let mut out = Vec::new();
        for &dt_s in &self.dt_s {
            for &segments in &self.segments {
                for &layers in &self.layers {
                    out.push(Setting {
                        dt_s,
                        segments,
                        layers,
                    });
                }
            }
        }
        out
    }

    /// Every setting [`work_precision`] runs, in its order: the reference, its checks,
    /// then the grid's.
    pub fn runs(&self) -> Vec<Setting> {
        let checks = self.reference_checks.iter().map(|(_, setting)| *setting);
        std::iter::once(self.reference)
            .chain(checks)
            .chain(self.settings())
            .collect()
    }

    /// Sample interval of the observables: the largest step, so that every run (and the
    /// reference) samples at the same sim times, s.
    pub fn sample_interval_s(&self) -> f64 {
        self.dt_s.iter().copied().fold(0.0, f64::max)
    }
}

/// `reference` coarsened once in each resolution: the step doubled, the segments halved
/// and, with chemistry, the layers halved.
fn reference_checks(reference: &Setting, has_chemistry: bool) -> Vec<(&'static str, Setting)> {
    let mut checks = vec![
        (
            "step doubled",
            Setting {
                dt_s: 2.0 * reference.dt_s,
                ..*reference
            },
        ),
        (
            "segments halved",
            Setting {
                segments: (reference.segments / 2).max(1),
                ..*reference
            },
        ),
    ];
    if has_chemistry {
        checks.push((
            "layers halved",
            Setting {
                layers: (reference.layers / 2).max(2),
                ..*reference
            },
        ));
    }
    checks
}

/// Segments per limb or strip of `scene`.
pub fn segments_of(scene: &Scene) -> u32 {
    match &scene.robot {
        Robot::Strip(s) => s.segments,
        Robot::Walker(w) => w.segments_per_limb,
    }
}

/// `scene` at `setting`.
pub fn with_setting(scene: &Scene, setting: &Setting) -> Scene {
    let mut s = scene.clone();
    s.solver.dt_s = setting.dt_s;
    s.solver.chemistry_layers = setting.layers;
    match &mut s.robot {
        Robot::Strip(strip) => strip.segments = setting.segments,
        Robot::Walker(walker) => walker.segments_per_limb = setting.segments,
    }
    s
}

/// Observables of one run over its measuring window (the second half of the run unless
/// [`measure_from`] says otherwise).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measures {
    /// Half the peak-to-peak leg span over the window, m.
    pub leg_span_amplitude_m: f64,
    /// Amplitude of the leg span's oscillation at the field frequency over the whole
    /// cycles of the window, m ([`fundamental_amplitude`]); `None` without a periodic
    /// field or a whole cycle to measure it over.
    pub leg_span_fundamental_m: Option<f64>,
    /// Mean centroid velocity over the window, m/s.
    pub mean_velocity_m_per_s: [f64; 3],
    /// Centroid at the end, m.
    pub final_centroid_m: [f64; 3],
    /// Heading at the end, rad.
    pub final_heading_rad: f64,
    /// Free-end position of every limb at the end, m.
    pub final_tips_m: Vec<[f64; 3]>,
}

impl Measures {
    /// |v| of the mean centroid velocity, m/s.
    pub fn mean_speed_m_per_s(&self) -> f64 {
        let v = self.mean_velocity_m_per_s;
        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
    }
}

/// One timed run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// Its resolution.
    pub setting: Setting,
    /// Rigid pieces of the body.
    pub pieces: usize,
    /// Sim time, s.
    pub sim_time_s: f64,
    /// Wall time of the stepping (setup and pre-exposure excluded), s.
    pub wall_s: f64,
    /// CPU time of the stepping thread, s (equal to wall on an idle core; what one core
    /// costs when the machine is shared). `None` where the OS gives no thread clock.
    pub cpu_s: Option<f64>,
    /// Mean Newton iterations per step.
    pub newton_per_step: f64,
    /// Steps whose Newton iteration did not converge (taken regularised or retaken).
    pub unconverged_steps: u64,
    /// What it measured.
    pub measures: Measures,
}

impl Run {
    /// Sim time per second of CPU (or wall, without a thread clock).
    pub fn real_time_factor(&self) -> f64 {
        self.sim_time_s / self.cpu_s.unwrap_or(self.wall_s).max(1e-12)
    }
}

/// Hears the sim time each step of a run advanced, s (progress across runs).
pub type OnStep<'a> = &'a (dyn Fn(f64) + Sync);

/// Run `scene` at `setting` for `duration_s`, sampling every `sample_s`, and measure it
/// over the second half of the run; `stepped` hears every step.
pub fn measure(
    scene: &Scene,
    setting: &Setting,
    duration_s: f64,
    sample_s: f64,
    stepped: OnStep,
) -> Result<Run, SimError> {
    measure_from(
        scene,
        setting,
        duration_s,
        sample_s,
        0.5 * duration_s,
        stepped,
    )
}

/// [`measure`] over the window from `window_start_s` to the end of the run, s.
pub fn measure_from(
    scene: &Scene,
    setting: &Setting,
    duration_s: f64,
    sample_s: f64,
    window_start_s: f64,
    stepped: OnStep,
) -> Result<Run, SimError> {
    let mut sim = Simulation::from_scene(&with_setting(scene, setting))?;
    let every = (sample_s / setting.dt_s).round().max(1.0) as u64;
    let mut span = (f64::INFINITY, f64::NEG_INFINITY);
    let mut spans_m = Vec::new();
    let mut window_start = None;
    let mut sample = |o: Observation| {
        window_start.get_or_insert((o.time_s, o.centroid_m));
        span = (span.0.min(o.leg_span_m), span.1.max(o.leg_span_m));
        spans_m.push(o.leg_span_m);
    };
    // A window from the start takes in the initial state (the steps are sampled after
    // they are taken).
    if window_start_s < 0.5 * setting.dt_s {
        sample(sim.observe());
    }
    let mut steps = 0u64;
    let cpu0 = thread_cpu_s();
    let wall0 = Instant::now();
    let mut stepped_to_s = sim.time_s();
    sim.run_until(duration_s, |sim| {
        stepped(sim.time_s() - stepped_to_s);
        stepped_to_s = sim.time_s();
        steps += 1;
        if steps.is_multiple_of(every) && sim.time_s() + 0.5 * setting.dt_s >= window_start_s {
            sample(sim.observe());
        }
    })?;
    let wall_s = wall0.elapsed().as_secs_f64();
    let cpu_s = cpu0.zip(thread_cpu_s()).map(|(a, b)| b - a);
    let end = sim.observe();
    // The velocity is over the time between the window's first sample and the end,
    // which may start up to a sample interval after `window_start_s`.
    let (start_s, start) = window_start.unwrap_or((end.time_s, end.centroid_m));
    let window_s = (end.time_s - start_s).max(f64::MIN_POSITIVE);
    let health = sim.health();
    Ok(Run {
        setting: *setting,
        pieces: sim.body().segments.len(),
        sim_time_s: sim.time_s(),
        wall_s,
        cpu_s,
        newton_per_step: health.newton_iterations as f64 / health.steps.max(1) as f64,
        unconverged_steps: health.unconverged_steps,
        measures: Measures {
            leg_span_amplitude_m: 0.5 * (span.1 - span.0).max(0.0),
            leg_span_fundamental_m: scene
                .field
                .drive_frequency_hz()
                .and_then(|f| fundamental_amplitude(&spans_m, every as f64 * setting.dt_s, f)),
            mean_velocity_m_per_s: std::array::from_fn(|k| {
                (end.centroid_m[k] - start[k]) / window_s
            }),
            final_centroid_m: end.centroid_m,
            final_heading_rad: end.heading_rad,
            final_tips_m: end.limbs.iter().map(|l| l.tip_m).collect(),
        },
    })
}

/// Amplitude of the component at `frequency_hz` of `samples` taken every `interval_s`,
/// over the largest whole number of its periods they span: |2/N Σ xₖ e^{−iωtₖ}| with the
/// mean removed. A sinusoid's own amplitude, whatever else rides on it at other
/// frequencies (a leg span's landing spikes); `None` when the samples span no whole
/// period.
pub fn fundamental_amplitude(samples: &[f64], interval_s: f64, frequency_hz: f64) -> Option<f64> {
    let per_period = 1.0 / (frequency_hz * interval_s);
    let periods = (samples.len() as f64 / per_period).floor();
    let n = (periods * per_period).round() as usize;
    if periods < 1.0 || n < 2 {
        return None;
    }
    let window = &samples[..n];
    let mean = window.iter().sum::<f64>() / n as f64;
    let omega = 2.0 * std::f64::consts::PI * frequency_hz * interval_s;
    let (re, im) = window
        .iter()
        .enumerate()
        .fold((0.0, 0.0), |(re, im), (k, x)| {
            let phase = omega * k as f64;
            (re + (x - mean) * phase.cos(), im - (x - mean) * phase.sin())
        });
    Some(2.0 / n as f64 * re.hypot(im))
}

/// Errors of one run against the reference. Relative errors are `None` where the
/// reference value is below what the comparison can resolve (a settled cantilever has no
/// leg-span amplitude and no speed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Errors {
    /// |A − A_ref| / A_ref of the leg-span amplitude.
    pub leg_span_amplitude: Option<f64>,
    /// The same of the leg span's amplitude at the field frequency.
    pub leg_span_fundamental: Option<f64>,
    /// |v − v_ref| / |v_ref| of the mean centroid velocity (speed and direction).
    pub mean_velocity: Option<f64>,
    /// Distance of the final centroid from the reference's, m.
    pub final_centroid_m: f64,
    /// Difference of the final heading, rad.
    pub final_heading_rad: f64,
    /// Largest distance of a final limb tip from the reference's, m.
    pub final_tip_m: f64,
}

/// Reference values below these are not resolved: 1 nm of amplitude, 1 nm/s of speed.
const SMALLEST_AMPLITUDE_M: f64 = 1e-9;
const SMALLEST_SPEED_M_PER_S: f64 = 1e-9;

impl Errors {
    /// Compare `run` with `reference`.
    pub fn of(run: &Measures, reference: &Measures) -> Self {
        let distance = |a: &[f64; 3], b: &[f64; 3]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y) * (x - y))
                .sum::<f64>()
                .sqrt()
        };
        let relative = |value: f64, exact: f64, floor: f64| {
            (exact.abs() >= floor).then(|| (value / exact.abs()).abs())
        };
        let amp = reference.leg_span_amplitude_m;
        let v_ref = &reference.mean_velocity_m_per_s;
        let turn = run.final_heading_rad - reference.final_heading_rad;
        Errors {
            leg_span_amplitude: relative(run.leg_span_amplitude_m - amp, amp, SMALLEST_AMPLITUDE_M),
            leg_span_fundamental: run
                .leg_span_fundamental_m
                .zip(reference.leg_span_fundamental_m)
                .and_then(|(a, exact)| relative(a - exact, exact, SMALLEST_AMPLITUDE_M)),
            mean_velocity: relative(
                distance(&run.mean_velocity_m_per_s, v_ref),
                distance(v_ref, &[0.0; 3]),
                SMALLEST_SPEED_M_PER_S,
            ),
            final_centroid_m: distance(&run.final_centroid_m, &reference.final_centroid_m),
            final_heading_rad: turn.sin().atan2(turn.cos()).abs(),
            final_tip_m: run
                .final_tips_m
                .iter()
                .zip(&reference.final_tips_m)
                .map(|(a, b)| distance(a, b))
                .fold(0.0, f64::max),
        }
    }

    /// The largest resolved relative error of the two rates users compare (leg-span
    /// amplitude, mean velocity), or the tip error over `length_m` where neither is
    /// resolved (a static shape).
    pub fn headline(&self, length_m: f64) -> f64 {
        match (self.leg_span_amplitude, self.mean_velocity) {
            (None, None) => self.final_tip_m / length_m,
            (a, v) => a.unwrap_or(0.0).max(v.unwrap_or(0.0)),
        }
    }
}

/// One measured run with its errors against the reference, or its setting and why it
/// failed (a coarse step may diverge).
pub type Measured = Result<(Run, Errors), (Setting, String)>;

/// A measured grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Scene name.
    pub scene: String,
    /// Characteristic length (strip length, or walker leg span at rest), m.
    pub length_m: f64,
    /// The reference run.
    pub reference: Run,
    /// Each reference check with its run and how far it moved from the reference, or
    /// why it failed.
    pub reference_checks: Vec<(&'static str, Measured)>,
    /// Every grid run.
    pub runs: Vec<Measured>,
}

impl Report {
    /// The runs whose headline error ([`Errors::headline`]) is at most `bound`, and the
    /// fastest of them (largest real-time factor; the first of equals).
    pub fn within(&self, bound: f64) -> (usize, Option<&(Run, Errors)>) {
        let passing = self
            .runs
            .iter()
            .filter_map(|run| run.as_ref().ok())
            .filter(|(_, e)| e.headline(self.length_m) <= bound);
        passing.fold((0, None), |(count, best), run| {
            let faster = best.is_none_or(|(b, _): &(Run, Errors)| {
                run.0.real_time_factor() > b.real_time_factor()
            });
            (count + 1, if faster { Some(run) } else { best })
        })
    }
}

/// Measure `grid` for `scene`, its runs in the order of [`Grid::runs`]; `stepped` hears
/// every step with its run's index in that order, `progress` each finished run.
pub fn work_precision(
    scene: &Scene,
    grid: &Grid,
    stepped: &(dyn Fn(usize, f64) + Sync),
    mut progress: impl FnMut(usize, Result<&Run, String>),
) -> Result<Report, SimError> {
    let sample = grid.sample_interval_s();
    let settings = grid.runs();
    // Measured lazily in the order of `Grid::runs` (which the progress counts by): the
    // reference first, so that a reference that fails stops the bench before the rest.
    let mut measured = settings.iter().enumerate().map(|(i, setting)| {
        let run = measure(scene, setting, grid.duration_s, sample, &|dt| {
            stepped(i, dt)
        });
        progress(i, run.as_ref().map_err(|e| e.to_string()));
        (setting, run)
    });
    let (_, reference) = measured
        .next()
        .expect("Grid::runs starts with the reference");
    let reference = reference?;
    let against_reference = |(setting, run): (&Setting, Result<Run, SimError>)| {
        let run = run.map_err(|e| (*setting, e.to_string()))?;
        let errors = Errors::of(&run.measures, &reference.measures);
        Ok((run, errors))
    };
    let reference_checks = grid
        .reference_checks
        .iter()
        .map(|(what, _)| {
            let check = measured.next().expect("Grid::runs holds every check");
            (*what, against_reference(check))
        })
        .collect();
    let runs = measured.map(against_reference).collect();
    Ok(Report {
        scene: scene.name.clone(),
        length_m: scene.robot.scale_m(),
        reference,
        reference_checks,
        runs,
    })
}

/// CPU time consumed by the calling thread, s.
#[cfg(unix)]
fn thread_cpu_s() -> Option<f64> {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec it is given.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    ok.then_some(t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64)
}

#[cfg(not(unix))]
fn thread_cpu_s() -> Option<f64> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measures(amplitude_m: f64, velocity: [f64; 3], tip: [f64; 3]) -> Measures {
        Measures {
            leg_span_amplitude_m: amplitude_m,
            leg_span_fundamental_m: Some(0.5 * amplitude_m),
            mean_velocity_m_per_s: velocity,
            final_centroid_m: [0.0; 3],
            final_heading_rad: 3.1,
            final_tips_m: vec![tip],
        }
    }

    #[test]
    fn errors_are_relative_where_resolved_and_absolute_for_poses() {
        let reference = measures(2e-4, [1e-3, 0.0, 0.0], [0.01, 0.0, 0.0]);
        let mut run = measures(2.2e-4, [1e-3, 1e-4, 0.0], [0.01, 0.0, 3e-5]);
        run.final_heading_rad = -3.1;
        let e = Errors::of(&run, &reference);
        assert!((e.leg_span_amplitude.unwrap() - 0.1).abs() < 1e-12);
        assert!((e.leg_span_fundamental.unwrap() - 0.1).abs() < 1e-12);
        assert!((e.mean_velocity.unwrap() - 0.1).abs() < 1e-12);
        assert!((e.final_tip_m - 3e-5).abs() < 1e-15);
        // Headings are compared on the circle: 3.1 and −3.1 rad are 0.083 rad apart.
        assert!((e.final_heading_rad - (2.0 * std::f64::consts::PI - 6.2)).abs() < 1e-12);
        assert!((e.headline(0.015) - 0.1).abs() < 1e-12);
    }

    /// Of the runs within the bound, the fastest; runs past it or failed do not count.
    #[test]
    fn the_fastest_run_within_the_bound_is_picked() {
        let reference = measures(2e-4, [1e-3, 0.0, 0.0], [0.01, 0.0, 0.0]);
        let run = |cpu_s: f64, amplitude_m: f64| {
            let measures = measures(amplitude_m, [1e-3, 0.0, 0.0], [0.01, 0.0, 0.0]);
            let errors = Errors::of(&measures, &reference);
            let setting = Setting {
                dt_s: cpu_s,
                segments: 6,
                layers: 40,
            };
            Ok((
                Run {
                    setting,
                    pieces: 25,
                    sim_time_s: 60.0,
                    wall_s: cpu_s,
                    cpu_s: Some(cpu_s),
                    newton_per_step: 3.0,
                    unconverged_steps: 0,
                    measures,
                },
                errors,
            ))
        };
        let failed = Setting {
            dt_s: 0.1,
            segments: 1,
            layers: 10,
        };
        let report = Report {
            scene: "test".into(),
            length_m: 0.0074,
            reference: run(10.0, 2e-4).unwrap().0,
            reference_checks: Vec::new(),
            // 1 % off at 1.2 s, 3 % off at 0.5 s, 0.5 % off at 2 s, and a failure.
            runs: vec![
                run(1.2, 2.02e-4),
                run(0.5, 2.06e-4),
                run(2.0, 2.01e-4),
                Err((failed, "diverged".into())),
            ],
        };
        let (count, fastest) = report.within(0.02);
        assert_eq!(count, 2);
        assert_eq!(fastest.unwrap().0.cpu_s, Some(1.2));
        assert_eq!(report.within(0.001), (0, None));
    }

    /// A 2 µm swing at 0.7 Hz under spikes of 4 µm, one per half period, on a 7.4 mm
    /// span, sampled every 10 ms over 20.3 periods: the swing's amplitude, while half
    /// the peak-to-peak reads the spikes.
    #[test]
    fn the_fundamental_amplitude_is_the_swing_not_the_spikes() {
        let (f, dt) = (0.7, 0.01);
        let samples: Vec<f64> = (0..2900)
            .map(|k| {
                let t = k as f64 * dt;
                let spike = if k % 71 == 0 { 4e-6 } else { 0.0 };
                7.4e-3 + 2e-6 * (2.0 * std::f64::consts::PI * f * t + 0.3).sin() + spike
            })
            .collect();
        let a = fundamental_amplitude(&samples, dt, f).unwrap();
        // The spikes' own share at 0.7 Hz (4 µm × 2/N per spike, 41 spikes nearly in
        // antiphase with each other: ≈ 0.1 % of the swing) and the window's shortfall of
        // 0.14 of a sample from 20 whole periods: well below 2 %.
        assert!((a - 2e-6).abs() < 0.02 * 2e-6, "{a}");
        assert!(fundamental_amplitude(&samples[..100], dt, f).is_none());
    }

    #[test]
    fn a_static_shape_is_judged_by_its_tips() {
        let reference = measures(0.0, [0.0; 3], [0.01, 0.0, 0.0]);
        let run = measures(1e-12, [1e-12; 3], [0.01, 0.0, 1.5e-5]);
        let e = Errors::of(&run, &reference);
        assert_eq!((e.leg_span_amplitude, e.mean_velocity), (None, None));
        assert!((e.headline(0.015) - 1e-3).abs() < 1e-12);
    }

    #[test]
    fn the_default_grid_samples_where_every_step_lands() {
        let scene =
            Scene::from_yaml_str(include_str!("../../launch_configs/swimmer_lit.yaml")).unwrap();
        let grid = Grid::around(&scene, true);
        assert_eq!(grid.settings().len(), 4 * 3 * 3);
        let sample = grid.sample_interval_s();
        for dt in grid.dt_s.iter().chain([&grid.reference.dt_s]) {
            let ratio = sample / dt;
            assert_eq!(ratio, ratio.round(), "dt {dt} does not divide {sample}");
        }
        assert!(grid.reference.segments > *grid.segments.iter().max().unwrap());
    }

    #[test]
    fn each_reference_check_coarsens_one_resolution_once() {
        let scene =
            Scene::from_yaml_str(include_str!("../../launch_configs/swimmer_lit.yaml")).unwrap();
        let r = Grid::around(&scene, true).reference;
        let checks = Grid::around(&scene, true).reference_checks;
        let settings: Vec<Setting> = checks.iter().map(|(_, s)| *s).collect();
        let doubled = Setting {
            dt_s: 2.0 * r.dt_s,
            ..r
        };
        let halved = Setting {
            segments: r.segments / 2,
            ..r
        };
        let thinner = Setting {
            layers: r.layers / 2,
            ..r
        };
        assert_eq!(settings, [doubled, halved, thinner]);
        // The doubled step still lands on every sample.
        let ratio = Grid::around(&scene, true).sample_interval_s() / doubled.dt_s;
        assert_eq!(ratio, ratio.round());
        // Without chemistry the layers are not a resolution.
        assert_eq!(Grid::around(&scene, false).reference_checks.len(), 2);
    }
}
