//! `gelsim node`: parse the options, load the scenes, run the ROS 2 node.

use crate::ros::names;
use crate::ros::node::{IpcConfig, NodeConfig, Pacing, PublishRates, RecordTo, run};
use crate::scene::SceneSource;
use std::env::VarError;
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

/// The DDS domain: `--domain-id` when given, otherwise `ROS_DOMAIN_ID` (`env`, as read
/// from the environment) when set and not empty (ROS 2 treats an empty one as unset),
/// otherwise 0. A bad `ROS_DOMAIN_ID` is an error naming it (clap has checked the flag).
fn domain_id(flag: Option<u16>, env: Result<String, VarError>) -> Result<u16, String> {
    if let Some(id) = flag {
        return Ok(id);
    }
    let text = match env {
        Err(VarError::NotPresent) => return Ok(0),
        // Not UTF-8, so not a number either: reported as the parse error below.
        Err(VarError::NotUnicode(raw)) => raw.to_string_lossy().into_owned(),
        Ok(text) => text,
    };
    if text.is_empty() {
        return Ok(0);
    }
    names::domain_id(&text).map_err(|e| {
        format!("ROS_DOMAIN_ID = {text}: {e}; change or unset it, or pass --domain-id")
    })
}

/// Each robot's namespace: its `--namespace` (given in scene order) or else
/// `/<scene file stem>`, checked against the ROS 2 name rules and for repeats. A stem
/// that is no valid name gets an error saying how to give the namespace instead.
fn robot_namespaces(scenes: &[SceneSource], given: &[String]) -> Result<Vec<String>, String> {
    if given.len() > scenes.len() {
        return Err(format!(
            "{} --namespace values for {} scene(s): give at most one per scene",
            given.len(),
            scenes.len()
        ));
    }
    let mut out: Vec<String> = Vec::with_capacity(scenes.len());
    for (i, source) in scenes.iter().enumerate() {
        let ns = match given.get(i) {
            Some(ns) => {
                names::check_namespace(ns).map_err(|e| format!("--namespace {ns}: {e}"))?;
                format!("/{}", ns.trim_matches('/'))
            }
            None => {
                let stem = source
                    .path
                    .file_stem()
                    .map_or("robot".into(), |s| s.to_string_lossy());
                let ns = format!("/{stem}");
                names::check_namespace(&ns).map_err(|e| {
                    let which = if scenes.len() == 1 {
                        String::new()
                    } else {
                        format!(
                            " (the --namespace values name the scenes in order; this is \
                             scene {} of {})",
                            i + 1,
                            scenes.len()
                        )
                    };
                    format!(
                        "{e}; it is the default, from the scene file name {}: pass \
                         --namespace NAME for this scene{which}",
                        source.path.display()
                    )
                })?;
                ns
            }
        };
        if out.contains(&ns) {
            return Err(format!(
                "namespace {ns} is used twice: give each robot its own"
            ));
        }
        out.push(ns);
    }
    Ok(out)
}

/// Load every scene (all are checked before anything runs) and run the node.
#[allow(clippy::too_many_arguments)]
pub fn node(
    scenes: &[SceneSource],
    namespaces: &[String],
    rate: &str,
    ipc: Option<IpcConfig>,
    domain_id: Option<u16>,
    node_name: &str,
    duration: Option<f64>,
    state_hz: f64,
    body_hz: f64,
    record: RecordTo,
) -> Result<(), Box<dyn Error>> {
    let domain_id = self::domain_id(domain_id, std::env::var("ROS_DOMAIN_ID"))?;
    let namespaces = robot_namespaces(scenes, namespaces)?;
    if let Some(d) = duration {
        super::positive_seconds("--duration", d)?;
    }
    let mut robots = Vec::with_capacity(scenes.len());
    for (source, ns) in scenes.iter().zip(namespaces) {
        let scene = source.load()?;
        if !source.overrides.is_empty() {
            eprintln!("{}: changed by {}", source.path.display(), source.changes());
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
        node_name: node_name.to_string(),
        rates,
        duration_s: duration,
        record,
        ipc,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_domain_is_the_flag_then_ros_domain_id_then_0() {
        let env = |text: &str| Ok(text.to_string());
        assert_eq!(domain_id(Some(7), env("abc")), Ok(7), "the flag wins");
        assert_eq!(domain_id(None, env("17")), Ok(17));
        assert_eq!(
            domain_id(None, env("")),
            Ok(0),
            "empty is unset, as in ROS 2"
        );
        assert_eq!(domain_id(None, Err(VarError::NotPresent)), Ok(0));
        let err = domain_id(None, env("233")).unwrap_err();
        assert!(
            err.starts_with("ROS_DOMAIN_ID = 233: must be an integer in [0, 232]"),
            "{err}"
        );
        assert!(err.ends_with("or pass --domain-id"), "{err}");
        #[cfg(unix)]
        {
            use std::ffi::OsString;
            use std::os::unix::ffi::OsStringExt;
            let raw = OsString::from_vec(vec![b'1', 0xff]);
            let err = domain_id(None, Err(VarError::NotUnicode(raw))).unwrap_err();
            assert!(
                err.starts_with("ROS_DOMAIN_ID = 1\u{fffd}: must be"),
                "{err}"
            );
        }
    }
}
