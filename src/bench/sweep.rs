//! Parameter sweeps (`gelsim sweep`): one run of a scene per combination of values of
//! some of its keys, each measured as a work–precision run is ([`super::measure`]).

use std::str::FromStr;

use rayon::prelude::*;
use serde_norway::Value;

use super::{Run, Setting, measure_from};
use crate::scene::{Override, Scene};

/// One swept key and its values, from `KEY=[V1, V2, …]` (a YAML list; each value any
/// YAML, as `--set` takes it).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The key, as given.
    pub key: String,
    /// One change per value, in the order given.
    pub changes: Vec<Override>,
}

impl FromStr for Axis {
    type Err = String;

    /// Errors say what is wrong with `text` (the caller names the flag and the text).
    fn from_str(text: &str) -> Result<Self, String> {
        let (key, values) = text
            .split_once('=')
            .ok_or("expected KEY=[V1, V2, ...], e.g. field.frequency_hz=[0.3, 0.5, 0.7]")?;
        let values: Value =
            serde_norway::from_str(values).map_err(|e| format!("the values are not YAML: {e}"))?;
        let Value::Sequence(values) = values else {
            return Err(format!(
                "the values are a YAML list, as in {}=[0.3, 0.5, 0.7]",
                key.trim()
            ));
        };
        if values.is_empty() {
            return Err("the list of values is empty".into());
        }
        Ok(Axis {
            key: key.trim().to_string(),
            changes: values
                .into_iter()
                .map(|v| Override::new(key, v))
                .collect::<Result<_, _>>()?,
        })
    }
}

/// Check that every axis's values reach the runs: no axis undoes a `--set` change or
/// an earlier axis (one inside an earlier axis's key is applied after it, and reaches
/// every run), and `duration_s` is not both swept and set by `--duration`. The error
/// names both flags.
pub fn check_axes(axes: &[Axis], set: &[Override], span: Span) -> Result<(), String> {
    for (i, axis) in axes.iter().enumerate() {
        let change = &axis.changes[0];
        if axis.key == "duration_s"
            && let Some(d) = span.duration_s
        {
            return Err(format!(
                "--vary {} and --duration {d}: --duration sets every run's duration; \
                 give one of them",
                axis.key
            ));
        }
        if let Some(earlier) = set.iter().find(|earlier| change.overwrites(earlier)) {
            return Err(format!(
                "--vary {} undoes --set {earlier} in every run; give one of them",
                axis.key
            ));
        }
        // An earlier axis's key inside this one's would be lost; one inside an earlier
        // axis's key is applied after it and reaches every run.
        let clash = axes[..i]
            .iter()
            .find(|other| change.overwrites(&other.changes[0]));
        if let Some(other) = clash {
            return Err(format!(
                "--vary {} and --vary {} change the same key; give one of them",
                other.key, axis.key
            ));
        }
    }
    Ok(())
}

/// Every combination of one value per axis, the first axis varying slowest: the changes
/// of each run, in axis order.
pub fn combinations(axes: &[Axis]) -> Vec<Vec<Override>> {
    axes.iter().fold(vec![Vec::new()], |runs, axis| {
        runs.iter()
            .flat_map(|run| {
                axis.changes.iter().map(move |change| {
                    let mut next = run.clone();
                    next.push(change.clone());
                    next
                })
            })
            .collect()
    })
}

/// When a sweep's runs end and where their measuring windows start.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Span {
    /// Sim time of every run, s (`None`: each scene's own `duration_s`).
    pub duration_s: Option<f64>,
    /// Start of every measuring window, s (`None`: half the run's duration).
    pub window_from_s: Option<f64>,
}

impl Span {
    /// The duration and window start of a run of `scene`, s; an error naming the flag
    /// when the window would hold no step. (The window's first sample is the step
    /// nearest its start, so a start up to half a step before the end still holds the
    /// last step.)
    pub fn of(&self, scene: &Scene) -> Result<(f64, f64), String> {
        let duration = self.duration_s.unwrap_or(scene.duration_s);
        let from = self.window_from_s.unwrap_or(0.5 * duration);
        let last = duration - 0.5 * scene.solver.dt_s;
        if !(0.0 <= from && from <= last) {
            return Err(format!(
                "--from = {from}: must be in [0, {last}] s, so that the window holds at \
                 least one step (dt {} s) of the {duration} s run",
                scene.solver.dt_s
            ));
        }
        Ok((duration, from))
    }
}

/// Run every scene at its own setting over `span` on a pool of `jobs` threads (0: one
/// per core), sampling every step; results in the order of `scenes` (a run that fails
/// gives its error, the others go on). `stepped` hears every step of every run, `done`
/// each finished run, both with the run's index. Check each scene with [`Span::of`]
/// first.
pub fn measure_each(
    scenes: &[Scene],
    span: Span,
    jobs: usize,
    stepped: &(dyn Fn(usize, f64) + Sync),
    done: impl Fn(usize, &Result<Run, String>) + Sync,
) -> Result<Vec<Result<Run, String>>, rayon::ThreadPoolBuildError> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build()?;
    Ok(pool.install(|| {
        scenes
            .par_iter()
            .enumerate()
            .map(|(i, scene)| {
                let setting = Setting::of(scene);
                let run = span.of(scene).and_then(|(duration_s, from_s)| {
                    measure_from(scene, &setting, duration_s, setting.dt_s, from_s, &|dt| {
                        stepped(i, dt)
                    })
                    .map_err(|e| e.to_string())
                });
                done(i, &run);
                run
            })
            .collect()
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shown(runs: &[Vec<Override>]) -> Vec<Vec<String>> {
        runs.iter()
            .map(|run| run.iter().map(|c| c.to_string()).collect())
            .collect()
    }

    #[test]
    fn combinations_vary_the_first_axis_slowest() {
        let axes: Vec<Axis> = ["field.frequency_hz=[0.3, 0.7]", "robot.segments=[3, 6, 12]"]
            .iter()
            .map(|a| a.parse().unwrap())
            .collect();
        let runs = combinations(&axes);
        assert_eq!(runs.len(), 6);
        assert_eq!(
            shown(&runs)[..4],
            [
                ["field.frequency_hz=0.3", "robot.segments=3"],
                ["field.frequency_hz=0.3", "robot.segments=6"],
                ["field.frequency_hz=0.3", "robot.segments=12"],
                ["field.frequency_hz=0.7", "robot.segments=3"],
            ]
        );
        // No axes: one run, the scene as it is.
        assert_eq!(combinations(&[]), vec![Vec::<Override>::new()]);
        // A value may be any YAML, a list included.
        let axis: Axis = "field.axis=[[0, 0, 1], [1, 0, 0]]".parse().unwrap();
        assert_eq!(axis.changes[1].to_string(), "field.axis=[1, 0, 0]");
    }

    #[test]
    fn axes_that_undo_a_change_or_each_other_are_refused() {
        let axes =
            |texts: &[&str]| -> Vec<Axis> { texts.iter().map(|a| a.parse().unwrap()).collect() };
        let set: Vec<Override> = vec!["field.frequency_hz=0.5".parse().unwrap()];
        let span = Span::default();
        // Different keys, or a swept key inside a set one, reach every run.
        assert_eq!(
            check_axes(
                &axes(&["field.amplitude_t=[0.01]", "robot.segments=[3]"]),
                &set,
                span
            ),
            Ok(())
        );
        assert_eq!(
            check_axes(&axes(&["field.frequency_hz.x=[1]"]), &set, span),
            Ok(())
        );
        assert_eq!(
            check_axes(&axes(&["field.frequency_hz=[0.3, 0.7]"]), &set, span).unwrap_err(),
            "--vary field.frequency_hz undoes --set field.frequency_hz=0.5 in every run; give one of them"
        );
        assert_eq!(
            check_axes(&axes(&["field=[{kind: off}]"]), &set, span).unwrap_err(),
            "--vary field undoes --set field.frequency_hz=0.5 in every run; give one of them"
        );
        assert_eq!(
            check_axes(&axes(&["solver=[{}]", "solver.dt_s=[0.001]"]), &[], span),
            Ok(())
        );
        assert_eq!(
            check_axes(&axes(&["solver.dt_s=[0.001]", "solver=[{}]"]), &[], span).unwrap_err(),
            "--vary solver.dt_s and --vary solver change the same key; give one of them"
        );
        assert_eq!(
            check_axes(
                &axes(&["robot.segments=[3]", "robot.segments=[6]"]),
                &[],
                span
            )
            .unwrap_err(),
            "--vary robot.segments and --vary robot.segments change the same key; give one of them"
        );
        let fixed = Span {
            duration_s: Some(2.0),
            window_from_s: None,
        };
        assert_eq!(
            check_axes(&axes(&["duration_s=[1, 3]"]), &[], fixed).unwrap_err(),
            "--vary duration_s and --duration 2: --duration sets every run's duration; give one of them"
        );
        assert_eq!(check_axes(&axes(&["duration_s=[1, 3]"]), &[], span), Ok(()));
    }

    #[test]
    fn an_axis_needs_a_key_and_a_list_of_values() {
        let err = |text: &str| text.parse::<Axis>().unwrap_err();
        assert_eq!(
            err("field.frequency_hz"),
            "expected KEY=[V1, V2, ...], e.g. field.frequency_hz=[0.3, 0.5, 0.7]"
        );
        assert_eq!(
            err("field.frequency_hz=0.5"),
            "the values are a YAML list, as in field.frequency_hz=[0.3, 0.5, 0.7]"
        );
        assert_eq!(err("field.frequency_hz=[]"), "the list of values is empty");
        assert!(err("field.frequency_hz=[0.3").starts_with("the values are not YAML: "));
    }
}
