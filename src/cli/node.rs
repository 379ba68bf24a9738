//! `gelsim node`: parse the options, load the scenes, run the ROS 2 node.

use crate::ros::node::{IpcConfig, NodeConfig, Pacing, PublishRates, RecordTo, run};
use crate::scene::{Scene, SceneSource};
use std::error::Error;

fn pacing(rate: &str) -> Result<Pacing, String> {
    match rate {
        "max" => return Ok(Pacing::Max),
        "lockstep" => return Ok(Pacing::Lockstep),
        _ => {}
    }
    match rate.parse::<f64>() {
        Ok(f) if f.is_finite() && f > 0.0 => Ok(Pacing::RealTime(f)),
        _ => Err(format!(
            "--rate = {rate}: must be a positive real-time factor (e.g. 1, 0.5, 10), max or \
             lockstep"
        )),
    }
}

fn rate_hz(name: &str, hz: f64) -> Result<f64, String> {
    if hz.is_finite() && hz > 0.0 && hz <= 10_000.0 {
        Ok(hz)
    } else {
        Err(format!("--{name} = {hz}: must be in (0, 10000] Hz"))
    }
}

/// Load every scene (all are checked before anything runs) and run the node.
#[allow(clippy::too_many_arguments)]
pub fn node(
    scenes: &[SceneSource],
    namespaces: &[String],
    rate: &str,
    ipc: Option<IpcConfig>,
    domain_id: u16,
    duration: Option<f64>,
    state_hz: f64,
    body_hz: f64,
    record: RecordTo,
) -> Result<(), Box<dyn Error>> {
    if namespaces.len() > scenes.len() {
        return Err(format!(
            "{} --namespace values for {} scene(s): give at most one per scene",
            namespaces.len(),
            scenes.len()
        )
        .into());
    }
    if let Some(d) = duration {
        super::positive_seconds("--duration", d)?;
    }
    let mut robots = Vec::with_capacity(scenes.len());
    for (i, source) in scenes.iter().enumerate() {
        let scene = source.load()?;
        let path = &source.path;
        if !source.overrides.is_empty() {
            eprintln!("{}: changed by {}", path.display(), source.changes());
        }
        let ns = match namespaces.get(i) {
            Some(ns) => format!("/{}", ns.trim_matches('/')),
            None => format!(
                "/{}",
                path.file_stem()
                    .map_or("robot".into(), |s| s.to_string_lossy())
            ),
        };
        if robots
            .iter()
            .any(|(_, other): &(Scene, String)| *other == ns)
        {
            return Err(format!("namespace {ns} is used twice: give each robot its own").into());
        }
        robots.push((scene, ns));
    }
    let rates = PublishRates {
        state_hz: rate_hz("state-hz", state_hz)?,
        body_hz: rate_hz("body-hz", body_hz)?,
        ..PublishRates::default()
    };
    run(&NodeConfig {
        robots,
        pacing: pacing(rate)?,
        domain_id,
        rates,
        duration_s: duration,
        record,
        ipc,
    })
}
